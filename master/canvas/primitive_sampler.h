// Reading a primitive's properties from the buffers at its position: the inner loop of the step.
#pragma once

#include "canvas/batch_sampler.h"
#include "canvas/buffer_stack.h"
#include "primitives/primitive.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace npr {

/// atan2 to within 2e-5 radians with one division and a degree-11 odd polynomial, without
/// branches so it runs in vector lanes; the step turns every revisited primitive's
/// orientation vector into an angle. Inlined by force: out of line (as GCC left it in the tile
/// sampler) a vector loop calls it lane by lane.
__attribute__((always_inline)) inline float fastAtan2(float y, float x) {
    const float ax = std::fabs(x), ay = std::fabs(y);
    const float mx = std::max(ax, ay), mn = std::min(ax, ay);
    const float a = mn / std::max(mx, 1e-30f), s = a * a;
    float r = ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s -
               0.33262347f) *
                  s * a +
              a * 0.99997726f;
    r = ay > ax ? 1.57079637f - r : r;
    r = x < 0 ? 3.14159274f - r : r;
    return y < 0 ? -r : r;
}

/// Per-primitive jitter in [-1, 1), fixed by the id so a primitive keeps its own character
/// (murmur3's 32-bit finaliser: 32-bit lanes vectorise everywhere).
__attribute__((always_inline)) inline float idJitter(uint32_t id, uint32_t salt) {
    uint32_t h = id * 0x9e3779b1u ^ salt;
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return float(h >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

/// The PrimitiveField mask of what differs between p's fields and the sampled ones (p a
/// primitive or a line's control point: both have size, angle, shape and rgba).
template <class Record>
inline uint8_t changedFields(const Record& p, float size, float angle, float shape, uint32_t rgba) {
    uint8_t mask = 0;
    if (rgba != p.rgba)
        mask |= kFieldColour;
    if (size != p.size)
        mask |= kFieldSize;
    if (angle != p.angle)
        mask |= kFieldAngle;
    if (shape != p.shape)
        mask |= kFieldShape;
    return mask;
}

/// Samples the persistent buffers at p's position into p (one lane of sampleBatch, so a
/// primitive created between steps matches what the step computes); returns what changed.
inline uint8_t samplePrimitive(const BufferStack& s, const LayerDefaults& d, Primitive& p) {
    float size, angle, shape;
    uint32_t rgba;
    sampleBatch(s, d, &p, 1, {&size, &angle, &shape, &rgba});
    const uint8_t mask = changedFields(p, size, angle, shape, rgba);
    p.size = size;
    p.angle = angle;
    p.shape = shape;
    p.rgba = rgba;
    return mask;
}

} // namespace npr
