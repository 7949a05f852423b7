// Direct mode in the step (the direct buffers are in canvas/buffer_stack.h, the dabs that
// write them in tools/dab.cpp, the model in docs/PAPER-NOTES.md).
#pragma once

#include "canvas/buffer_stack.h"
#include "canvas/primitive_sampler.h"
#include "color/ryb.h"
#include "primitives/primitive.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace npr {

/// One property of a primitive under direct mode: `sampled` holds what the persistent buffer
/// gives. A direct change at the cell (w, add) applies to the primitive's own value `own` and
/// sets `flag`; a release mark clears it; with the flag set the primitive keeps its value.
template <class V, class Apply>
inline void directProperty(uint8_t& flags, uint8_t flag, float w, bool changed, V own, V& sampled,
                           Apply&& apply) {
    if (w >= DirectBuffers::kDirectRelease) {
        flags &= uint8_t(~flag); // painted indirectly: the buffer's value again
    } else if (changed) {
        sampled = apply(own, w);
        flags |= flag;
    } else if (flags & flag) {
        sampled = own;
    }
}

/// Direct mode for primitive p whose sampled fields are size, angle, shape and rgba: `d` the
/// layer's direct buffers when its tile holds direct cells (else null), `cell` p's cell.
inline void applyDirect(const DirectBuffers* d, size_t cell, Primitive& p, float& size,
                        float& angle, float& shape, uint32_t& rgba) {
    uint8_t flags = p.flags;
    const glm::vec4 c = d ? d->colour.cells()[cell] : glm::vec4(0);
    const glm::vec2 z = d ? d->size.cells()[cell] : glm::vec2(0);
    const glm::vec3 o = d ? d->orientation.cells()[cell] : glm::vec3(0);
    const glm::vec2 h = d ? d->shape.cells()[cell] : glm::vec2(0);
    directProperty(
        flags, kPrimitiveDirectColour, c.x, c != glm::vec4(0), p.rgba, rgba,
        [&](uint32_t own, float w) {
            const glm::vec3 rgb(float(own & 255), float(own >> 8 & 255), float(own >> 16 & 255));
            const glm::vec3 ryb = (1 - w) * rgbToRyb(rgb / 255.0f) + glm::vec3(c.y, c.z, c.w);
            const glm::vec3 out = rybToRgb(glm::clamp(ryb, 0.0f, 1.0f));
            return packRgba(out.x, out.y, out.z, float(own >> 24) / 255.0f);
        });
    directProperty(
        flags, kPrimitiveDirectSize, z.x, z != glm::vec2(0), p.size, size,
        [&](float own, float w) { return std::clamp((1 - w) * own + z.y, 0.5f, 2048.0f); });
    directProperty(flags, kPrimitiveDirectAngle, o.x, o != glm::vec3(0), p.angle, angle,
                   [&](float own, float w) {
                       const float x = (1 - w) * std::cos(own) + o.y;
                       const float y = (1 - w) * std::sin(own) + o.z;
                       return x * x + y * y > 1e-12f ? fastAtan2(y, x) : own;
                   });
    directProperty(flags, kPrimitiveDirectShape, h.x, h != glm::vec2(0), p.shape, shape,
                   [&](float own, float w) { return std::clamp((1 - w) * own + h.y, 0.0f, 1.0f); });
    p.flags = flags;
}

} // namespace npr
