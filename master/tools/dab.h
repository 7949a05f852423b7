// Dabs: one application of a buffer tool (colour, size, orientation, shape, motion, eraser).
#pragma once

#include "canvas/buffer_stack.h"
#include "canvas/stencil.h"
#include "tools/tool_settings.h"

#include <glm/vec2.hpp>

namespace npr {

struct DabInput {
    glm::vec2 centre{0};    ///< canvas pixels
    glm::vec2 direction{0}; ///< unit direction of the tool's travel, or zero when not moving
    glm::vec2 delta{0};     ///< the tool's travel this frame, canvas pixels (motion follow)
};

/// Blends the tool's target into its buffer under the stencil: new = old + w (target - old),
/// with w = strength * f(d/R); size grow/shrink add w * amount instead, the eraser keeps the
/// larger of old and w * probability; blur and sharpen blend toward (away from) the 3x3 mean
/// of the cells as they were, smear toward the value the contact's travel drags in from behind.
/// Marks the touched tiles dirty. The create tool is not a
/// buffer tool (see create_tool.h); this ignores it.
void applyDab(BufferStack& stack, const ToolSettings& settings, const DabInput& input,
              StencilCache& stencils);

} // namespace npr
