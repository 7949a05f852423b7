// The finishing arithmetic every batch sampler shares, lane by lane: from the bilinear sums of
// a record's channels to its fields, and the comparison with the record. Inlined by force into
// each sampler's target clones, so every path and every ISA gives the same bits. Internal to
// the samplers (batch_sampler.cpp, scattered_sampler.cpp).
#pragma once

#include "canvas/batch_sampler.h"
#include "canvas/primitive_sampler.h"
#include "color/ryb.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace npr::lanes {

inline float clamp01(float v) {
    return std::min(std::max(v, 0.0f), 1.0f);
}

inline uint32_t quantise(float v) {
    return uint32_t(int(clamp01(v) * 255.0f + 0.5f));
}

/// What every lane needs besides its taps: the layer's opacity and jitters.
struct LaneConstants {
    uint32_t alpha;
    float sizeJitter, angleJitter;
    explicit LaneConstants(const LayerDefaults& d)
        : alpha(quantise(d.opacity) << 24), sizeJitter(d.sizeJitter), angleJitter(d.angleJitter) {}
};

// From the bilinear sums of the persistent channels at a record to its fields: the arithmetic
// every sampler shares, so they give the same bits. Without `Jitter` the jitters must be zero,
// and the hashes are skipped: x (1 + 0 j) is x, and a + 0 j is a (fastAtan2 never gives -0).
// Each field has its own function, for samplers of some fields only.

/// One edge of the RYB cube along r, from corner a to corner b: a + r (b - a), or a where both
/// corners agree (for r of [0, 1], a + r 0 is a exactly; a NaN r makes the channel NaN either
/// way, through the other edges).
template <int C, int A, int B> __attribute__((always_inline)) inline float rybEdge(float r) {
    using ryb_detail::kCorners;
    if constexpr (kCorners[A][C] == kCorners[B][C])
        return kCorners[A][C];
    else
        return kCorners[A][C] + r * (kCorners[B][C] - kCorners[A][C]);
}
/// One RGB channel of the RYB cube's trilinear interpolation, as rybToRgb computes it, with the
/// edges where corners agree folded (red's whole y = 0 face is 1; a function, not a lambda:
/// GCC may leave a lambda out of line in a vector loop, which then runs lane by lane).
template <int C>
__attribute__((always_inline)) inline float rybChannel(float r, float yl, float b) {
    using ryb_detail::kCorners;
    const float c01 = rybEdge<C, 4, 5>(r), c11 = rybEdge<C, 6, 7>(r);
    const float c1 = c01 + yl * (c11 - c01);
    if constexpr (kCorners[0][C] == kCorners[1][C] && kCorners[2][C] == kCorners[3][C] &&
                  kCorners[0][C] == kCorners[2][C]) {
        constexpr float c0 = kCorners[0][C];
        return c0 + b * (c1 - c0);
    } else {
        const float c00 = rybEdge<C, 0, 1>(r), c10 = rybEdge<C, 2, 3>(r);
        const float c0 = c00 + yl * (c10 - c00);
        return c0 + b * (c1 - c0);
    }
}
/// quantise for a value of [0, 1] give or take rounding: clamping it first gives the same
/// byte from -0.5 / 255 to 1 + 0.5 / 255 (and a NaN the same too).
inline uint32_t quantiseUnit(float v) {
    return uint32_t(int(v * 255.0f + 0.5f));
}
__attribute__((always_inline)) inline uint32_t finishColour(const LaneConstants& k, float sumR,
                                                            float sumY, float sumB) {
    // The corners are of [0, 1] and r, y and b too, so each channel is, to a few ulps.
    const float r = clamp01(sumR), yl = clamp01(sumY), b = clamp01(sumB);
    return quantiseUnit(rybChannel<0>(r, yl, b)) | quantiseUnit(rybChannel<1>(r, yl, b)) << 8 |
           quantiseUnit(rybChannel<2>(r, yl, b)) << 16 | k.alpha;
}
template <bool Jitter = true>
__attribute__((always_inline)) inline float finishSize(const LaneConstants& k, float sumSize,
                                                       uint32_t id) {
    return Jitter ? sumSize * (1.0f + k.sizeJitter * idJitter(id, 1)) : sumSize;
}
template <bool Jitter = true>
__attribute__((always_inline)) inline float finishAngle(const LaneConstants& k, float ox, float oy,
                                                        uint32_t id, float oldAngle) {
    const float angle =
        Jitter ? fastAtan2(oy, ox) + k.angleJitter * idJitter(id, 2) : fastAtan2(oy, ox);
    return ox * ox + oy * oy > 1e-12f ? angle : oldAngle;
}
__attribute__((always_inline)) inline float finishShape(float sumShape) {
    return clamp01(sumShape);
}

template <bool Jitter = true>
__attribute__((always_inline)) inline void
finishLane(const LaneConstants& k, float sumR, float sumY, float sumB, float sumSize, float ox,
           float oy, float sumShape, uint32_t id, float oldAngle, float& outSize, float& outAngle,
           float& outShape, uint32_t& outRgba) {
    outRgba = finishColour(k, sumR, sumY, sumB);
    outSize = finishSize<Jitter>(k, sumSize, id);
    outAngle = finishAngle<Jitter>(k, ox, oy, id, oldAngle);
    outShape = finishShape(sumShape);
}

/// Non-zero where record j of p differs from its sampled fields or keeps a directly set
/// property (kPrimitiveDirect): the record read as 32-bit words (rgba, and the word holding
/// its flags), so a vector loop calling it has only 32-bit lanes and fills them (with the
/// flags byte among them GCC vectorised in 16-byte vectors).
__attribute__((always_inline)) inline uint32_t differs(const Primitive* __restrict p, uint32_t j,
                                                       float size, float angle, float shape,
                                                       uint32_t rgba) {
    using Word = uint32_t __attribute__((may_alias));
    static_assert(offsetof(Primitive, rgba) == 20 && offsetof(Primitive, flags) == 29);
    constexpr uint32_t kDirectBits = uint32_t(kPrimitiveDirect) << 8; // flags: byte 1 of word 7
    const Word* __restrict words = reinterpret_cast<const Word*>(p);
    return uint32_t(rgba != words[8 * j + 5]) | uint32_t(size != p[j].size) |
           uint32_t(angle != p[j].angle) | uint32_t(shape != p[j].shape) |
           uint32_t((words[8 * j + 7] & kDirectBits) != 0);
}

/// finishSums where the records are compared with what was sampled as it is finished:
/// changed[j] as findChanged gives it, and non-zero returned if any is. The id is read as a
/// word too, for the same reason.
template <bool Jitter>
__attribute__((always_inline)) inline uint32_t
blockFinishChanged(const LaneConstants& k, const float* __restrict sums,
                   const Primitive* __restrict p, uint32_t n, const SampledFields& out) {
    using Word = uint32_t __attribute__((may_alias));
    static_assert(offsetof(Primitive, id) == 24);
    const Word* __restrict words = reinterpret_cast<const Word*>(p);
    float* __restrict outSize = out.size;
    float* __restrict outAngle = out.angle;
    float* __restrict outShape = out.shape;
    uint32_t* __restrict outRgba = out.rgba;
    uint32_t* __restrict changed = out.changed;
    uint32_t any = 0;
#pragma omp simd reduction(| : any)
    for (uint32_t j = 0; j < n; ++j) {
        const float* s = sums + j * 8;
        float size, angle, shape;
        uint32_t rgba;
        finishLane<Jitter>(k, s[0], s[1], s[2], s[3], s[4], s[5], s[6], words[8 * j + 6],
                           p[j].angle, size, angle, shape, rgba);
        outSize[j] = size, outAngle[j] = angle, outShape[j] = shape, outRgba[j] = rgba;
        changed[j] = differs(p, j, size, angle, shape, rgba);
        any |= changed[j];
    }
    return any;
}

/// The sums of n records (eight floats a record as blockSums lays them out, and motion's two)
/// into their fields, and erase and motion when `instant`; with
/// out.changed and no `instant`, which records changed too, and whether any did (returned).
__attribute__((always_inline)) inline bool
finishSums(const LayerDefaults& d, const float* __restrict sums, const float* __restrict motionSums,
           const Primitive* __restrict p, uint32_t n, const SampledFields& out,
           const InstantFields* instant) {
    const LaneConstants k(d);
    float* __restrict outSize = out.size;
    float* __restrict outAngle = out.angle;
    float* __restrict outShape = out.shape;
    uint32_t* __restrict outRgba = out.rgba;
    const bool jitter = k.sizeJitter != 0.0f || k.angleJitter != 0.0f;
    if (out.changed && !instant) {
        return jitter ? blockFinishChanged<true>(k, sums, p, n, out) != 0
                      : blockFinishChanged<false>(k, sums, p, n, out) != 0;
    }
    if (jitter) {
#pragma omp simd
        for (uint32_t j = 0; j < n; ++j) {
            const float* s = sums + j * 8;
            finishLane(k, s[0], s[1], s[2], s[3], s[4], s[5], s[6], p[j].id, p[j].angle, outSize[j],
                       outAngle[j], outShape[j], outRgba[j]);
        }
    } else {
#pragma omp simd
        for (uint32_t j = 0; j < n; ++j) {
            const float* s = sums + j * 8;
            finishLane<false>(k, s[0], s[1], s[2], s[3], s[4], s[5], s[6], p[j].id, p[j].angle,
                              outSize[j], outAngle[j], outShape[j], outRgba[j]);
        }
    }
    if (!instant)
        return true;
    float* __restrict outErase = instant->erase;
    float* __restrict outMx = instant->motionX;
    float* __restrict outMy = instant->motionY;
#pragma omp simd
    for (uint32_t j = 0; j < n; ++j) {
        outErase[j] = sums[j * 8 + 7];
        outMx[j] = motionSums[j * 2];
        outMy[j] = motionSums[j * 2 + 1];
    }
    return true;
}

} // namespace npr::lanes
