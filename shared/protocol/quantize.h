// Wire quantisation of primitive fields: what a render node receives is these values exactly,
// and the master hashes the same values, so a replica's state hash can equal the master's.
//
//   position  1/16 canvas pixel, 24-bit signed: +-524288 px
//   size      1/8 pixel, 16-bit: up to 8192 px
//   angle     1/4096 turn (0.09 degrees: 0.07 px at the tip of a 200 px stroke), as 16 bits;
//             angles only reach the screen through cos and sin
//   shape     1/65535, 16-bit
//   colour    RGBA8 as it is
#pragma once

#include "primitives/primitive.h"

#include <cmath>
#include <cstdint>

namespace npr::wire {

inline constexpr float kPositionScale = 16.0f;
inline constexpr float kSizeScale = 8.0f;
inline constexpr float kAngleSteps = 4096.0f;
inline constexpr float kTurn = 6.28318530717958647692f;

/// round(v * scale) clamped to [lo, hi]; NaN goes to 0.
inline int32_t quantizeClamped(float v, float scale, int32_t lo, int32_t hi) {
    const float s = v * scale;
    if (!(s == s))
        return 0;
    if (s <= float(lo))
        return lo;
    if (s >= float(hi))
        return hi;
    return int32_t(std::lrintf(s));
}

inline int32_t quantizePosition(float v) {
    return quantizeClamped(v, kPositionScale, -(1 << 23), (1 << 23) - 1);
}
inline float dequantizePosition(int32_t q) {
    return float(q) / kPositionScale;
}
inline uint16_t quantizeSize(float v) {
    return uint16_t(quantizeClamped(v, kSizeScale, 0, 65535));
}
inline float dequantizeSize(uint16_t q) {
    return float(q) / kSizeScale;
}
inline uint16_t quantizeAngle(float radians) {
    if (!(radians == radians) || std::abs(radians) > 1e6f)
        return 0;
    float turns = radians / kTurn;
    turns -= std::floor(turns);
    return uint16_t(uint32_t(std::lrintf(turns * kAngleSteps)) % uint32_t(kAngleSteps));
}
inline float dequantizeAngle(uint16_t q) {
    return float(q % uint32_t(kAngleSteps)) * (kTurn / kAngleSteps);
}
inline uint16_t quantizeShape(float v) {
    return uint16_t(quantizeClamped(v, 65535.0f, 0, 65535));
}
inline float dequantizeShape(uint16_t q) {
    return float(q) / 65535.0f;
}

/// The record exactly as a replica holds it (flags reduced to alive).
inline Primitive quantize(const Primitive& p) {
    Primitive q = p;
    q.x = dequantizePosition(quantizePosition(p.x));
    q.y = dequantizePosition(quantizePosition(p.y));
    q.size = dequantizeSize(quantizeSize(p.size));
    q.angle = dequantizeAngle(quantizeAngle(p.angle));
    q.shape = dequantizeShape(quantizeShape(p.shape));
    q.flags = kPrimitiveAlive;
    return q;
}

} // namespace npr::wire
