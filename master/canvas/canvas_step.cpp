// The step of the active layer's primitives: its dirty tiles revisited (in parallel over runs
// of tiles), sampled from blocks, bands or batches, and settled into the change set.
#include "canvas/canvas.h"
#include "canvas/direct_mode.h"
#include "canvas/primitive_sampler.h"
#include "core/hash.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace npr {

/// What every thread of a step reads: the active layer's buffers, records and defaults, and the
/// frame's constants.
struct Canvas::StepContext {
    const BufferStack& stack;
    PrimitiveStore& store;
    const LayerDefaults& defaults;
    uint64_t seed, frame;
    float maxX, maxY;
    const DirectBuffers* direct; ///< direct mode's buffers, or null
};

/// The dirty tiles that hold records go into dirtyList_, in tile order, and how many records
/// they hold, up to each, into dirtyUpTo_; returns how many tiles are dirty, empty ones included
/// (the change set counts them).
__attribute__((always_inline)) inline uint32_t
Canvas::collectDirtyTiles(const BufferStack& stack, const PrimitiveStore& store) {
    dirtyList_.clear();
    dirtyUpTo_.clear();
    const std::span<const int> dirty = stack.dirtyTiles();
    for (int t : dirty)
        if (store.tile(t).size() > 0)
            dirtyList_.push_back(t);
    // In tile order, so the change set gathered from the threads' runs is the same on every
    // run (the list is in the order tools marked them).
    if (!std::is_sorted(dirtyList_.begin(), dirtyList_.end()))
        std::sort(dirtyList_.begin(), dirtyList_.end());
    size_t records = 0;
    for (int t : dirtyList_)
        dirtyUpTo_.push_back(records += store.tile(t).size());
    return uint32_t(dirty.size());
}

/// Prefetches a tile the thread will revisit soon: its buffer cells (the instantaneous ones
/// too where they were written) and its records.
__attribute__((always_inline)) inline void Canvas::prefetchDirtyTile(const StepContext& step,
                                                                     int ahead) const {
    const BufferStack& stack = step.stack;
    stack.prefetchTile(ahead);
    if (stack.marks(ahead) & kMarkInstant) {
        stack.erase.prefetchTile(ahead);
        stack.motion.prefetchTile(ahead);
    }
    const auto records = step.store.tile(ahead);
    const char* bytes = reinterpret_cast<const char*>(records.data());
    for (size_t off = 0; off < records.size_bytes(); off += 64)
        __builtin_prefetch(bytes + off, 0, 3);
}

/// For sparse tiles: the cells under the records of tile `next` (its records were requested two
/// tiles ago), and the records of tile `later` (or none if negative).
__attribute__((always_inline)) inline void Canvas::prefetchSparseTiles(const StepContext& step,
                                                                       int next, int later) const {
    const BufferStack& stack = step.stack;
    const size_t w = size_t(geometry_.width);
    // Only the buffers written there are read (revisitSparse), unless erase or motion is.
    const uint8_t fields =
        stack.marks(next) & kMarkInstant ? kSampledFields : dirtyFields(stack, next);
    for (const Primitive& p : step.store.tile(next)) {
        const size_t cell = geometry_.cellAt(p.x, p.y);
        for (const size_t c : {cell, std::min(cell + w, geometry_.cellCount() - 1)}) {
            if (fields & kFieldColour)
                __builtin_prefetch(&stack.colour.cells()[c], 0, 3);
            if (fields & kFieldSize)
                __builtin_prefetch(&stack.size.cells()[c], 0, 3);
            if (fields & kFieldAngle)
                __builtin_prefetch(&stack.orientation.cells()[c], 0, 3);
            if (fields & kFieldShape)
                __builtin_prefetch(&stack.shape.cells()[c], 0, 3);
        }
    }
    if (later >= 0)
        __builtin_prefetch(step.store.tile(later).data(), 0, 3);
}

/// Samples the buffers for a tile's records into the thread's scratch; returns whether the
/// instantaneous buffers (erase, motion) hold values there and so were sampled too.
__attribute__((always_inline)) inline bool Canvas::sampleDenseTile(const StepContext& step,
                                                                   ThreadScratch& sc,
                                                                   const Primitive* records,
                                                                   uint32_t n, int t) {
    const BufferStack& stack = step.stack;
    sc.fit(n, false);
    const SampledFields fields{sc.size.data(), sc.angle.data(), sc.shape.data(), sc.rgba.data(),
                               sc.changed.data()};
    if (!(stack.marks(t) & kMarkInstant))
        return sampleTile(stack, step.defaults, t, records, n, fields, nullptr, *sc.block);
    // One pass samples everything at the current places; then the erase dice, and the few
    // primitives that move are sampled again where they land.
    sc.fit(n, true);
    const InstantFields instant{sc.erase.data(), sc.motionX.data(), sc.motionY.data()};
    return sampleTile(stack, step.defaults, t, records, n, fields, &instant, *sc.block);
}

/// The sampled fields of one tile's records in a thread's scratch: from `base` on.
struct SampledAt {
    float *size, *angle, *shape;
    uint32_t* rgba;
    const float *erase, *motionX, *motionY;
    template <class Scratch>
    SampledAt(Scratch& sc, uint32_t base, bool instant)
        : size(sc.size.data() + base), angle(sc.angle.data() + base), shape(sc.shape.data() + base),
          rgba(sc.rgba.data() + base), erase(instant ? sc.erase.data() + base : nullptr),
          motionX(instant ? sc.motionX.data() + base : nullptr),
          motionY(instant ? sc.motionY.data() + base : nullptr) {}
};

/// Record j of a revisited tile after its erase dice and motion: direct mode, then what
/// changed into the record and the thread's updates.
__attribute__((always_inline)) inline void settleRecord(Primitive& p, const SampledAt& f,
                                                        uint32_t j, uint8_t moved,
                                                        const DirectBuffers* direct,
                                                        const BufferGeometry& g,
                                                        std::vector<PrimitiveUpdate>& updates) {
    if (direct || (p.flags & kPrimitiveDirect))
        applyDirect(direct, g.cellAt(p.x, p.y), p, f.size[j], f.angle[j], f.shape[j], f.rgba[j]);
    const uint8_t mask =
        uint8_t(changedFields(p, f.size[j], f.angle[j], f.shape[j], f.rgba[j]) | moved);
    if (!mask)
        return;
    p.size = f.size[j];
    p.angle = f.angle[j];
    p.shape = f.shape[j];
    p.rgba = f.rgba[j];
    if (!(p.flags & kPrimitiveNew))
        updates.push_back({mask, p});
}

/// Calls settle(j) for each j < n whose changed[j] is not zero, in order: sixteen at a time
/// turned into the bits of a mask, then its set bits visited (a branch per changed record
/// that the CPU cannot guess costs more than the settling; most records keep every field).
template <class Settle>
__attribute__((always_inline)) inline void forEachChanged(const uint32_t* changed, uint32_t n,
                                                          Settle&& settle) {
    for (uint32_t j = 0; j < n; j += 16) {
        const uint32_t m = std::min(16u, n - j);
        uint32_t bits = 0;
        for (uint32_t i = 0; i < m; ++i)
            bits |= uint32_t(changed[j + i] != 0) << i;
        for (; bits != 0; bits &= bits - 1)
            settle(j + uint32_t(__builtin_ctz(bits)));
    }
}

/// Revisits one dirty tile's records: the sampled fields are in the thread's scratch from
/// `base` on (with erase and motion if `instant`; with which changed in sc.changed if
/// `changedFound`, and none did unless `anyChanged`). The erase dice and motion, then the
/// sampled fields; what changed goes to the thread's scratch.
__attribute__((always_inline)) inline void Canvas::settleTile(const StepContext& step,
                                                              ThreadScratch& sc, int t,
                                                              uint32_t base, bool instant,
                                                              bool changedFound, bool anyChanged) {
    const std::span<Primitive> list = step.store.tile(t);
    const auto n = uint32_t(list.size());
    sc.visited += n;
    const SampledAt f(sc, base, instant);
    const DirectBuffers* direct =
        step.direct && (step.stack.marks(t) & kMarkDirect) ? step.direct : nullptr;
    if (!instant && !direct) {
        if (!changedFound) // vector lanes find the records to settle
            findChanged(list.data(), n, {f.size, f.angle, f.shape, f.rgba}, sc.changed.data());
        else if (!anyChanged)
            return;
        forEachChanged(sc.changed.data(), n, [&](uint32_t j) {
            settleRecord(list[j], f, j, 0, nullptr, geometry_, sc.updates);
        });
        return;
    }
    for (uint32_t j = 0; j < n; ++j) {
        Primitive& p = list[j];
        uint8_t moved = 0;
        if (instant && (f.erase[j] != 0.0f || f.motionX[j] != 0.0f || f.motionY[j] != 0.0f)) {
            if (f.erase[j] > 0.0f && hashUnit(step.seed, step.frame, p.id) < f.erase[j]) {
                sc.ops.push_back({t, j, false});
                if (!(p.flags & kPrimitiveNew))
                    sc.removed.push_back(p.id);
                continue;
            }
            const float nx = std::clamp(p.x + f.motionX[j], 0.0f, step.maxX);
            const float ny = std::clamp(p.y + f.motionY[j], 0.0f, step.maxY);
            if (nx != p.x || ny != p.y) {
                p.x = nx;
                p.y = ny;
                moved = kFieldPosition;
                if (geometry_.tileAt(nx, ny) != t)
                    sc.ops.push_back({t, j, true});
                sampleBatch(step.stack, step.defaults, &p, 1,
                            {&f.size[j], &f.angle[j], &f.shape[j], &f.rgba[j]});
            }
        }
        settleRecord(p, f, j, moved, direct, geometry_, sc.updates);
    }
}

/// Revisits one dense tile: sampled from its block (sampleTile), then settled.
__attribute__((always_inline)) inline void Canvas::revisitTile(const StepContext& step,
                                                               ThreadScratch& sc, int t) {
    const std::span<Primitive> list = step.store.tile(t);
    const bool instant = sampleDenseTile(step, sc, list.data(), uint32_t(list.size()), t);
    if (!instant && (step.stack.marks(t) & kMarkInstant))
        sc.instantZero.push_back(t); // the block's copy found both zero
    settleTile(step, sc, t, 0, instant, sc.block->changedFound, sc.block->anyChanged);
}

/// From this many consecutive dense tiles of one tile row on, they are copied as a band.
constexpr int kBandMinimum = 8;
/// A tile of a band is dense from this many records on, fewer than a block of its own needs
/// (kTileBlockMinimum): a band's copy streams, and tap by tap, the records of a sparse tile
/// wait on cells scattered over 18 buffer rows. (Measured: BM_StepAllDirty/100000, about 17
/// records a tile, 3.6 to 2.3 ms; /16000, about 3 a tile, stays in batches: with bands from 1
/// record on it took 2.2 ms instead of 0.85.)
constexpr size_t kBandTileMinimum = 8;
/// Where only some buffers were written (a colour dab: colour) and neither erase, motion nor
/// direct mode acts, a tile is copied as a block or in a band only from this many records:
/// a block or band copies the cells of every buffer, a sparse batch reads only the written
/// buffers' cells under its records. (Measured in alternating runs, minima: BM_StepWideDab/
/// 100000, about 17 records a tile, 0.52 of blocks and bands from 24 and 8; BM_StepOneDab/
/// 100000 0.77; at a million, 172 a tile, no change.)
constexpr size_t kFewFieldsDenseMinimum = 96;

/// Whether tile t's n records are enough for a block, a band or its cells loaded ahead whole
/// (`minimum` of them), counting from kFewFieldsDenseMinimum instead where a sparse batch
/// would sample only some fields there (fewer buffers than all were written, and nothing
/// erases, moves or is set directly). The marks are read only for counts in between.
__attribute__((always_inline)) inline bool denseEnough(const BufferStack& stack, int t, size_t n,
                                                       size_t minimum) {
    if (n < minimum)
        return false;
    if (n >= kFewFieldsDenseMinimum)
        return true;
    const uint8_t marks = stack.marks(t);
    return (marks & kSampledFields) == kSampledFields || (marks & (kMarkInstant | kMarkDirect));
}

/// How many dirty tiles from dirtyList_[k] on (before `end`) are dense enough for a band and
/// consecutive in one tile row.
__attribute__((always_inline)) inline int Canvas::denseRun(const StepContext& step, int k,
                                                           int end) const {
    const int first = dirtyList_[size_t(k)];
    const auto dense = [&](int t) {
        return denseEnough(step.stack, t, step.store.tile(t).size(), kBandTileMinimum);
    };
    if (!dense(first))
        return 0; // sparse: no division
    const int row = first / geometry_.tilesX;
    int n = 0;
    while (k + n < end && dirtyList_[size_t(k + n)] == first + n &&
           (first + n) / geometry_.tilesX == row && dense(first + n))
        ++n;
    return n;
}

/// How many tiles ahead a band's sampler requests records: the first this many before the band
/// is copied, then, as it samples tile i, tile i + this. (Measured: BM_StepAllDirty/1000000
/// 6-7 % faster at three than at one, in alternating runs; four is no better.)
constexpr int kBandRecordLead = 3;

/// Revisits `count` consecutive dense tiles of one tile row from dirtyList_[k]: their cells
/// copied as one band (each buffer row read in one run, which the hardware prefetcher
/// streams), then each tile sampled from it and settled; the sampler requests records
/// kBandRecordLead tiles ahead as it goes.
__attribute__((always_inline)) inline void
Canvas::revisitBand(const StepContext& step, ThreadScratch& sc, int k, int count) {
    const BufferStack& stack = step.stack;
    const int first = dirtyList_[size_t(k)];
    bool instant = false;
    for (int i = 0; i < count; ++i)
        instant |= (stack.marks(first + i) & kMarkInstant) != 0;
    TileSamplerScratch& block = *sc.block;
    const auto requestRecords = [&](int i) {
        const auto records = step.store.tile(first + i);
        block.ahead = reinterpret_cast<const char*>(records.data());
        block.aheadBytes = records.size_bytes();
    };
    for (int i = 0; i < std::min(kBandRecordLead, count); ++i) {
        requestRecords(i);
        block.requestRest(); // the first tiles' records while the band is copied
    }
    packBand(stack, first, count, instant, sc.band);
    for (int i = 0; i < count; ++i) {
        if (i + kBandRecordLead < count)
            requestRecords(i + kBandRecordLead);
        const int t = first + i;
        const std::span<Primitive> list = step.store.tile(t);
        const auto n = uint32_t(list.size());
        sc.fit(n, false);
        const SampledFields fields{sc.size.data(), sc.angle.data(), sc.shape.data(), sc.rgba.data(),
                                   sc.changed.data()};
        bool moving = false;
        if (stack.marks(t) & kMarkInstant) {
            sc.fit(n, true);
            const InstantFields now{sc.erase.data(), sc.motionX.data(), sc.motionY.data()};
            moving = sampleBandTile(stack, step.defaults, sc.band, i, list.data(), n, fields, &now,
                                    *sc.block);
            if (!moving)
                sc.instantZero.push_back(t); // the band's copy found both zero
        } else {
            sampleBandTile(stack, step.defaults, sc.band, i, list.data(), n, fields, nullptr,
                           *sc.block);
        }
        block.requestRest();
        settleTile(step, sc, t, 0, moving, block.changedFound, block.anyChanged);
    }
}

/// Settles the batch tiles [first, end) of the thread's sparse batch at once when none of them
/// has erase, motion or direct cells: one findChanged over their records, then only the records
/// that changed are written back to the store (a tile of a few records would not fill the
/// vector lanes on its own).
__attribute__((always_inline)) inline void Canvas::settleBatch(ThreadScratch& sc, size_t first,
                                                               size_t end) {
    const uint32_t from = sc.batchTiles[first].base;
    const uint32_t to = end < sc.batchTiles.size() ? sc.batchTiles[end].base : sc.batchCount;
    const uint32_t n = to - from;
    sc.visited += n;
    const SampledAt f(sc, from, false);
    findChanged(sc.batch.data() + from, n, {f.size, f.angle, f.shape, f.rgba}, sc.changed.data());
    Primitive* const* source = sc.batchSource.data() + from;
    forEachChanged(sc.changed.data(), n, [&](uint32_t i) {
        settleRecord(*source[i], f, i, 0, nullptr, geometry_, sc.updates);
    });
}

/// Adds sparse tile t's records to the thread's batch: only those over the cells marked there
/// (BufferStack::dirtyCells; the others would sample what they hold), unless erase, motion or
/// direct mode may act in the tile, which settleTile then takes whole. A tile with none over
/// them is not revisited.
__attribute__((always_inline)) inline void Canvas::batchTile(const StepContext& step,
                                                             ThreadScratch& sc, int t) {
    const BufferStack& stack = step.stack;
    const std::span<Primitive> list = step.store.tile(t);
    const auto n = uint32_t(list.size());
    const uint8_t marks = stack.marks(t);
    const bool instant = marks & kMarkInstant;
    const bool direct = step.direct && (marks & kMarkDirect);
    const uint8_t fields = dirtyFields(stack, t);
    const TileCells cells = stack.dirtyCells(t);
    const uint32_t base = sc.batchCount;
    if (sc.batch.size() < base + n) { // room for a batch and a tile from now on
        sc.batch.resize(
            std::max<size_t>(ThreadScratch::kBatchRecords + kFewFieldsDenseMinimum, base + n));
        sc.batchSource.resize(sc.batch.size());
    }
    Primitive* out = sc.batch.data() + base;
    Primitive** source = sc.batchSource.data() + base;
    if (instant || direct || cells.whole()) {
        sc.batchTiles.push_back({t, base, fields, instant, direct, false});
        for (uint32_t j = 0; j < n; ++j) // a few records: no call to memmove
            out[j] = list[j], source[j] = &list[j];
        sc.batchCount += n;
        return;
    }
    // Every record is copied and the count moves on past those over the cells: a branch on
    // the record's place would wait for its load and be guessed wrong half the time.
    const BufferGeometry& g = geometry_;
    const int cx0 = (t % g.tilesX) * kTileCells, cy0 = (t / g.tilesX) * kTileCells;
    uint32_t kept = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const Primitive& p = list[j];
        const int cx = std::clamp(int(p.x * g.scale), 0, g.width - 1) - cx0,
                  cy = std::clamp(int(p.y * g.scale), 0, g.height - 1) - cy0;
        out[kept] = p;
        source[kept] = &list[j];
        kept += uint32_t(cells.holds(cx, cy));
    }
    sc.batchCount += kept;
    if (kept > 0)
        sc.batchTiles.push_back({t, base, fields, false, false, true});
}

/// Revisits the sparse tiles gathered in the thread's batch (consecutive in its run): their
/// few records each are sampled in one call, so the vector lanes are full and a tile costs no
/// call of its own, then settled (each tile in order where erase, motion or direct mode may
/// act there, else all at once).
__attribute__((always_inline)) inline void Canvas::revisitSparse(const StepContext& step,
                                                                 ThreadScratch& sc) {
    const BufferStack& stack = step.stack;
    const uint32_t n = sc.batchCount;
    bool instant = false, direct = false;
    uint8_t dirty = 0;
    for (const auto& b : sc.batchTiles) {
        instant |= b.instant;
        direct |= b.direct;
        dirty |= b.fields;
    }
    sc.fit(n, false);
    const SampledFields fields{sc.size.data(), sc.angle.data(), sc.shape.data(), sc.rgba.data()};
    // Erase and motion are zero under the records of a tile neither marks (a write marks the
    // tiles a cell of margin around it), so sampling them for the whole batch changes nothing.
    // Where only some buffers were written (a colour dab: colour), and nothing is set
    // directly, only their fields can change: the others are not read, nor the cells under them.
    if (instant) {
        sc.fit(n, true);
        sampleBatch(stack, step.defaults, sc.batch.data(), n, fields,
                    {sc.erase.data(), sc.motionX.data(), sc.motionY.data()});
    } else if (!direct && dirty != kSampledFields) {
        sampleSome(stack, step.defaults, sc.batch.data(), n, fields, dirty);
    } else {
        sampleBatch(stack, step.defaults, sc.batch.data(), n, fields);
    }
    if (!instant && !direct)
        settleBatch(sc, 0, sc.batchTiles.size());
    else
        for (size_t k = 0; k < sc.batchTiles.size(); ++k) {
            const auto& b = sc.batchTiles[k];
            if (b.culled)
                settleBatch(sc, k, k + 1); // neither instant nor direct
            else
                settleTile(step, sc, b.tile, b.base, b.instant, false);
        }
    sc.batchCount = 0;
    sc.batchTiles.clear();
}

/// From this many records a tile's records touch most of its cells, so its cells are loaded
/// ahead whole; below it, only the cells under its records. (Measured: 16 is a little faster
/// at a million primitives than the block path's own threshold, kTileBlockMinimum.)
constexpr size_t kWholeTilePrefetch = 16;

/// Revisits every tile of dirtyList_, in parallel when there is enough work; each thread's
/// results go to its own scratch.
__attribute__((always_inline)) inline void Canvas::revisitDirtyTiles(const StepContext& step) {
    const int tiles = int(dirtyList_.size());
    const int threads = int(scratch_.size());
    for (auto& sc : scratch_)
        sc.ops.clear(), sc.removed.clear(), sc.updates.clear(), sc.instantZero.clear(),
            sc.visited = 0;
    // A few hundred primitives are done before a second thread would have started; without a
    // parallel region at all, a step after one small dab costs a few microseconds. All their
    // records are requested at once, and nothing more ahead: per tile, loading the cells under
    // a sparse tile's records ahead cost more than it saved.
    if (dirtyUpTo_.empty() || dirtyUpTo_.back() <= 2048) {
        for (int t : dirtyList_) {
            const auto records = step.store.tile(t);
            const char* bytes = reinterpret_cast<const char*>(records.data());
            for (size_t off = 0; off < records.size_bytes(); off += 64)
                __builtin_prefetch(bytes + off, 0, 3);
        }
        revisitRun(step, scratch_[0], 0, tiles, false);
        return;
    }
    // Each thread takes a contiguous run of dirty tiles, as long as split_ says: concatenating
    // the threads' results in thread order gives tile order whatever the thread count and the
    // runs' lengths, so change sets are deterministic.
    split_.split(dirtyUpTo_);
    bool timed = true;
#pragma omp parallel num_threads(threads)
    {
        // A copy private to the thread: the compiler keeps its constants in registers across
        // the sampler's calls, as it kept the step's locals (shared, it reloads them per tile).
        const StepContext own = step;
        const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
        const auto start = std::chrono::steady_clock::now();
        if (nt == threads) {
            revisitRun(own, scratch_[size_t(tid)], split_.begin(tid), split_.end(tid), true);
        } else { // fewer threads than asked for: even runs, and nothing to learn from
            revisitRun(own, scratch_[size_t(tid)], int(int64_t(tiles) * tid / nt),
                       int(int64_t(tiles) * (tid + 1) / nt), true);
#pragma omp atomic write
            timed = false;
        }
        split_.took(
            tid, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    if (timed)
        split_.learn(dirtyUpTo_);
}

/// Revisits the tiles dirtyList_[begin, end) into one thread's scratch, loading ahead: a dense
/// tile's cells and records two tiles ahead; with `ahead`, for sparse ones (their records touch
/// only the cells under them, and a tile takes a few hundred nanoseconds), the records eight
/// tiles ahead and the cells under the records four ahead.
__attribute__((always_inline)) inline void
Canvas::revisitRun(const StepContext& step, ThreadScratch& sc, int begin, int end, bool ahead) {
    const auto tileAt = [&](int k) { return dirtyList_[size_t(k)]; };
    if (ahead)
        for (int k = begin; k < std::min(end, begin + 8); ++k)
            __builtin_prefetch(step.store.tile(tileAt(k)).data(), 0, 3);
    for (int k = begin; k < end; ++k) {
        if (const int run = denseRun(step, k, end); run >= kBandMinimum) {
            if (!sc.batchTiles.empty()) // in tile order: the sparse tiles before these first
                revisitSparse(step, sc);
            revisitBand(step, sc, k, run);
            k += run - 1;
            continue;
        }
        const auto loadsWhole = [&](int later) {
            return denseEnough(step.stack, later, step.store.tile(later).size(),
                               kWholeTilePrefetch);
        };
        if (k + 2 < end && loadsWhole(tileAt(k + 2)))
            prefetchDirtyTile(step, tileAt(k + 2));
        if (ahead && k + 4 < end && !loadsWhole(tileAt(k + 4)))
            prefetchSparseTiles(step, tileAt(k + 4), k + 8 < end ? tileAt(k + 8) : -1);
        const int t = tileAt(k);
        const std::span<Primitive> list = step.store.tile(t);
        if (!denseEnough(step.stack, t, list.size(), kTileBlockMinimum)) {
            batchTile(step, sc, t);
            if (sc.batchCount >= ThreadScratch::kBatchRecords)
                revisitSparse(step, sc);
            continue;
        }
        if (!sc.batchTiles.empty()) // in tile order: the sparse tiles before this one first
            revisitSparse(step, sc);
        revisitTile(step, sc, t);
    }
    if (!sc.batchTiles.empty())
        revisitSparse(step, sc);
}

/// The threads' removals and moves, last first: within a tile that is descending slot order,
/// so a swap-removal never disturbs a slot still to be visited.
__attribute__((always_inline)) inline void Canvas::applyStoreOps(PrimitiveStore& store) {
    for (auto sc = scratch_.rbegin(); sc != scratch_.rend(); ++sc)
        for (auto op = sc->ops.rbegin(); op != sc->ops.rend(); ++op) {
            if (op->move)
                store.moveAt(op->tile, op->slot);
            else
                store.removeAt(op->tile, op->slot);
        }
}

/// Erase and motion of the tiles the copies found zero are not zeroed again at the step's end
/// (they hold zeros where a tool marked them but wrote nothing, or where a test or benchmark
/// marked them all).
__attribute__((always_inline)) inline void Canvas::skipZeroing(BufferStack& stack) {
    for (const ThreadScratch& sc : scratch_)
        for (int t : sc.instantZero) {
            stack.erase.clearTile(t);
            stack.motion.clearTile(t);
        }
}

/// The threads' results into the change set, in thread order (which is tile order).
__attribute__((always_inline)) inline void Canvas::gatherStepResults(ChangeSet& out) const {
    for (const ThreadScratch& sc : scratch_) {
        out.removed.insert(out.removed.end(), sc.removed.begin(), sc.removed.end());
        out.updated.insert(out.updated.end(), sc.updates.begin(), sc.updates.end());
        out.visited += sc.visited;
    }
}

const ChangeSet& Canvas::step() {
    // The two change sets trade places and the new pending one is emptied: their vectors keep
    // their capacity, so a step allocates nothing once the canvas has warmed up.
    std::swap(lastChanges_, changes_);
    changes_.clear();
    changes_.frame = 0;
    changes_.layer = 0;
    ChangeSet& out = lastChanges_;
    out.frame = frame_;
    if (!active_) {
        ++frame_;
        return out;
    }
    Layer& layer = *active_;
    BufferStack& stack = *layer.stack;
    PrimitiveStore& store = layer.primitives;
    out.layer = layer.id;

    out.dirtyTiles = collectDirtyTiles(stack, store);
    // An open undo record keeps every tile the step is about to revisit as it was.
    if (undo_ && undo_->open())
        for (int t : dirtyList_)
            store.beforeWrite(t);

    const LayerDefaults defaults = layer.defaults;
    const StepContext context{stack,
                              store,
                              defaults,
                              config_.seed,
                              frame_,
                              float(geometry_.canvasWidth),
                              float(geometry_.canvasHeight),
                              stack.direct()};
    revisitDirtyTiles(context);
    applyStoreOps(store);
    gatherStepResults(out);
    // New records, as they are now, sorted by id; one erased in its first step is never reported.
    store.takeNew(out.created);
    out.createdLayer.resize(out.created.size(), layer.id);
    stepLines(layer, out);

    skipZeroing(stack);
    stack.finishStep();
    ++frame_;
    if (closeAfterStep_) {
        closeAfterStep_ = false;
        if (gestures_ == 0 && undo_)
            undo_->end();
    }
    return out;
}

} // namespace npr
