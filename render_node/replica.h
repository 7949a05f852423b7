// Replica: a render node's copy of the wall state in the regions it holds, loaded from a
// snapshot and advanced frame by frame by the parts it receives. It knows nothing of GL; the
// node mirrors it onto the GPU.
#pragma once

#include "protocol/delta.h"
#include "protocol/overlay.h"
#include "protocol/regions.h"
#include "protocol/snapshot.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

struct ReplicaLayer {
    WireLayer info;
    /// Sorted by id; removed records stay (flags 0) until a quarter of the array is removed.
    std::vector<Primitive> records;
    size_t removed = 0;
    /// The lines of the regions held, sorted by id, quantised.
    std::vector<Line> lines;
    const Primitive* find(uint32_t id) const;
    Primitive* find(uint32_t id);
    Line* findLine(uint32_t id);
    const Line* findLine(uint32_t id) const;
};

class Replica {
  public:
    enum class Result {
        Applied,
        Stale,        ///< an old frame (already in the snapshot): ignored
        Gap,          ///< a part was lost, or another master run: a snapshot is needed
        Inconsistent, ///< refers to what the replica does not hold, or a sum differs
    };

    bool valid() const { return valid_; }
    uint32_t session() const { return session_; }
    uint64_t frame() const { return frame_; }
    int canvasWidth() const { return width_; }
    int canvasHeight() const { return height_; }
    const std::string& scene() const { return scene_; }
    const std::vector<ReplicaLayer>& layers() const { return layers_; }
    const std::array<float, 3>& background() const { return background_; }
    /// The interface drawn over the canvas, and a count that moves each time it changes.
    const Overlay& overlay() const { return overlay_; }
    uint64_t overlayVersion() const { return overlayVersion_; }
    size_t primitiveCount() const;
    const RegionGrid& grid() const { return grid_; }
    /// The regions held (increasing; the global part is always held too).
    const std::vector<uint32_t>& regions() const { return regions_; }
    bool holds(uint32_t region) const { return region < holds_.size() && holds_[region]; }

    /// The replica becomes the snapshot's state; false (with why) when its sums say otherwise.
    bool load(Snapshot&& snapshot, std::string& why);
    /// Applies the parts of one frame together (all of the same frame, the commit among
    /// them): removals first, then creations, then updates, so a primitive that moves between
    /// two regions held leaves one and arrives in the other. Anything but Applied or Stale
    /// leaves the replica needing a snapshot, with `why` saying what was wrong.
    Result apply(std::span<const DeltaFrame* const> parts, std::string& why);
    /// A part that holds only its region's sum (DeltaFrame::checkOnly): compared with what the
    /// replica holds now. Applied when it matches.
    Result check(const DeltaFrame& part, std::string& why);
    /// Marks the replica unusable until the next snapshot.
    void invalidate() { valid_ = false; }

    ReplicaLayer* findLayer(uint32_t id);
    /// The hash of what it holds (the header and every held region's sum): the master's hash
    /// of the same regions. Kept as parts arrive, not recomputed.
    uint64_t stateHash() const;

  private:
    Result checkParts(std::span<const DeltaFrame* const> parts, std::string& why) const;
    /// The global part's layers and overlay; true when a layer went.
    bool applyHeader(const DeltaFrame& global);
    bool removeAll(std::span<const DeltaFrame* const> parts, std::string& why);
    bool createAll(std::span<const DeltaFrame* const> parts, std::string& why);
    bool updateAll(std::span<const DeltaFrame* const> parts, std::string& why);
    bool checkSums(std::span<const DeltaFrame* const> parts, std::string& why) const;
    /// The frame's lines (replica_lines.cpp). A line comes in the part of every held region it
    /// touches: the same creation or update may come more than once, and a region's removal
    /// only means the line left that region; it goes when no part of the frame still has it.
    bool applyLines(std::span<const DeltaFrame* const> parts, std::string& why);
    void placeLine(uint32_t layer, const Line& line, int sign);
    void recomputeSums();
    /// The digest of the layer list, background and overlay it holds.
    uint64_t ownHeaderDigest() const;
    uint32_t homeOf(const DeltaFrame& part) const {
        return part.global ? grid_.global() : part.region;
    }
    void setOverlay(std::span<const uint8_t> bytes);
    Result fail(uint64_t frame, std::string& why, Result r);

    bool valid_ = false;
    uint32_t session_ = 0;
    uint64_t frame_ = 0;
    int width_ = 0, height_ = 0;
    std::string scene_;
    std::vector<ReplicaLayer> layers_;
    std::array<float, 3> background_{1, 1, 1};
    std::vector<uint8_t> overlayBytes_;
    Overlay overlay_;
    uint64_t overlayVersion_ = 0;
    RegionGrid grid_;
    std::vector<uint32_t> regions_;
    std::vector<uint8_t> holds_;     ///< by region, the global part last
    std::vector<uint64_t> sums_;     ///< by region: the held records' sum
    std::vector<uint64_t> versions_; ///< by region: the frame of its last part
};

} // namespace npr
