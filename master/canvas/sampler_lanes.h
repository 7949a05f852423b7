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
#include <cstring>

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

/// Where value c of record j lies in a chunk's sums or its records' words: a record's values
/// side by side (SideBySide: the records themselves, eight 32-bit words, and the scattered
/// sampler's sums, eight floats, as they are gathered), or each value's run of the chunk's
/// records (ByChannel: the columns the finishing lanes read). A vector loop loads a run whole;
/// side by side it transposes what it loads in 64-byte permutes, and where a record's last
/// values go unread (a gap) GCC leaves the loop's last records to a scalar remainder.
template <size_t RecordStride, size_t ValueStride> struct Layout {
    static constexpr size_t at(uint32_t j, int c) {
        return size_t(j) * RecordStride + size_t(c) * ValueStride;
    }
};
using SideBySide = Layout<8, 1>;
template <size_t Chunk> using ByChannel = Layout<1, Chunk>;

using v8f = float __attribute__((vector_size(32)));

/// Eight records' eight values (a record a vector: its words, or its channels' sums) turned
/// into eight columns (a value of the eight records a vector): unpacks, shuffles and lane
/// swaps of 32-byte vectors, single cycles each, where a vector loop over the records side by
/// side transposed them in 64-byte permutes.
__attribute__((always_inline)) inline void transpose8(v8f (&r)[8]) {
    v8f t[8], u[8];
    for (int i = 0; i < 8; i += 2) {
        t[i] = __builtin_shufflevector(r[i], r[i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[i + 1] = __builtin_shufflevector(r[i], r[i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    for (int i = 0; i < 8; i += 4)
        for (int h = 0; h < 2; ++h) {
            u[i + 2 * h] =
                __builtin_shufflevector(t[i + h], t[i + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
            u[i + 2 * h + 1] =
                __builtin_shufflevector(t[i + h], t[i + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
        }
    for (int c = 0; c < 4; ++c) {
        r[c] = __builtin_shufflevector(u[c], u[c + 4], 0, 1, 2, 3, 8, 9, 10, 11);
        r[c + 4] = __builtin_shufflevector(u[c], u[c + 4], 4, 5, 6, 7, 12, 13, 14, 15);
    }
}

/// Eight transposed vectors (transpose8) stored as columns j0 to j0 + 7 of a chunk of Chunk.
template <size_t Chunk, class T>
__attribute__((always_inline)) inline void storeColumns(v8f (&r)[8], uint32_t j0,
                                                        T* __restrict columns) {
    static_assert(sizeof(T) == sizeof(float));
    transpose8(r);
    for (int c = 0; c < 8; ++c)
        std::memcpy(columns + ByChannel<Chunk>::at(j0, c), &r[c], sizeof(v8f));
}

/// n rows of eight 32-bit values side by side (32 bytes: records, or the scattered sampler's
/// sums; at most a chunk of Chunk) into columns (ByChannel<Chunk>), eight rows at a time transposed
/// in registers; the columns' values past n of the last eight are zero.
template <size_t Chunk, class T>
__attribute__((always_inline)) inline void toColumns(const void* __restrict rows, uint32_t n,
                                                     T* __restrict columns) {
    static_assert(sizeof(Primitive) == sizeof(v8f)); // a record is a row
    const auto* bytes = static_cast<const unsigned char*>(rows);
    for (uint32_t j0 = 0; j0 < n; j0 += 8) {
        v8f r[8];
        for (uint32_t i = 0; i < 8; ++i) {
            r[i] = v8f{};
            if (j0 + i < n)
                std::memcpy(&r[i], bytes + size_t(j0 + i) * sizeof(v8f), sizeof(v8f));
        }
        storeColumns<Chunk>(r, j0, columns);
    }
}

/// A record's 32-bit words (Primitive's fields in order: x, y, size, angle, shape, rgba, id,
/// and the word of kind, flags and texture), read as words so a vector loop has only 32-bit
/// lanes and fills them (with the flags byte among them GCC vectorised in 16-byte vectors).
using Word = uint32_t __attribute__((may_alias));
enum RecordWord {
    kWordX,
    kWordY,
    kWordSize,
    kWordAngle,
    kWordShape,
    kWordRgba,
    kWordId,
    kWordFlags
};
static_assert(offsetof(Primitive, size) == 4 * kWordSize &&
              offsetof(Primitive, angle) == 4 * kWordAngle &&
              offsetof(Primitive, shape) == 4 * kWordShape &&
              offsetof(Primitive, rgba) == 4 * kWordRgba &&
              offsetof(Primitive, id) == 4 * kWordId &&
              offsetof(Primitive, flags) == 4 * kWordFlags + 1);
inline const Word* wordsOf(const Primitive* p) {
    return reinterpret_cast<const Word*>(p);
}
__attribute__((always_inline)) inline float floatOf(uint32_t word) {
    return __builtin_bit_cast(float, word);
}

/// Non-zero where record j (of `words`, laid out as R) differs from its sampled fields or keeps
/// a directly set property (kPrimitiveDirect).
template <class R = SideBySide>
__attribute__((always_inline)) inline uint32_t differs(const Word* __restrict words, uint32_t j,
                                                       float size, float angle, float shape,
                                                       uint32_t rgba) {
    constexpr uint32_t kDirectBits = uint32_t(kPrimitiveDirect) << 8; // flags: the word's byte 1
    return uint32_t(rgba != words[R::at(j, kWordRgba)]) |
           uint32_t(size != floatOf(words[R::at(j, kWordSize)])) |
           uint32_t(angle != floatOf(words[R::at(j, kWordAngle)])) |
           uint32_t(shape != floatOf(words[R::at(j, kWordShape)])) |
           uint32_t((words[R::at(j, kWordFlags)] & kDirectBits) != 0);
}

/// The vector loops over the n records of a chunk in columns run in groups of kGroup lanes,
/// the last group moved back to end at n: it overlaps the one before, whose records it
/// finishes again to the same bits, and no record is left to a scalar remainder (which took
/// about as long for the 14 records past 160 of a band tile of 174 as the lanes for the 160).
/// run(b, m) does records [b, b + m).
inline constexpr uint32_t kGroup = 16;
template <class Run> __attribute__((always_inline)) inline void inGroups(uint32_t n, Run run) {
    for (uint32_t group = 0; group < n; group += kGroup) {
        const uint32_t b = n >= kGroup ? std::min(group, n - kGroup) : group;
        run(b, std::min(kGroup, n - b));
    }
}

/// The lanes of finishSums; with `Compare`, the records are compared with what was sampled as
/// it is finished: changed[j] as findChanged gives it, and non-zero returned if any is.
template <bool Jitter, bool Compare, size_t Chunk>
__attribute__((always_inline)) inline uint32_t
finishRecords(const LaneConstants& k, const float* __restrict sums, const Word* __restrict words,
              uint32_t n, const SampledFields& out) {
    using C = ByChannel<Chunk>;
    uint32_t any = 0;
    inGroups(
        n, [&](uint32_t b, uint32_t m) __attribute__((always_inline)) {
            const float* __restrict s = sums + C::at(b, 0);
            const Word* __restrict w = words + C::at(b, 0);
            float* __restrict outSize = out.size + b;
            float* __restrict outAngle = out.angle + b;
            float* __restrict outShape = out.shape + b;
            uint32_t* __restrict outRgba = out.rgba + b;
            uint32_t* __restrict changed = Compare ? out.changed + b : nullptr;
#pragma omp simd reduction(| : any)
            for (uint32_t j = 0; j < m; ++j) {
                float size, angle, shape;
                uint32_t rgba;
                finishLane<Jitter>(k, s[C::at(j, 0)], s[C::at(j, 1)], s[C::at(j, 2)],
                                   s[C::at(j, 3)], s[C::at(j, 4)], s[C::at(j, 5)], s[C::at(j, 6)],
                                   w[C::at(j, kWordId)], floatOf(w[C::at(j, kWordAngle)]), size,
                                   angle, shape, rgba);
                outSize[j] = size, outAngle[j] = angle, outShape[j] = shape, outRgba[j] = rgba;
                if constexpr (Compare) {
                    changed[j] = differs<C>(w, j, size, angle, shape, rgba);
                    any |= changed[j];
                }
            }
        });
    return any;
}

/// The sums of n records and their words, each in columns of a chunk of Chunk (ByChannel), and
/// motion's two sums a record side by side, into their fields; erase and motion too when
/// `instant`; with out.changed and no `instant`, which records changed too, and whether any
/// did (returned).
template <size_t Chunk>
__attribute__((always_inline)) inline bool
finishSums(const LayerDefaults& d, const float* __restrict sums, const float* __restrict motionSums,
           const Word* __restrict words, uint32_t n, const SampledFields& out,
           const InstantFields* instant) {
    const LaneConstants k(d);
    const bool jitter = k.sizeJitter != 0.0f || k.angleJitter != 0.0f;
    if (out.changed && !instant) {
        return jitter ? finishRecords<true, true, Chunk>(k, sums, words, n, out) != 0
                      : finishRecords<false, true, Chunk>(k, sums, words, n, out) != 0;
    }
    if (jitter)
        finishRecords<true, false, Chunk>(k, sums, words, n, out);
    else
        finishRecords<false, false, Chunk>(k, sums, words, n, out);
    if (!instant)
        return true;
    float* __restrict outErase = instant->erase;
    float* __restrict outMx = instant->motionX;
    float* __restrict outMy = instant->motionY;
#pragma omp simd
    for (uint32_t j = 0; j < n; ++j) {
        outErase[j] = sums[ByChannel<Chunk>::at(j, 7)];
        outMx[j] = motionSums[j * 2];
        outMy[j] = motionSums[j * 2 + 1];
    }
    return true;
}

} // namespace npr::lanes
