// The vectorised batch sampler.
#include "canvas/batch_sampler.h"

#include "canvas/primitive_sampler.h"
#include "canvas/sampler_lanes.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <immintrin.h>

namespace npr {
namespace {

using namespace lanes;

using Scratch = TileSamplerScratch;
using v2f = float __attribute__((vector_size(8)));

/// Copied cells: a tile's block (TileSamplerScratch) or a band of tiles (TileBand), `side`
/// cells a row, every channel of a cell side by side (erase in the eighth lane), and motion's
/// two channels a cell beside them. The copies write a BlockView; the samplers read a
/// CellsView.
template <class Float> struct CopyView {
    Float* cells;
    Float* motion;
    int side;
};
using BlockView = CopyView<float>;
using CellsView = CopyView<const float>;

/// The geometry of a block or band of `tiles` consecutive tiles of one tile row from tile t:
/// its cell (m, k) is buffer cell (xs + m, ys + k) clamped to the buffer, so the right and
/// bottom taps of a record at the last cell read that cell again, as a clamped tap does;
/// buffer columns xs + [m0, m1) lie inside the buffer.
struct BlockSpan {
    int xs, ys, tiles, side, m0, m1;
    BlockSpan(const BufferGeometry& g, int t, int tileCount = 1)
        : xs((t % g.tilesX) * kTileCells - 1), ys((t / g.tilesX) * kTileCells - 1),
          tiles(tileCount), side(kTileCells * tileCount + 2), m0(std::max(0, -xs)),
          m1(std::min(side, g.width - xs)) {}
};

/// Fills the row's columns left of m0 and from m1 on with the nearest inside column.
template <int Floats> void replicateEdges(float* row, const BlockSpan& b) {
    for (int m = 0; m < b.m0; ++m)
        std::memcpy(row + m * Floats, row + b.m0 * Floats, Floats * sizeof(float));
    for (int m = b.m1; m < b.side; ++m)
        std::memcpy(row + m * Floats, row + (b.m1 - 1) * Floats, Floats * sizeof(float));
}

/// The bits of n halves or'ed together, without the sign (zero: all are zero).
__attribute__((always_inline)) inline uint32_t bitsOf(const uint16_t* __restrict p, int n) {
    uint16_t any = 0; // in 16-bit lanes, eight or more a vector
    for (int i = 0; i < n; ++i)
        any |= p[i];
    return any & 0x7fffu;
}

/// One row k of a block or band: where its channels start in the buffers (the row clamped to
/// the buffer) and in the copy.
struct BlockRow {
    size_t row; ///< the buffer row's first cell
    const float *colour, *size, *orientation, *shape;
    const uint16_t *erase, *motion; ///< binary16 bits
    float *cells, *motionCells;
    BlockRow(const BufferStack& s, const BlockSpan& b, int k, const BlockView& v)
        : row(size_t(std::clamp(b.ys + k, 0, s.geometry().height - 1)) *
              size_t(s.geometry().width)),
          colour(&s.colour.cells()[row].x), size(&s.size.cells()[row]),
          orientation(&s.orientation.cells()[row].x), shape(&s.shape.cells()[row]),
          erase(halfBits(&s.erase.cells()[row])), motion(halfBits(&s.motion.cells()[row])),
          cells(v.cells + size_t(k * b.side) * 8), motionCells(v.motion + size_t(k * b.side) * 2) {}
};

/// Or's into any[i] the bits of erase and motion in row r's columns of the span's tile i and
/// its margin.
__attribute__((always_inline)) inline void instantBits(const BlockRow& r, const BlockSpan& b,
                                                       uint32_t* any) {
    // Zero along the whole row, the common case, in one long pass rather than one per tile.
    if (!(bitsOf(r.erase + b.xs + b.m0, b.m1 - b.m0) |
          bitsOf(r.motion + 2 * (b.xs + b.m0), 2 * (b.m1 - b.m0))))
        return;
    for (int i = 0; i < b.tiles; ++i) {
        const int from = std::max(b.m0, kTileCells * i),
                  to = std::min(b.m1, kTileCells * i + kTileCells + 2);
        if (from < to)
            any[i] |= bitsOf(r.erase + b.xs + from, to - from) |
                      bitsOf(r.motion + 2 * (b.xs + from), 2 * (to - from));
    }
}

/// The rest of a row once its cells of columns [m0, m1) are copied: the motion row when
/// `instant`, and the edge columns. any[i] gets the bits of erase and motion in the columns
/// of the span's tile i and its margin (zero: all zero there).
__attribute__((always_inline)) inline void finishRow(const BlockRow& r, const BlockSpan& b,
                                                     bool instant, uint32_t* any) {
    if (instant) {
        const int n = b.m1 - b.m0, x = b.xs + b.m0;
        halvesToFloats(r.motion + 2 * x, r.motionCells + 2 * b.m0, size_t(n) * 2);
        instantBits(r, b, any);
        replicateEdges<2>(r.motionCells, b);
    }
    replicateEdges<8>(r.cells, b);
}

/// Copies the cells of span b into v, with erase in the last lane and motion when `instant`,
/// and or's into any[i] whether erase or motion is not zero near the span's tile i.
/// packAvx2 builds each cell from two 16-byte halves, packAvx512 sixteen cells at a time;
/// this one copies float by float.
void packPlain(const BufferStack& s, const BlockSpan& b, const BlockView& v, bool instant,
               uint32_t* any) {
    for (int k = 0; k < kTileCells + 2; ++k) {
        const BlockRow r(s, b, k, v);
        for (int m = b.m0; m < b.m1; ++m) {
            const int x = b.xs + m;
            float* cell = r.cells + m * 8;
            cell[0] = r.colour[3 * x], cell[1] = r.colour[3 * x + 1];
            cell[2] = r.colour[3 * x + 2], cell[3] = r.size[x];
            cell[4] = r.orientation[2 * x], cell[5] = r.orientation[2 * x + 1];
            cell[6] = r.shape[x], cell[7] = instant ? halfToFloat(r.erase[x]) : 0.0f;
        }
        finishRow(r, b, instant, any);
    }
}

/// Cells [from, to) of row r, each built from two 16-byte halves (RYB and size; the
/// orientation, shape and erase).
__attribute__((target("avx2"), always_inline)) inline void
packCellsAvx2(const BlockRow& r, const BlockSpan& b, int from, int to, bool instant,
              size_t cellCount) {
    // A 16-byte load of a cell's RYB reads the next cell's R too: not past the last cell.
    const int last = r.row + size_t(b.xs + b.m1) < cellCount ? b.m1 : b.m1 - 1;
    for (int m = from; m < to; ++m) {
        const int x = b.xs + m;
        const float* c = r.colour + 3 * x;
        const __m128 ryb = m < last ? _mm_loadu_ps(c) : _mm_setr_ps(c[0], c[1], c[2], 0);
        const __m128 lo = _mm_blend_ps(ryb, _mm_broadcast_ss(r.size + x), 8);
        __m128 hi =
            _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(r.orientation + 2 * x)));
        hi = _mm_insert_ps(hi, _mm_load_ss(r.shape + x), 0x20);
        if (instant) // the erase probability in the last lane
            hi = _mm_insert_ps(hi, _mm_set_ss(halfToFloat(r.erase[x])), 0x30);
        _mm256_storeu_ps(r.cells + m * 8, _mm256_set_m128(hi, lo));
    }
}

__attribute__((target("avx2"))) void packAvx2(const BufferStack& s, const BlockSpan& b,
                                              const BlockView& v, bool instant, uint32_t* any) {
    const size_t cellCount = s.geometry().cellCount();
    for (int k = 0; k < kTileCells + 2; ++k) {
        const BlockRow r(s, b, k, v);
        packCellsAvx2(r, b, b.m0, b.m1, instant, cellCount);
        finishRow(r, b, instant, any);
    }
}

#define NPR_AVX512 "avx512f,avx512vl,avx512dq,avx512bw,avx2"

/// Sixteen cells from buffer column x of row r into its cells m.. m + 15: the channels loaded
/// sixteen cells at a time and transposed in registers, 18 permutes for what packCellsAvx2
/// does in about 100 instructions. Reads no float past the sixteen cells.
__attribute__((target(NPR_AVX512), always_inline)) inline void
packSixteenAvx512(const BlockRow& r, int x, int m, bool instant) {
    // Lane l of group q's first half: the RYB of cell 4q + l / 4 from the colour load or, in
    // lane 3 of each cell, its size (16 + the cell, from the size load). Group 3's colour load
    // ends with cell 15, so its cells start at float 4.
    alignas(64) static constexpr int32_t kLo[4][16] = {
        {0, 1, 2, 16, 3, 4, 5, 17, 6, 7, 8, 18, 9, 10, 11, 19},
        {0, 1, 2, 20, 3, 4, 5, 21, 6, 7, 8, 22, 9, 10, 11, 23},
        {0, 1, 2, 24, 3, 4, 5, 25, 6, 7, 8, 26, 9, 10, 11, 27},
        {4, 5, 6, 28, 7, 8, 9, 29, 10, 11, 12, 30, 13, 14, 15, 31}};
    // Shape and erase of cells 0-7, then 8-15, side by side.
    alignas(64) static constexpr int32_t kShapeErase[2][16] = {
        {0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23},
        {8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31}};
    const __m512 size = _mm512_loadu_ps(r.size + x);
    const __m512 shape = _mm512_loadu_ps(r.shape + x);
    // (maskz: GCC 12 warns that the unmasked form's undefined source is uninitialised)
    const __m512 erase =
        instant ? _mm512_maskz_cvtph_ps(
                      0xffff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.erase + x)))
                : _mm512_setzero_ps();
    const __m512d he[2] = {
        _mm512_castps_pd(_mm512_permutex2var_ps(shape, _mm512_load_si512(kShapeErase[0]), erase)),
        _mm512_castps_pd(_mm512_permutex2var_ps(shape, _mm512_load_si512(kShapeErase[1]), erase))};
    // A group's second halves (orientation, shape, erase) as pairs of floats, then two cells
    // a store: first halves and second halves alternating by 16 bytes.
    const __m512i hiIndex[2] = {_mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11),
                                _mm512_setr_epi64(0, 12, 1, 13, 2, 14, 3, 15)};
    const __m512i pairIndex[2] = {_mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11),
                                  _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15)};
    float* out = r.cells + size_t(m) * 8;
    for (int q = 0; q < 4; ++q) {
        const __m512 ryb = _mm512_loadu_ps(r.colour + 3 * x + (q < 3 ? 12 * q : 32));
        const __m512d lo =
            _mm512_castps_pd(_mm512_permutex2var_ps(ryb, _mm512_load_si512(kLo[q]), size));
        const __m512d ori = _mm512_castpd256_pd512(
            _mm256_loadu_pd(reinterpret_cast<const double*>(r.orientation + 2 * (x + 4 * q))));
        const __m512d hi = _mm512_permutex2var_pd(ori, hiIndex[q & 1], he[q >> 1]);
        _mm512_storeu_pd(reinterpret_cast<double*>(out + 32 * q),
                         _mm512_permutex2var_pd(lo, pairIndex[0], hi));
        _mm512_storeu_pd(reinterpret_cast<double*>(out + 32 * q + 16),
                         _mm512_permutex2var_pd(lo, pairIndex[1], hi));
    }
}

__attribute__((target(NPR_AVX512))) void packAvx512(const BufferStack& s, const BlockSpan& b,
                                                    const BlockView& v, bool instant,
                                                    uint32_t* any) {
    const size_t cellCount = s.geometry().cellCount();
    for (int k = 0; k < kTileCells + 2; ++k) {
        const BlockRow r(s, b, k, v);
        int m = b.m0;
        for (; b.m1 - m >= 16; m += 16)
            packSixteenAvx512(r, b.xs + m, m, instant);
        packCellsAvx2(r, b, m, b.m1, instant, cellCount);
        finishRow(r, b, instant, any);
    }
}

/// Which block copy runs: chosen by hand rather than by function multiversioning, which clang
/// 14 (the fuzz builds) does not link here; tests switch it to check each.
TileCopy& blockCopy() {
    static TileCopy copy =
        __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw")
            ? TileCopy::Avx512
        : __builtin_cpu_supports("avx2") ? TileCopy::Avx2
                                         : TileCopy::Plain;
    return copy;
}

void pack(const BufferStack& s, const BlockSpan& b, const BlockView& v, bool instant,
          uint32_t* any) {
    switch (blockCopy()) {
    case TileCopy::Avx512:
        return packAvx512(s, b, v, instant, any);
    case TileCopy::Avx2:
        return packAvx2(s, b, v, instant, any);
    case TileCopy::Plain:
        break;
    }
    packPlain(s, b, v, instant, any);
}

/// The chunk's records in columns (ByChannel), the taps' and the finishing lanes' vector
/// loops then load whole.
using Columns = ByChannel<Scratch::kChunk>;

/// The taps of `n` records of the tile whose block cell (0, 0) is buffer cell (xs, ys), in a
/// copy `side` cells a row, the records' words in sc.words: each record's top-left cell there
/// and its four weights, computed as scatteredTaps does. False if a record lies outside the
/// tile (its taps would leave it).
__attribute__((always_inline)) inline bool blockTaps(const BufferGeometry& g, int xs, int ys,
                                                     int side, uint32_t n, Scratch& sc) {
    const float scale = g.scale, maxU = float(g.width - 1), maxV = float(g.height - 1);
    int outside = 0;
    inGroups(
        n, [&](uint32_t b, uint32_t m) __attribute__((always_inline)) {
            const Word* __restrict px = sc.words + Columns::at(b, kWordX);
            const Word* __restrict py = sc.words + Columns::at(b, kWordY);
            int32_t* __restrict index = sc.index + b;
            float* __restrict w00 = sc.w00 + b;
            float* __restrict w10 = sc.w10 + b;
            float* __restrict w01 = sc.w01 + b;
            float* __restrict w11 = sc.w11 + b;
#pragma omp simd reduction(| : outside)
            for (uint32_t j = 0; j < m; ++j) {
                const float u = std::min(std::max(floatOf(px[j]) * scale - 0.5f, 0.0f), maxU);
                const float v = std::min(std::max(floatOf(py[j]) * scale - 0.5f, 0.0f), maxV);
                const int x0 = int(u), y0 = int(v);
                const float fx = u - float(x0), fy = v - float(y0);
                const int lx = x0 - xs, ly = y0 - ys;
                outside |= int(unsigned(lx) > unsigned(kTileCells)) |
                           int(unsigned(ly) > unsigned(kTileCells));
                index[j] = ly * side + lx;
                w00[j] = (1 - fx) * (1 - fy);
                w10[j] = fx * (1 - fy);
                w01[j] = (1 - fx) * fy;
                w11[j] = fx * fy;
            }
        });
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
/// tapSum sums each channel, then stored a channel at a time (ByChannel), eight records a
/// vector; the records past n of the last eight get zero sums.
__attribute__((always_inline)) inline void blockSums(const CellsView& v, Scratch& sc, uint32_t n,
                                                     bool motion) {
    const int kSide = v.side;
    // In locals (a memcpy may write any object, so the compiler reloaded these every record).
    const char* const ahead = sc.ahead;
    const size_t aheadBytes = sc.aheadBytes;
    float* __restrict sums = sc.sums;
    for (uint32_t j0 = 0; j0 < n; j0 += 8) {
        v8f r[8];
        for (uint32_t i = 0; i < 8; ++i) {
            const uint32_t j = j0 + i;
            if (j >= n) {
                r[i] = v8f{};
                continue;
            }
            if (size_t(j) * 64 < aheadBytes)
                __builtin_prefetch(ahead + size_t(j) * 64, 0, 3);
            const float* c = &v.cells[size_t(sc.index[j]) * 8];
            r[i] = load8(c) * sc.w00[j] + load8(c + 8) * sc.w10[j] +
                   load8(c + 8 * kSide) * sc.w01[j] + load8(c + 8 * kSide + 8) * sc.w11[j];
        }
        storeColumns<Scratch::kChunk>(r, j0, sums);
    }
    const size_t requested = std::min(sc.aheadBytes, size_t(n) * 64);
    sc.ahead += requested;
    sc.aheadBytes -= requested;
    if (!motion)
        return;
    for (uint32_t j = 0; j < n; ++j) {
        const float* c = &v.motion[size_t(sc.index[j]) * 2];
        const v2f s = load2(c) * sc.w00[j] + load2(c + 2) * sc.w10[j] +
                      load2(c + 2 * kSide) * sc.w01[j] + load2(c + 2 * kSide + 2) * sc.w11[j];
        std::memcpy(&sc.motionSums[j * 2], &s, sizeof s);
    }
}

/// The records of the tile whose block cell (0, 0) is buffer cell (xs, ys), sampled from copy
/// v (a block or a band); false if a record lies outside the tile.
__attribute__((always_inline)) inline bool
sampleCopy(const BufferGeometry& g, const LayerDefaults& d, const CellsView& v, int xs, int ys,
           const Primitive* prims, uint32_t n, const SampledFields& out,
           const InstantFields* instant, bool moving, Scratch& sc) {
    for (uint32_t a = 0; a < n; a += Scratch::kChunk) {
        const uint32_t m = std::min<uint32_t>(Scratch::kChunk, n - a);
        toColumns<Scratch::kChunk>(prims + a, m, sc.words);
        if (!blockTaps(g, xs, ys, v.side, m, sc))
            return false;
        blockSums(v, sc, m, moving);
        const SampledFields part{out.size + a, out.angle + a, out.shape + a, out.rgba + a,
                                 out.changed ? out.changed + a : nullptr};
        if (moving) {
            const InstantFields ipart{instant->erase + a, instant->motionX + a,
                                      instant->motionY + a};
            finishSums<Scratch::kChunk>(d, sc.sums, sc.motionSums, sc.words, m, part, &ipart);
        } else {
            sc.anyChanged |=
                finishSums<Scratch::kChunk>(d, sc.sums, sc.motionSums, sc.words, m, part, nullptr);
        }
    }
    return true;
}

/// sampleTile's block path; false if a record lies outside the tile.
__attribute__((always_inline)) inline bool
sampleBlock(const BufferStack& stack, const LayerDefaults& d, int t, const Primitive* prims,
            uint32_t n, const SampledFields& out, const InstantFields* instant, Scratch& sc,
            bool& moving) {
    const BufferGeometry& g = stack.geometry();
    const BlockSpan span(g, t);
    const BlockView view{sc.cells, sc.motion, Scratch::kSide};
    uint32_t any = 0;
    pack(stack, span, view, instant != nullptr, &any);
    moving = any != 0;
    return sampleCopy(g, d, {view.cells, view.motion, view.side}, span.xs, span.ys, prims, n, out,
                      instant, moving, sc);
}

} // namespace

void packBand(const BufferStack& stack, int first, int count, bool instant, TileBand& band) {
    const BlockSpan span(stack.geometry(), first, count);
    const size_t cells = size_t(span.side) * size_t(kTileCells + 2);
    if (band.cells.size() < cells * 8) {
        band.cells.resize(cells * 8);
        band.motion.resize(cells * 2);
    }
    band.first = first;
    band.count = count;
    band.any.assign(size_t(count), 0);
    // Erase and motion are looked at first: where both are zero (the common case, even where
    // they are marked) the band copies neither, and the sampler reads zero erase lanes.
    const BlockView view{band.cells.data(), band.motion.data(), span.side};
    uint32_t anywhere = 0;
    if (instant) {
        for (int k = 0; k < kTileCells + 2; ++k)
            instantBits(BlockRow(stack, span, k, view), span, band.any.data());
        for (uint32_t a : band.any)
            anywhere |= a;
    }
    band.instant = anywhere != 0;
    pack(stack, span, view, band.instant, band.any.data());
}

bool useTileCopy(TileCopy copy) {
    static const TileCopy best = blockCopy();
    if (int(copy) > int(best))
        return false;
    blockCopy() = copy;
    return true;
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) bool
sampleTile(const BufferStack& stack, const LayerDefaults& d, int tile, const Primitive* prims,
           uint32_t n, const SampledFields& out, const InstantFields* instant,
           TileSamplerScratch& scratch) {
    bool moving = false;
    scratch.changedFound = false;
    scratch.anyChanged = false;
    if (n >= kTileBlockMinimum &&
        sampleBlock(stack, d, tile, prims, n, out, instant, scratch, moving)) {
        scratch.changedFound = out.changed && !moving;
        return moving;
    }
    if (instant)
        sampleBatch(stack, d, prims, n, out, *instant);
    else
        sampleBatch(stack, d, prims, n, out);
    return instant != nullptr;
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) bool
sampleBandTile(const BufferStack& stack, const LayerDefaults& d, const TileBand& band, int i,
               const Primitive* prims, uint32_t n, const SampledFields& out,
               const InstantFields* instant, TileSamplerScratch& scratch) {
    const BufferGeometry& g = stack.geometry();
    const BlockSpan span(g, band.first, band.count);
    const int side = span.side;
    const float* cells = band.cells.data() + size_t(kTileCells * i) * 8;
    const float* motion = band.motion.data() + size_t(kTileCells * i) * 2;
    const bool moving = instant && band.instant && band.any[size_t(i)] != 0;
    scratch.changedFound = false;
    scratch.anyChanged = false;
    if (sampleCopy(g, d, {cells, motion, side}, span.xs + kTileCells * i, span.ys, prims, n, out,
                   instant, moving, scratch)) {
        scratch.changedFound = out.changed && !moving;
        return moving;
    }
    if (instant)
        sampleBatch(stack, d, prims, n, out, *instant);
    else
        sampleBatch(stack, d, prims, n, out);
    return instant != nullptr;
}

} // namespace npr

namespace npr {

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void
findChanged(const Primitive* __restrict p, uint32_t n, const SampledFields& sampled,
            uint32_t* __restrict changed) {
    const float* __restrict size = sampled.size;
    const float* __restrict angle = sampled.angle;
    const float* __restrict shape = sampled.shape;
    const uint32_t* __restrict rgba = sampled.rgba;
#pragma omp simd
    for (uint32_t j = 0; j < n; ++j)
        changed[j] = differs(wordsOf(p), j, size[j], angle[j], shape[j], rgba[j]);
}

} // namespace npr
