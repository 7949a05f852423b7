// CanvasMirror: the canvas's layers on the GPU, kept current from each step's change set.
#pragma once

#include "canvas/canvas.h"
#include "render/gpu_layer.h"
#include "render/renderer.h"

#include <map>
#include <memory>
#include <vector>

namespace npr {

class CanvasMirror {
  public:
    /// Uploads every layer (at start, after a document is opened).
    void reset(const Canvas& canvas);
    /// Applies one step's changes: creations, updates and removals go to their layer's
    /// buffers; layer changes add or drop mirrors.
    void apply(const Canvas& canvas, const ChangeSet& changes);
    /// What to draw, bottom to top, hidden layers flagged, inactive ones dimmed if asked.
    std::vector<GpuLayerRef> refs(const Canvas& canvas) const;

  private:
    GpuLayer& layer(const Canvas& canvas, uint32_t id);
    void applyLines(const Canvas& canvas, const ChangeSet& changes);
    std::map<uint32_t, std::unique_ptr<GpuLayer>> layers_;
};

} // namespace npr
