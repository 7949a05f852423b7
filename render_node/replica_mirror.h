// ReplicaMirror: the replica and its copy on the GPU, kept equal. A snapshot rebuilds every
// layer's GpuLayer; an applied delta is mirrored as creations, updates and removals, so only
// what changed goes up. Needs the node's GL context current.
#pragma once

#include "render/gpu_layer.h"
#include "render/renderer.h"
#include "replica.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace npr {

class ReplicaMirror {
  public:
    const Replica& replica() const { return replica_; }
    bool valid() const { return replica_.valid(); }
    void invalidate() { replica_.invalidate(); }

    /// The replica becomes the snapshot; every layer is uploaded whole. False (with why) when
    /// the snapshot does not hold together.
    bool load(Snapshot&& snapshot, std::string& why);
    /// Applies one frame's parts to the replica and, when they apply, to the GPU layers.
    Replica::Result apply(std::span<const DeltaFrame* const> parts, std::string& why);
    /// A part that holds only a sum: nothing changes on the GPU.
    Replica::Result check(const DeltaFrame& part, std::string& why) {
        return replica_.check(part, why);
    }
    /// The layers in drawing order, for Renderer::draw.
    const std::vector<GpuLayerRef>& drawList();

  private:
    void mirror(std::span<const DeltaFrame* const> parts);
    void mirrorLines(std::span<const DeltaFrame* const> parts);

    Replica replica_;
    std::map<uint32_t, std::unique_ptr<GpuLayer>> gpu_;
    std::vector<GpuLayerRef> drawList_;
};

} // namespace npr
