// The vectorised batch sampler.
#include "canvas/batch_sampler.h"

#include "canvas/primitive_sampler.h"
#include "color/ryb.h"

#include <algorithm>
#include <cstring>
#include <immintrin.h>

namespace npr {
namespace {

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

/// From the bilinear sums of the persistent channels at a record to its fields: the arithmetic
/// every sampler shares, so they give the same bits. Without `Jitter` the jitters must be zero,
/// and the hashes are skipped: x (1 + 0 j) is x, and a + 0 j is a (fastAtan2 never gives -0).
template <bool Jitter = true>
__attribute__((always_inline)) inline void
finishLane(const LaneConstants& k, float sumR, float sumY, float sumB, float sumSize, float ox,
           float oy, float sumShape, uint32_t id, float oldAngle, float& outSize, float& outAngle,
           float& outShape, uint32_t& outRgba) {
    using ryb_detail::kCorners;
    const float r = clamp01(sumR), yl = clamp01(sumY), b = clamp01(sumB);
    auto channel = [&](int c) {
        const float c00 = kCorners[0][c] + r * (kCorners[1][c] - kCorners[0][c]);
        const float c10 = kCorners[2][c] + r * (kCorners[3][c] - kCorners[2][c]);
        const float c01 = kCorners[4][c] + r * (kCorners[5][c] - kCorners[4][c]);
        const float c11 = kCorners[6][c] + r * (kCorners[7][c] - kCorners[6][c]);
        const float c0 = c00 + yl * (c10 - c00);
        const float c1 = c01 + yl * (c11 - c01);
        return c0 + b * (c1 - c0);
    };
    const float rgb[3] = {channel(0), channel(1), channel(2)};
    outRgba = quantise(rgb[0]) | quantise(rgb[1]) << 8 | quantise(rgb[2]) << 16 | k.alpha;
    outSize = Jitter ? sumSize * (1.0f + k.sizeJitter * idJitter(id, 1)) : sumSize;
    const float angle =
        Jitter ? fastAtan2(oy, ox) + k.angleJitter * idJitter(id, 2) : fastAtan2(oy, ox);
    outAngle = ox * ox + oy * oy > 1e-12f ? angle : oldAngle;
    outShape = clamp01(sumShape);
}

/// The lanes of both entry points; inlined into each target clone so it compiles for each ISA.
template <bool Instant>
__attribute__((always_inline)) inline void
sampleLanes(const BufferStack& stack, const LayerDefaults& d, const Primitive* __restrict prims,
            uint32_t n, const SampledFields& out, const InstantFields* instant) {
    const BufferGeometry& g = stack.geometry();
    const float* __restrict col = &stack.colour.cells()[0].x;
    const float* __restrict siz = stack.size.cells().data();
    const float* __restrict ori = &stack.orientation.cells()[0].x;
    const float* __restrict shp = stack.shape.cells().data();
    float* __restrict outSize = out.size;
    float* __restrict outAngle = out.angle;
    float* __restrict outShape = out.shape;
    uint32_t* __restrict outRgba = out.rgba;
    const float scale = g.scale, maxU = float(g.width - 1), maxV = float(g.height - 1);
    const int w = g.width, lastX = g.width - 1, lastY = g.height - 1;
    const LaneConstants k(d);
    const float* __restrict er = stack.erase.cells().data();
    const float* __restrict mo = &stack.motion.cells()[0].x;
    float* __restrict outErase = Instant ? instant->erase : nullptr;
    float* __restrict outMx = Instant ? instant->motionX : nullptr;
    float* __restrict outMy = Instant ? instant->motionY : nullptr;

#pragma omp simd
    for (uint32_t i = 0; i < n; ++i) {
        const float u = std::min(std::max(prims[i].x * scale - 0.5f, 0.0f), maxU);
        const float v = std::min(std::max(prims[i].y * scale - 0.5f, 0.0f), maxV);
        const int x0 = int(u), y0 = int(v);
        const int x1 = std::min(x0 + 1, lastX), y1 = std::min(y0 + 1, lastY);
        const float fx = u - float(x0), fy = v - float(y0);
        const int i00 = y0 * w + x0, i10 = y0 * w + x1, i01 = y1 * w + x0, i11 = y1 * w + x1;
        const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                    w11 = fx * fy;
        auto tap = [&](const float* c, int stride, int channel) {
            return c[stride * i00 + channel] * w00 + c[stride * i10 + channel] * w10 +
                   c[stride * i01 + channel] * w01 + c[stride * i11 + channel] * w11;
        };
        finishLane(k, tap(col, 3, 0), tap(col, 3, 1), tap(col, 3, 2), tap(siz, 1, 0),
                   tap(ori, 2, 0), tap(ori, 2, 1), tap(shp, 1, 0), prims[i].id, prims[i].angle,
                   outSize[i], outAngle[i], outShape[i], outRgba[i]);
        if constexpr (Instant) {
            outErase[i] = tap(er, 1, 0);
            outMx[i] = tap(mo, 2, 0);
            outMy[i] = tap(mo, 2, 1);
        }
    }
}

using Scratch = TileSamplerScratch;
using v8f = float __attribute__((vector_size(32)));
using v2f = float __attribute__((vector_size(8)));

/// The block's geometry for tile t: block cell (m, k) is buffer cell (xs + m, ys + k) clamped to
/// the buffer, so the right and bottom taps of a record at the last cell read that cell again,
/// as a clamped tap does; buffer columns xs + [m0, m1) lie inside the buffer.
struct BlockSpan {
    int xs, ys, m0, m1;
    BlockSpan(const BufferGeometry& g, int t)
        : xs((t % g.tilesX) * kTileCells - 1), ys((t / g.tilesX) * kTileCells - 1),
          m0(std::max(0, -xs)), m1(std::min(Scratch::kSide, g.width - xs)) {}
};

/// Fills the block's columns left of m0 and from m1 on with the nearest inside column.
template <int Floats> void replicateEdges(float* row, const BlockSpan& b) {
    for (int m = 0; m < b.m0; ++m)
        std::memcpy(row + m * Floats, row + b.m0 * Floats, Floats * sizeof(float));
    for (int m = b.m1; m < Scratch::kSide; ++m)
        std::memcpy(row + m * Floats, row + (b.m1 - 1) * Floats, Floats * sizeof(float));
}

/// The bits of n floats or'ed together, shifted past the sign (zero: all are zero).
__attribute__((always_inline)) inline uint32_t bitsOf(const float* p, int n) {
    uint32_t any = 0;
    for (int i = 0; i < n; ++i) {
        uint32_t v;
        std::memcpy(&v, p + i, 4);
        any |= v;
    }
    return any << 1;
}

/// One row k of a tile's block: where its channels start in the buffers (the row clamped to
/// the buffer) and in the block.
struct BlockRow {
    size_t row; ///< the buffer row's first cell
    const float *colour, *size, *orientation, *shape, *erase, *motion;
    float *cells, *motionCells;
    BlockRow(const BufferStack& s, const BlockSpan& b, int k, Scratch& sc)
        : row(size_t(std::clamp(b.ys + k, 0, s.geometry().height - 1)) *
              size_t(s.geometry().width)),
          colour(&s.colour.cells()[row].x), size(&s.size.cells()[row]),
          orientation(&s.orientation.cells()[row].x), shape(&s.shape.cells()[row]),
          erase(&s.erase.cells()[row]), motion(&s.motion.cells()[row].x),
          cells(&sc.cells[size_t(k * Scratch::kSide) * 8]),
          motionCells(&sc.motion[size_t(k * Scratch::kSide) * 2]) {}
};

/// The rest of a block row once its cells of columns [m0, m1) are copied: the motion row when
/// `instant`, and the edge columns. Returns the bits of erase and motion there (zero: all zero).
__attribute__((always_inline)) inline uint32_t finishRow(const BlockRow& r, const BlockSpan& b,
                                                         bool instant) {
    uint32_t any = 0;
    if (instant) {
        const int n = b.m1 - b.m0, x = b.xs + b.m0;
        std::memcpy(r.motionCells + 2 * b.m0, r.motion + 2 * x, size_t(n) * 2 * sizeof(float));
        any = bitsOf(r.erase + x, n) | bitsOf(r.motion + 2 * x, 2 * n);
        replicateEdges<2>(r.motionCells, b);
    }
    replicateEdges<8>(r.cells, b);
    return any;
}

/// Copies the cells tile t's records can reach into the scratch block (BlockSpan), with erase
/// in the last lane and motion when `instant`; returns whether any of those is not zero.
/// packBlockAvx2 builds each cell from two 16-byte halves; this one copies float by float.
bool packBlockPlain(const BufferStack& s, int t, bool instant, Scratch& sc) {
    const BlockSpan b(s.geometry(), t);
    uint32_t any = 0;
    for (int k = 0; k < Scratch::kSide; ++k) {
        const BlockRow r(s, b, k, sc);
        for (int m = b.m0; m < b.m1; ++m) {
            const int x = b.xs + m;
            float* cell = r.cells + m * 8;
            cell[0] = r.colour[3 * x], cell[1] = r.colour[3 * x + 1];
            cell[2] = r.colour[3 * x + 2], cell[3] = r.size[x];
            cell[4] = r.orientation[2 * x], cell[5] = r.orientation[2 * x + 1];
            cell[6] = r.shape[x], cell[7] = instant ? r.erase[x] : 0.0f;
        }
        any |= finishRow(r, b, instant);
    }
    return any != 0;
}

__attribute__((target("avx2"))) bool packBlockAvx2(const BufferStack& s, int t, bool instant,
                                                   Scratch& sc) {
    const BlockSpan b(s.geometry(), t);
    const size_t cellCount = s.geometry().cellCount();
    uint32_t any = 0;
    for (int k = 0; k < Scratch::kSide; ++k) {
        const BlockRow r(s, b, k, sc);
        // A 16-byte load of a cell's RYB reads the next cell's R too: not past the last cell.
        const int last = r.row + size_t(b.xs + b.m1) < cellCount ? b.m1 : b.m1 - 1;
        for (int m = b.m0; m < b.m1; ++m) {
            const int x = b.xs + m;
            const float* c = r.colour + 3 * x;
            const __m128 ryb = m < last ? _mm_loadu_ps(c) : _mm_setr_ps(c[0], c[1], c[2], 0);
            const __m128 lo = _mm_blend_ps(ryb, _mm_broadcast_ss(r.size + x), 8);
            __m128 hi =
                _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(r.orientation + 2 * x)));
            hi = _mm_insert_ps(hi, _mm_load_ss(r.shape + x), 0x20);
            if (instant) // the erase probability in the last lane
                hi = _mm_insert_ps(hi, _mm_load_ss(r.erase + x), 0x30);
            _mm256_store_ps(r.cells + m * 8, _mm256_set_m128(hi, lo));
        }
        any |= finishRow(r, b, instant);
    }
    return any != 0;
}

/// Which block copy runs: chosen by hand rather than by function multiversioning, which clang
/// 14 (the fuzz builds) does not link here; tests switch it to check both.
bool& avx2BlockCopy() {
    static bool avx2 = __builtin_cpu_supports("avx2");
    return avx2;
}

/// The taps of `n` records in the block whose top-left cell is buffer cell (xs, ys): each
/// record's top-left block cell and its four weights, computed as sampleLanes does. False if a
/// record lies outside the tile (its taps would leave the block).
__attribute__((always_inline)) inline bool blockTaps(const BufferGeometry& g, int xs, int ys,
                                                     const Primitive* __restrict p, uint32_t n,
                                                     Scratch& sc) {
    const float scale = g.scale, maxU = float(g.width - 1), maxV = float(g.height - 1);
    int outside = 0;
#pragma omp simd reduction(| : outside)
    for (uint32_t j = 0; j < n; ++j) {
        const float u = std::min(std::max(p[j].x * scale - 0.5f, 0.0f), maxU);
        const float v = std::min(std::max(p[j].y * scale - 0.5f, 0.0f), maxV);
        const int x0 = int(u), y0 = int(v);
        const float fx = u - float(x0), fy = v - float(y0);
        const int lx = x0 - xs, ly = y0 - ys;
        outside |=
            int(unsigned(lx) > unsigned(kTileCells)) | int(unsigned(ly) > unsigned(kTileCells));
        sc.index[j] = ly * Scratch::kSide + lx;
        sc.w00[j] = (1 - fx) * (1 - fy);
        sc.w10[j] = fx * (1 - fy);
        sc.w01[j] = (1 - fx) * fy;
        sc.w11[j] = fx * fy;
    }
    return outside == 0;
}

__attribute__((always_inline)) inline v8f load8(const float* p) {
    v8f v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
__attribute__((always_inline)) inline v2f load2(const float* p) {
    v2f v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

/// Every channel of `n` records at once: four contiguous loads a record, summed in the order
/// sampleLanes sums each channel.
__attribute__((always_inline)) inline void blockSums(Scratch& sc, uint32_t n, bool motion) {
    constexpr int kSide = Scratch::kSide;
    for (uint32_t j = 0; j < n; ++j) {
        const float* c = &sc.cells[size_t(sc.index[j]) * 8];
        const v8f s = load8(c) * sc.w00[j] + load8(c + 8) * sc.w10[j] +
                      load8(c + 8 * kSide) * sc.w01[j] + load8(c + 8 * kSide + 8) * sc.w11[j];
        std::memcpy(&sc.sums[j * 8], &s, sizeof s);
    }
    if (!motion)
        return;
    for (uint32_t j = 0; j < n; ++j) {
        const float* c = &sc.motion[size_t(sc.index[j]) * 2];
        const v2f s = load2(c) * sc.w00[j] + load2(c + 2) * sc.w10[j] +
                      load2(c + 2 * kSide) * sc.w01[j] + load2(c + 2 * kSide + 2) * sc.w11[j];
        std::memcpy(&sc.motionSums[j * 2], &s, sizeof s);
    }
}

/// The block's sums into the records' fields (and erase and motion when `motion`).
__attribute__((always_inline)) inline void blockFinish(const LayerDefaults& d, const Scratch& sc,
                                                       const Primitive* __restrict p, uint32_t n,
                                                       const SampledFields& out,
                                                       const InstantFields* instant) {
    const LaneConstants k(d);
    const float* __restrict sums = sc.sums;
    float* __restrict outSize = out.size;
    float* __restrict outAngle = out.angle;
    float* __restrict outShape = out.shape;
    uint32_t* __restrict outRgba = out.rgba;
    if (k.sizeJitter != 0.0f || k.angleJitter != 0.0f) {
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
        return;
    float* __restrict outErase = instant->erase;
    float* __restrict outMx = instant->motionX;
    float* __restrict outMy = instant->motionY;
#pragma omp simd
    for (uint32_t j = 0; j < n; ++j) {
        outErase[j] = sums[j * 8 + 7];
        outMx[j] = sc.motionSums[j * 2];
        outMy[j] = sc.motionSums[j * 2 + 1];
    }
}

/// sampleTile's block path; false if a record lies outside the tile.
__attribute__((always_inline)) inline bool
sampleBlock(const BufferStack& stack, const LayerDefaults& d, int t, const Primitive* prims,
            uint32_t n, const SampledFields& out, const InstantFields* instant, Scratch& sc,
            bool& moving) {
    const BufferGeometry& g = stack.geometry();
    const BlockSpan span(g, t);
    const int xs = span.xs, ys = span.ys;
    moving = avx2BlockCopy() ? packBlockAvx2(stack, t, instant != nullptr, sc)
                             : packBlockPlain(stack, t, instant != nullptr, sc);
    for (uint32_t a = 0; a < n; a += Scratch::kChunk) {
        const uint32_t m = std::min<uint32_t>(Scratch::kChunk, n - a);
        if (!blockTaps(g, xs, ys, prims + a, m, sc))
            return false;
        blockSums(sc, m, moving);
        const SampledFields part{out.size + a, out.angle + a, out.shape + a, out.rgba + a};
        if (moving) {
            const InstantFields ipart{instant->erase + a, instant->motionX + a,
                                      instant->motionY + a};
            blockFinish(d, sc, prims + a, m, part, &ipart);
        } else {
            blockFinish(d, sc, prims + a, m, part, nullptr);
        }
    }
    return true;
}

} // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out) {
    sampleLanes<false>(stack, d, prims, n, out, nullptr);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out, const InstantFields& instant) {
    sampleLanes<true>(stack, d, prims, n, out, &instant);
}

} // namespace npr

namespace npr {

bool useAvx2TileCopy(bool on) {
    avx2BlockCopy() = on && __builtin_cpu_supports("avx2");
    return avx2BlockCopy();
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) bool
sampleTile(const BufferStack& stack, const LayerDefaults& d, int tile, const Primitive* prims,
           uint32_t n, const SampledFields& out, const InstantFields* instant,
           TileSamplerScratch& scratch) {
    bool moving = false;
    if (n >= kTileBlockMinimum &&
        sampleBlock(stack, d, tile, prims, n, out, instant, scratch, moving))
        return moving;
    if (instant)
        sampleLanes<true>(stack, d, prims, n, out, instant);
    else
        sampleLanes<false>(stack, d, prims, n, out, nullptr);
    return instant != nullptr;
}

} // namespace npr

namespace npr {

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
findChanged(const Primitive* __restrict p, uint32_t n, const SampledFields& sampled,
            uint8_t* __restrict need) {
    const float* __restrict size = sampled.size;
    const float* __restrict angle = sampled.angle;
    const float* __restrict shape = sampled.shape;
    const uint32_t* __restrict rgba = sampled.rgba;
#pragma omp simd
    for (uint32_t j = 0; j < n; ++j)
        need[j] = uint8_t((changedFields(p[j], size[j], angle[j], shape[j], rgba[j]) != 0) |
                          ((p[j].flags & kPrimitiveDirect) != 0));
}

} // namespace npr
