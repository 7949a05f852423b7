// The batch sampler for scattered records (sampleBatch, sampleSome): each record's taps read
// straight from the buffers, then finished by the lanes every sampler shares.
#include "canvas/batch_sampler.h"
#include "canvas/sampler_lanes.h"

#include <algorithm>
#include <cstring>

namespace npr {
namespace {

using namespace lanes;

/// The taps of a chunk of scattered records, read straight from the buffers: each record's
/// top-left cell, the steps to the cell right of it and below it (0 at the last column or
/// row: a clamped tap reads its cell again), and its four weights, then the bilinear sums of
/// every channel a record as blockSums lays them out. A record's four taps are a few
/// contiguous loads each, where a vector loop over records needs a gather per channel and tap
/// (which GCC's generic tuning builds from single loads).
struct ScatteredTaps {
    static constexpr uint32_t kChunk = 64;
    alignas(64) int32_t cell[kChunk], right[kChunk], down[kChunk];
    alignas(64) float w00[kChunk], w10[kChunk], w01[kChunk], w11[kChunk];
    alignas(64) float sums[kChunk * 8];
    alignas(64) float motionSums[kChunk * 2];
    /// The chunk's records and sums in columns (ByChannel), for the vector loops.
    alignas(64) uint32_t words[kChunk * 8];
    alignas(64) float columns[kChunk * 8];
};
using Columns = ByChannel<ScatteredTaps::kChunk>;

/// The taps of n records (at most a chunk), whose words are in t.words.
__attribute__((always_inline)) inline void scatteredTaps(const BufferGeometry& g, uint32_t n,
                                                         ScatteredTaps& t) {
    const float scale = g.scale, maxU = float(g.width - 1), maxV = float(g.height - 1);
    const int w = g.width, lastX = g.width - 1, lastY = g.height - 1;
    inGroups(
        n, [&](uint32_t b, uint32_t m) __attribute__((always_inline)) {
            const Word* __restrict px = t.words + Columns::at(b, kWordX);
            const Word* __restrict py = t.words + Columns::at(b, kWordY);
            int32_t* __restrict cell = t.cell + b;
            int32_t* __restrict right = t.right + b;
            int32_t* __restrict down = t.down + b;
            float* __restrict w00 = t.w00 + b;
            float* __restrict w10 = t.w10 + b;
            float* __restrict w01 = t.w01 + b;
            float* __restrict w11 = t.w11 + b;
#pragma omp simd
            for (uint32_t j = 0; j < m; ++j) {
                const float u = std::min(std::max(floatOf(px[j]) * scale - 0.5f, 0.0f), maxU);
                const float v = std::min(std::max(floatOf(py[j]) * scale - 0.5f, 0.0f), maxV);
                const int x0 = int(u), y0 = int(v);
                const float fx = u - float(x0), fy = v - float(y0);
                cell[j] = y0 * w + x0;
                right[j] = x0 < lastX ? 1 : 0;
                down[j] = y0 < lastY ? w : 0;
                w00[j] = (1 - fx) * (1 - fy);
                w10[j] = fx * (1 - fy);
                w01[j] = (1 - fx) * fy;
                w11[j] = fx * fy;
            }
        });
}

using v4f = float __attribute__((vector_size(16)));

__attribute__((always_inline)) inline float asFloat(float v) {
    return v;
}
__attribute__((always_inline)) inline float asFloat(uint16_t half) {
    return halfToFloat(half);
}

/// Cell i's three colour channels in lanes 0-2: one 16-byte load (whose last lane is the next
/// cell's first channel) but at the buffer's last cell.
__attribute__((always_inline)) inline v4f colourAt(const float* __restrict c, size_t i,
                                                   size_t last) {
    if (__builtin_expect(i < last, 1)) {
        v4f v;
        std::memcpy(&v, c + 3 * i, sizeof v);
        return v;
    }
    return v4f{c[3 * i], c[3 * i + 1], c[3 * i + 2], 0.0f};
}

/// One channel of `stride` values a cell at the four taps, summed as every sampler sums.
template <class Cell>
__attribute__((always_inline)) inline float
tapSum(const Cell* __restrict c, int stride, int channel, size_t i00, size_t i10, size_t i01,
       size_t i11, float w00, float w10, float w01, float w11) {
    return asFloat(c[stride * i00 + channel]) * w00 + asFloat(c[stride * i10 + channel]) * w10 +
           asFloat(c[stride * i01 + channel]) * w01 + asFloat(c[stride * i11 + channel]) * w11;
}

/// The sums of n records (at most a chunk) of every persistent buffer, and of erase and motion
/// when `instant` (erase's lane zero otherwise; sampleSome's few fields go to scatteredColumns).
__attribute__((always_inline)) inline void scatteredSums(const BufferStack& s, uint32_t n,
                                                         bool instant, ScatteredTaps& t) {
    const float* __restrict col = &s.colour.cells()[0].x;
    const float* __restrict siz = s.size.cells().data();
    const float* __restrict ori = &s.orientation.cells()[0].x;
    const float* __restrict shp = s.shape.cells().data();
    const uint16_t* __restrict er = halfBits(s.erase.cells().data());
    const uint16_t* __restrict mo = halfBits(s.motion.cells().data());
    const size_t last = s.geometry().cellCount() - 1;
    for (uint32_t j = 0; j < n; ++j) {
        const size_t i00 = size_t(t.cell[j]), i10 = i00 + size_t(t.right[j]),
                     i01 = i00 + size_t(t.down[j]), i11 = i01 + size_t(t.right[j]);
        const float w00 = t.w00[j], w10 = t.w10[j], w01 = t.w01[j], w11 = t.w11[j];
        float* sum = t.sums + 8 * j;
        const v4f v = colourAt(col, i00, last) * w00 + colourAt(col, i10, last) * w10 +
                      colourAt(col, i01, last) * w01 + colourAt(col, i11, last) * w11;
        std::memcpy(sum, &v, sizeof v); // lane 3 is size's, written next
        const auto tap = [&](const auto* c, int stride, int channel) {
            return tapSum(c, stride, channel, i00, i10, i01, i11, w00, w10, w01, w11);
        };
        sum[3] = tap(siz, 1, 0);
        sum[4] = tap(ori, 2, 0), sum[5] = tap(ori, 2, 1);
        sum[6] = tap(shp, 1, 0);
        sum[7] = 0.0f; // erase's lane, zero unless sampled
        if (instant) {
            sum[7] = tap(er, 1, 0);
            t.motionSums[2 * j] = tap(mo, 2, 0);
            t.motionSums[2 * j + 1] = tap(mo, 2, 1);
        }
    }
}

/// The sums of n records (at most a chunk) of the buffers in `fields` (of kSampledFields)
/// straight into t.columns, which is all finishSome reads of them: summed as scatteredSums
/// sums, with no sums side by side to clear and transpose for a few records.
__attribute__((always_inline)) inline void scatteredColumns(const BufferStack& s, uint32_t n,
                                                            uint8_t fields, ScatteredTaps& t) {
    const float* __restrict col = &s.colour.cells()[0].x;
    const float* __restrict siz = s.size.cells().data();
    const float* __restrict ori = &s.orientation.cells()[0].x;
    const float* __restrict shp = s.shape.cells().data();
    const size_t last = s.geometry().cellCount() - 1;
    float* __restrict out = t.columns;
    constexpr auto at = Columns::at;
    for (uint32_t j = 0; j < n; ++j) {
        const size_t i00 = size_t(t.cell[j]), i10 = i00 + size_t(t.right[j]),
                     i01 = i00 + size_t(t.down[j]), i11 = i01 + size_t(t.right[j]);
        const float w00 = t.w00[j], w10 = t.w10[j], w01 = t.w01[j], w11 = t.w11[j];
        if (fields & kFieldColour) {
            const v4f v = colourAt(col, i00, last) * w00 + colourAt(col, i10, last) * w10 +
                          colourAt(col, i01, last) * w01 + colourAt(col, i11, last) * w11;
            out[at(j, 0)] = v[0], out[at(j, 1)] = v[1], out[at(j, 2)] = v[2];
        }
        const auto tap = [&](const auto* c, int stride, int channel) {
            return tapSum(c, stride, channel, i00, i10, i01, i11, w00, w10, w01, w11);
        };
        if (fields & kFieldSize)
            out[at(j, 3)] = tap(siz, 1, 0);
        if (fields & kFieldAngle)
            out[at(j, 4)] = tap(ori, 2, 0), out[at(j, 5)] = tap(ori, 2, 1);
        if (fields & kFieldShape)
            out[at(j, 6)] = tap(shp, 1, 0);
    }
}

/// sampleBatch's lanes, a chunk at a time; with `instant`, erase and motion too.
__attribute__((always_inline)) inline void
sampleScattered(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims,
                uint32_t n, const SampledFields& out, const InstantFields* instant) {
    ScatteredTaps t;
    for (uint32_t a = 0; a < n; a += ScatteredTaps::kChunk) {
        const uint32_t m = std::min(ScatteredTaps::kChunk, n - a);
        toColumns<ScatteredTaps::kChunk>(prims + a, m, t.words);
        scatteredTaps(stack.geometry(), m, t);
        scatteredSums(stack, m, instant != nullptr, t);
        toColumns<ScatteredTaps::kChunk>(t.sums, m, t.columns);
        const SampledFields part{out.size + a, out.angle + a, out.shape + a, out.rgba + a};
        if (instant) {
            const InstantFields ipart{instant->erase + a, instant->motionX + a,
                                      instant->motionY + a};
            finishSums<ScatteredTaps::kChunk>(d, t.columns, t.motionSums, t.words, m, part, &ipart);
        } else {
            finishSums<ScatteredTaps::kChunk>(d, t.columns, t.motionSums, t.words, m, part,
                                              nullptr);
        }
    }
}

/// sampleSome's lanes for a chunk whose sums of `fields` are in t's columns: each field
/// finished from its sums in a loop of its own (a vector loop computes both sides of a
/// choice), or copied from the records.
template <bool Jitter>
__attribute__((always_inline)) inline void finishSome(const LaneConstants& k,
                                                      const ScatteredTaps& t, uint32_t n,
                                                      const SampledFields& out, uint8_t fields) {
    inGroups(
        n, [&](uint32_t b, uint32_t m) __attribute__((always_inline)) {
            const float* __restrict s = t.columns + Columns::at(b, 0);
            const Word* __restrict w = t.words + Columns::at(b, 0);
            float* __restrict outSize = out.size + b;
            float* __restrict outAngle = out.angle + b;
            float* __restrict outShape = out.shape + b;
            uint32_t* __restrict outRgba = out.rgba + b;
            constexpr auto at = Columns::at;
            if (fields & kFieldColour) {
#pragma omp simd
                for (uint32_t j = 0; j < m; ++j)
                    outRgba[j] = finishColour(k, s[at(j, 0)], s[at(j, 1)], s[at(j, 2)]);
            } else {
                for (uint32_t j = 0; j < m; ++j)
                    outRgba[j] = w[at(j, kWordRgba)];
            }
            if (fields & kFieldSize) {
#pragma omp simd
                for (uint32_t j = 0; j < m; ++j)
                    outSize[j] = finishSize<Jitter>(k, s[at(j, 3)], w[at(j, kWordId)]);
            } else {
                for (uint32_t j = 0; j < m; ++j)
                    outSize[j] = floatOf(w[at(j, kWordSize)]);
            }
            if (fields & kFieldAngle) {
#pragma omp simd
                for (uint32_t j = 0; j < m; ++j)
                    outAngle[j] =
                        finishAngle<Jitter>(k, s[at(j, 4)], s[at(j, 5)], w[at(j, kWordId)],
                                            floatOf(w[at(j, kWordAngle)]));
            } else {
                for (uint32_t j = 0; j < m; ++j)
                    outAngle[j] = floatOf(w[at(j, kWordAngle)]);
            }
            if (fields & kFieldShape) {
#pragma omp simd
                for (uint32_t j = 0; j < m; ++j)
                    outShape[j] = finishShape(s[at(j, 6)]);
            } else {
                for (uint32_t j = 0; j < m; ++j)
                    outShape[j] = floatOf(w[at(j, kWordShape)]);
            }
        });
}

template <bool Jitter>
__attribute__((always_inline)) inline void
sampleSomeScattered(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims,
                    uint32_t n, const SampledFields& out, uint8_t fields) {
    const LaneConstants k(d);
    ScatteredTaps t;
    for (uint32_t a = 0; a < n; a += ScatteredTaps::kChunk) {
        const uint32_t m = std::min(ScatteredTaps::kChunk, n - a);
        toColumns<ScatteredTaps::kChunk>(prims + a, m, t.words);
        scatteredTaps(stack.geometry(), m, t);
        scatteredColumns(stack, m, fields, t);
        finishSome<Jitter>(k, t, m, {out.size + a, out.angle + a, out.shape + a, out.rgba + a},
                           fields);
    }
}

} // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out) {
    sampleScattered(stack, d, prims, n, out, nullptr);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out, const InstantFields& instant) {
    sampleScattered(stack, d, prims, n, out, &instant);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
sampleSome(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
           const SampledFields& out, uint8_t fields) {
    if (d.sizeJitter != 0.0f || d.angleJitter != 0.0f)
        sampleSomeScattered<true>(stack, d, prims, n, out, fields);
    else
        sampleSomeScattered<false>(stack, d, prims, n, out, fields);
}

} // namespace npr
