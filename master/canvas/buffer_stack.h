// BufferStack: the interaction buffers of one layer, persistent and instantaneous.
#pragma once

#include "canvas/buffer.h"
#include "primitives/primitive.h"

#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>

namespace npr {

/// Values a new layer's persistent buffers start with.
struct LayerDefaults {
    glm::vec3 colour{0.0f};      ///< RYB; (0,0,0) is white paper
    float size = 16.0f;          ///< canvas pixels
    glm::vec2 orientation{1, 0}; ///< unit vector
    float shape = 0.5f;
    float opacity = 1.0f;     ///< alpha of the layer's primitives
    float angleJitter = 0.0f; ///< radians, each primitive turned by +-this (hash of its id)
    float sizeJitter = 0.0f;  ///< fraction, each primitive scaled by 1 +- this
};

/// Direct mode's instantaneous buffers (docs/PAPER-NOTES.md), made on a layer's first direct
/// dab. Per property, what the step does to the value v of a primitive over a cell:
/// v' = (1 - w) v + add, the dabs of one step composed in order. w = kDirectRelease marks a
/// cell an indirect tool of the property painted this step: its primitives follow the
/// persistent buffer again.
struct DirectBuffers {
    static constexpr float kDirectRelease = 2.0f;
    explicit DirectBuffers(const BufferGeometry& g)
        : colour(g), size(g), orientation(g), shape(g) {}
    Buffer<glm::vec4> colour;      ///< w, then the RYB to add
    Buffer<glm::vec2> size;        ///< w, add (canvas pixels)
    Buffer<glm::vec3> orientation; ///< w, then the vector to add (an angle's cos and sin)
    Buffer<glm::vec2> shape;       ///< w, add
    bool tileDirty(int t) const {
        return colour.tileDirty(t) || size.tileDirty(t) || orientation.tileDirty(t) ||
               shape.tileDirty(t);
    }
};

/// The bit each buffer of a stack sets in a tile's marks (BufferStack::marks): a persistent
/// buffer's is the record field it sets (kField*), so marks & kSampledFields are the fields
/// that can have changed in the tile; direct mode's four buffers share one.
enum TileMark : uint8_t {
    kMarkSize = kFieldSize,
    kMarkOrientation = kFieldAngle,
    kMarkShape = kFieldShape,
    kMarkColour = kFieldColour,
    kMarkMotion = 1 << 5,
    kMarkErase = 1 << 6,
    kMarkDirect = 1 << 7,
    kMarkInstant = kMarkMotion | kMarkErase,
};

class BufferStack {
  public:
    /// Persistent buffers keep their values; instantaneous ones are zeroed after every step.
    explicit BufferStack(const BufferGeometry& geometry, const LayerDefaults& defaults = {});
    BufferStack(const BufferStack&) = delete; // its buffers note dirty tiles in its list
    BufferStack& operator=(const BufferStack&) = delete;

    const BufferGeometry& geometry() const { return geometry_; }

    RybBuffer colour;       ///< persistent: RYB paint
    ScalarBuffer size;      ///< persistent: primitive size in canvas pixels
    Vec2Buffer orientation; ///< persistent: direction vector (magnitude is mixing weight)
    ScalarBuffer shape;     ///< persistent: 0..1
    HalfVec2Buffer motion;  ///< instantaneous: displacement in canvas pixels for this step
    HalfBuffer erase;       ///< instantaneous: probability of deletion in this step

    /// Direct mode's buffers, or null before the layer's first direct dab.
    const DirectBuffers* direct() const { return direct_.get(); }
    DirectBuffers& makeDirect();

    /// Whether any buffer marks tile t dirty.
    bool tileDirty(int t) const { return dirty_.marks[size_t(t)] != 0; }
    /// Which buffers marked tile t since the last step (TileMark bits; 0: none).
    uint8_t marks(int t) const { return dirty_.marks[size_t(t)]; }
    /// Every tile some buffer marked dirty since the last step, in the order first marked.
    std::span<const int> dirtyTiles() const { return dirty_.tiles; }
    /// The cells of dirty tile t that any buffer marked (grown by a cell of margin): the
    /// records over the rest sample nothing new.
    TileCells dirtyCells(int t) const { return dirty_.cells[size_t(t)]; }
    /// Marks every tile of the persistent buffers dirty: every primitive samples them again at
    /// the next step. Erase and motion hold zeros between steps (a tool that writes them marks
    /// what it wrote), so nothing of theirs is marked: a step would only find them zero.
    void markAllDirty();
    void prefetchTile(int t) const {
        colour.prefetchTile(t);
        size.prefetchTile(t);
        orientation.prefetchTile(t);
        shape.prefetchTile(t);
    }
    /// End of step: clear the persistent flags and zero the instantaneous buffers of the dirty
    /// tiles (in parallel when many: every tile is independent once no primitive is sampled).
    void finishStep();

    /// Persistent channels in a fixed order, the layout of a spilled or saved stack.
    static constexpr int kChannelCount = 7;
    static const char* const kChannelNames[kChannelCount];
    void toInterleaved(std::vector<float>& out) const;
    void fromInterleaved(std::span<const float> in);

    /// Hash of the persistent contents (instantaneous ones are zero between steps).
    uint64_t contentHash() const;

  private:
    void finishTile(int t);

    BufferGeometry geometry_;
    DirtyTileList dirty_;
    std::unique_ptr<DirectBuffers> direct_;
};

} // namespace npr
