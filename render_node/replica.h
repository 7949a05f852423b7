// Replica: a render node's copy of the wall state, loaded from a snapshot and advanced by
// delta frames in order. It knows nothing of GL; the node mirrors it onto the GPU.
#pragma once

#include "protocol/delta.h"
#include "protocol/overlay.h"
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
    const Primitive* find(uint32_t id) const;
    Primitive* find(uint32_t id);
};

class Replica {
  public:
    enum class Result {
        Applied,
        Stale,        ///< an old frame (already in the snapshot): ignored
        Gap,          ///< not the next frame, or another master run: a snapshot is needed
        Inconsistent, ///< refers to what the replica does not hold: a snapshot is needed
    };

    bool valid() const { return valid_; }
    uint32_t session() const { return session_; }
    uint64_t frame() const { return frame_; }
    int canvasWidth() const { return width_; }
    int canvasHeight() const { return height_; }
    const std::string& scene() const { return scene_; }
    const std::vector<ReplicaLayer>& layers() const { return layers_; }
    std::span<const uint8_t> parameters() const { return parameters_; }
    const std::array<float, 3>& background() const { return background_; }
    /// The interface drawn over the canvas, and a count that moves each time it changes.
    const Overlay& overlay() const { return overlay_; }
    uint64_t overlayVersion() const { return overlayVersion_; }
    size_t primitiveCount() const;

    void load(Snapshot&& snapshot);
    /// Applies the next frame; anything but Applied leaves the replica needing a snapshot
    /// (Stale excepted), with `why` saying what was wrong.
    Result apply(const DeltaFrame& delta, std::string& why);
    /// Marks the replica unusable until the next snapshot.
    void invalidate() { valid_ = false; }

    ReplicaLayer* findLayer(uint32_t id);
    uint64_t stateHash() const;

  private:
    bool valid_ = false;
    uint32_t session_ = 0;
    uint64_t frame_ = 0;
    int width_ = 0, height_ = 0;
    std::string scene_;
    std::vector<ReplicaLayer> layers_;
    std::vector<uint8_t> parameters_;
    std::array<float, 3> background_{1, 1, 1};
    Overlay overlay_;
    uint64_t overlayVersion_ = 0;
    void setOverlay(std::span<const uint8_t> bytes);
};

} // namespace npr
