// Regions: the canvas cut into cells, so a wall of many tiles sends each node only what lies
// near its rectangle (docs/ARCHITECTURE.md, "Walls of many tiles").
//
// A primitive belongs to the region of its centre, its *home*. A line belongs to every region
// its bounds touch (it is sent to each) and counts in the sum of the first of them.
// Primitives come in size
// classes by their bounding radius (margins 16, 32, 64, ... px up to the grid's margin); a
// primitive larger than the margin travels in the global part every node receives. A node
// holds, for every class, the regions its rectangle grown by that class's margin overlaps:
// every primitive whose bounds touch the rectangle has its centre there, so the node holds
// all it can see, and it receives each primitive once (not once per region it touches).
//
// Each class's cells are cut at every tile's edges grown by the class's margin, so a tile's
// grown rectangle is exactly a union of cells: a uniform grid would add half a cell on every
// side, and one margin for all sizes would send a 16 px dot as far as a 300 px stroke. A
// region is then every cell (of any class) that the same set of tiles needs: one tile's
// interior, the strip two tiles share, the corner where four meet. A frame's change at one
// place goes out as one part to exactly the tiles that need it (docs/SCALING.md has the
// measurements that chose this over a uniform grid of 128 px regions).
//
// The replicated state hash is a sum: the header's digest (layers, background, overlay) and,
// per region, the sum of its records' hashes. Sums commute, so both sides keep them
// incrementally and a node checks exactly the regions it holds.
#pragma once

#include "primitives/line.h"
#include "primitives/primitive.h"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// A canvas rectangle (canvas pixels).
struct CanvasRect {
    float x = 0, y = 0, width = 0, height = 0;
};

/// One size class: its margin and where its cells are cut.
struct RegionClass {
    float margin = 0;
    std::vector<float> xCuts, yCuts; ///< increasing; n cuts make n + 1 columns (rows)
    uint32_t first = 0;              ///< the index of its first cell
    uint32_t columns() const { return uint32_t(xCuts.size()) + 1; }
    uint32_t rows() const { return uint32_t(yCuts.size()) + 1; }
    bool operator==(const RegionClass&) const = default;
};

class RegionGrid {
  public:
    static constexpr float kDefaultMargin = 256.0f;
    static constexpr float kDefaultSmallestMargin = 16.0f;
    /// From one class's margin to the next: a primitive's margin is at most this much more
    /// than it needs (the records a tile receives beyond what touches it).
    static constexpr float kClassStep = 1.25f;
    static constexpr uint32_t kMaxRegions = 60000;
    static constexpr uint32_t kMaxCells = 1u << 20;
    static constexpr size_t kMaxClasses = 24;

    /// No regions: everything travels in the global part.
    RegionGrid() = default;
    /// Classes of margin smallest, step times that, ... up to `margin`, each cut at every tile's
    /// edges grown by its margin; the cells grouped into regions by the tiles that need them.
    /// Throws std::invalid_argument for margins out of range or too many regions.
    RegionGrid(std::span<const CanvasRect> tiles, float smallestMargin, float margin,
               float step = kClassStep);
    /// A grid as a snapshot carries it; throws std::invalid_argument when it is not one
    /// (margins not increasing, cuts not increasing or not finite, a cell's region out of
    /// range, too many cells or regions).
    static RegionGrid fromClasses(std::vector<RegionClass> classes,
                                  std::vector<uint32_t> cellRegions);

    const std::vector<RegionClass>& classes() const { return classes_; }
    /// Every cell's region, cell by cell, class by class.
    const std::vector<uint32_t>& cellRegions() const { return cellRegions_; }
    /// Regions of every class; index count() is the global part.
    uint32_t count() const { return count_; }
    uint32_t global() const { return count_; }
    float margin() const { return classes_.empty() ? 0.0f : classes_.back().margin; }

    /// The region a (quantised) record belongs to, or global() when it is larger than the
    /// largest margin.
    uint32_t home(const Primitive& record) const;
    /// The regions of every class a canvas rectangle grown by the class's margin overlaps
    /// (and a pixel more: the renderer snaps corners to 1/256 pixel), increasing.
    std::vector<uint32_t> around(const CanvasRect& rect) const;
    /// Every region, increasing.
    std::vector<uint32_t> all() const;
    /// A line's regions: those of the smallest class's cells its bounds (lineBounds) touch,
    /// increasing; {global()} without regions. A tile that the line's ribbon touches holds at
    /// least one of them, so the line goes to each of its regions' parts.
    void lineRegions(const Line& quantised, std::vector<uint32_t>& out) const;
    /// Where a line counts in the sums: the first of its regions (a node holding that region
    /// receives the line, so it can check the sum).
    uint32_t lineHome(const Line& quantised) const;
    bool operator==(const RegionGrid&) const = default;
    /// A hash of the whole grid: a node that has the master's grid says so with it, and its
    /// snapshots come without the grid.
    uint64_t digest() const;

  private:
    /// Numbers the classes' cells; returns how many there are.
    uint32_t number();
    void group(std::span<const CanvasRect> tiles);
    uint32_t cellOf(const RegionClass& c, float x, float y) const;

    std::vector<RegionClass> classes_;
    std::vector<uint32_t> cellRegions_;
    uint32_t count_ = 0;
};

/// Half the sides of the quad the renderer draws for the record, before its rotation
/// (shared/render/shaders.h: strokes stretched by shape, dots squashed by it, tiles and
/// images square).
struct HalfSize {
    float x = 0, y = 0;
};
HalfSize halfSize(const Primitive& record);
/// Half the diagonal of that quad: nothing of the primitive reaches farther from its centre.
float boundingRadius(const Primitive& record);

/// One record's share of its region's sum (the record as the wire holds it, flags reduced).
uint64_t recordHash(uint32_t layer, const Primitive& quantised);
/// One line's share of its home region's sum (the line as the wire holds it).
uint64_t lineHash(uint32_t layer, const Line& quantised);
/// The replicated state's hash from the header digest and the records' sum.
uint64_t combineStateHash(uint64_t headerDigest, uint64_t recordsSum);

/// ZeroMQ topics (a PUB over TCP filters by them at the sender): the global part and the
/// messages for every node; one per node (its swaps); one per region. A topic is one to three
/// bytes, coded so that none is a prefix of another (the first byte says the length), and the
/// most frequent, the first regions and nodes, take one byte: a wall sends one per part and
/// tile.
struct Topic {
    std::array<uint8_t, 3> bytes{};
    uint8_t length = 0;
    const uint8_t* data() const { return bytes.data(); }
    size_t size() const { return length; }
    bool operator==(const Topic&) const = default;
};
Topic topicOf(uint32_t value);
inline Topic globalTopic() {
    return topicOf(0);
}
/// A node's own topic, by its node id (tile id; 1023 for a whole-canvas node).
inline Topic nodeTopic(uint32_t node) {
    return topicOf(1 + 2 * (node & 1023));
}
inline Topic regionTopic(uint32_t region) {
    return topicOf(2 + 2 * region);
}
/// What a topic names: false for bytes that are no topic.
struct TopicName {
    enum class Kind { Global, Node, Region } kind = Kind::Global;
    uint32_t index = 0;
};
bool parseTopic(std::span<const uint8_t> bytes, TopicName& out);

} // namespace npr
