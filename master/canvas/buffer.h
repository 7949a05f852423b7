// Buffer<T>: one interaction buffer, a 2D grid over the canvas with bilinear sampling and dirty
// tiles.
#pragma once

#include "canvas/half.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <vector>

#include <sys/mman.h>

namespace npr {

/// The allocator of a buffer's cells: a large buffer is put on 2 MB pages where the kernel
/// allows it (transparent huge pages on request). A step reads 18 rows of every buffer per
/// tile, each row on its own 4 KB page: with small pages most of those reads miss the TLB.
template <class T> struct CellAllocator {
    using value_type = T;
    static constexpr size_t kHuge = size_t(2) << 20;
    CellAllocator() = default;
    template <class U> CellAllocator(const CellAllocator<U>&) {}
    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < 2 * kHuge)
            return std::allocator<T>().allocate(n);
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        void* p = std::aligned_alloc(kHuge, rounded);
        if (!p)
            throw std::bad_alloc();
        ::madvise(p, rounded, MADV_HUGEPAGE); // a hint: without it, small pages
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) {
        if (n * sizeof(T) < 2 * kHuge)
            std::allocator<T>().deallocate(p, n);
        else
            std::free(p);
    }
    template <class U> bool operator==(const CellAllocator<U>&) const { return true; }
};

/// Buffers are split into square tiles of this many cells. A tile is the unit of change
/// tracking: tools mark tiles dirty, the step revisits only primitives bucketed in dirty tiles.
inline constexpr int kTileCells = 16;

/// Where a buffer lies over the canvas. All buffers of one stack share one geometry, so one
/// set of bilinear taps serves every buffer sampled at a primitive's position.
struct BufferGeometry {
    int canvasWidth = 0, canvasHeight = 0; ///< canvas pixels
    float scale = 1.0f;                    ///< cells per canvas pixel: 1, 1/2 or 1/4
    int width = 0, height = 0;             ///< cells
    int tilesX = 0, tilesY = 0;

    static BufferGeometry make(int canvasWidth, int canvasHeight, float scale) {
        BufferGeometry g;
        g.canvasWidth = canvasWidth;
        g.canvasHeight = canvasHeight;
        g.scale = scale;
        g.width = std::max(1, int(std::ceil(float(canvasWidth) * scale)));
        g.height = std::max(1, int(std::ceil(float(canvasHeight) * scale)));
        g.tilesX = (g.width + kTileCells - 1) / kTileCells;
        g.tilesY = (g.height + kTileCells - 1) / kTileCells;
        return g;
    }
    size_t cellCount() const { return size_t(width) * size_t(height); }
    int tileCount() const { return tilesX * tilesY; }
    /// Canvas pixels across one tile.
    float tileSpan() const { return float(kTileCells) / scale; }
    /// The index of the cell under a canvas position (clamped to the buffer).
    size_t cellAt(float x, float y) const {
        const int cx = std::clamp(int(x * scale), 0, width - 1);
        const int cy = std::clamp(int(y * scale), 0, height - 1);
        return size_t(cy) * size_t(width) + size_t(cx);
    }
    /// The tile a canvas position is bucketed in (clamped to the canvas).
    int tileAt(float x, float y) const {
        const int tx = std::clamp(int(x * scale) / kTileCells, 0, tilesX - 1);
        const int ty = std::clamp(int(y * scale) / kTileCells, 0, tilesY - 1);
        return ty * tilesX + tx;
    }
    /// Cell centres sit at (i + 0.5) / scale in canvas pixels.
    glm::vec2 cellCentre(int cx, int cy) const {
        return {(float(cx) + 0.5f) / scale, (float(cy) + 0.5f) / scale};
    }
};

/// The four cells and weights of a bilinear sample at one canvas position, clamped at edges.
struct BilinearTaps {
    uint32_t i00, i10, i01, i11;
    float w00, w10, w01, w11;

    static BilinearTaps at(const BufferGeometry& g, float x, float y) {
        const float u = std::clamp(x * g.scale - 0.5f, 0.0f, float(g.width - 1));
        const float v = std::clamp(y * g.scale - 0.5f, 0.0f, float(g.height - 1));
        const int x0 = int(u), y0 = int(v);
        const int x1 = std::min(x0 + 1, g.width - 1), y1 = std::min(y0 + 1, g.height - 1);
        const float fx = u - float(x0), fy = v - float(y0);
        BilinearTaps t;
        const uint32_t row0 = uint32_t(y0) * uint32_t(g.width),
                       row1 = uint32_t(y1) * uint32_t(g.width);
        t.i00 = row0 + uint32_t(x0);
        t.i10 = row0 + uint32_t(x1);
        t.i01 = row1 + uint32_t(x0);
        t.i11 = row1 + uint32_t(x1);
        t.w00 = (1 - fx) * (1 - fy);
        t.w10 = fx * (1 - fy);
        t.w01 = (1 - fx) * fy;
        t.w11 = fx * fy;
        return t;
    }
};

/// Cells of one tile, [x0, x1] x [y0, y1] counted from its corner (0 to kTileCells - 1).
struct TileCells {
    uint8_t x0 = 0, y0 = 0, x1 = kTileCells - 1, y1 = kTileCells - 1; ///< the whole tile
    bool whole() const {
        return x0 == 0 && y0 == 0 && x1 == kTileCells - 1 && y1 == kTileCells - 1;
    }
    /// Whether the cell (cx, cy), counted from the tile's corner, is inside.
    bool holds(int cx, int cy) const { return cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1; }
};

/// The tiles any buffer of a stack marked dirty since the last step, in the order first
/// marked: the step and its clearing visit these, so their cost follows what was painted, not
/// the size of the canvas. With each, which buffers marked it (each buffer's own bit, one byte
/// a tile: a step asks this of every tile it revisits, and the byte was written by the dab, so
/// it is in cache where seven flag arrays of their own were not), and the bounds of the cells
/// marked in it (by any buffer), grown by the cell of margin a bilinear sample reaches: only
/// the records over those cells can sample anything new.
struct DirtyTileList {
    std::vector<uint8_t> marks;   ///< per tile: the bits of the buffers that marked it (0: none)
    std::vector<TileCells> cells; ///< per listed tile: the bounds of its cells marked
    std::vector<int> tiles;
    explicit DirtyTileList(int tileCount) : marks(size_t(tileCount), 0), cells(size_t(tileCount)) {}
    /// Buffer `mark` (not zero) marked cells c of tile t.
    void add(int t, TileCells c, uint8_t mark) {
        TileCells& u = cells[size_t(t)];
        uint8_t& m = marks[size_t(t)];
        if (!m) {
            m = mark;
            tiles.push_back(t);
            u = c;
            return;
        }
        m |= mark;
        u.x0 = std::min(u.x0, c.x0), u.y0 = std::min(u.y0, c.y0);
        u.x1 = std::max(u.x1, c.x1), u.y1 = std::max(u.y1, c.y1);
    }
    void clear() {
        for (int t : tiles)
            marks[size_t(t)] = 0;
        tiles.clear();
    }
};

/// Copy-on-write of a buffer's tiles for undo: each tile's cells as they were before its first
/// write since the log was attached (kTileCells squared cells a tile, edge tiles padded).
template <class T> struct TileLog {
    std::vector<uint8_t> saved; ///< per tile: 1 once its cells are in `before`
    std::vector<int> tiles;     ///< in the order saved
    std::vector<T> before;      ///< kTileCells * kTileCells cells per entry of `tiles`
};

template <class T> class Buffer {
  public:
    using value_type = T;

    explicit Buffer(const BufferGeometry& geometry, T fillValue = T(0))
        : geometry_(geometry), cells_(geometry.cellCount(), fillValue),
          dirty_(size_t(geometry.tileCount()), 0) {}
    // A buffer notes its dirty tiles in its stack's list and its writes in an undo log: a copy
    // would write into both behind their owner's back.
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    const BufferGeometry& geometry() const { return geometry_; }
    int width() const { return geometry_.width; }
    int height() const { return geometry_.height; }

    T& at(int x, int y) { return cells_[size_t(y) * size_t(geometry_.width) + size_t(x)]; }
    const T& at(int x, int y) const {
        return cells_[size_t(y) * size_t(geometry_.width) + size_t(x)];
    }
    T* row(int y) { return cells_.data() + size_t(y) * size_t(geometry_.width); }
    std::span<T> cells() { return cells_; }
    std::span<const T> cells() const { return cells_; }

    T sample(const BilinearTaps& t) const {
        return cells_[t.i00] * t.w00 + cells_[t.i10] * t.w10 + cells_[t.i01] * t.w01 +
               cells_[t.i11] * t.w11;
    }
    /// Bilinear sample at canvas coordinates.
    T sample(float x, float y) const { return sample(BilinearTaps::at(geometry_, x, y)); }

    /// Marks the tiles holding cells [x0, x1] x [y0, y1] (inclusive) dirty, grown by one cell:
    /// a primitive near a tile edge samples the neighbouring tile's cells bilinearly. The
    /// stack's list keeps, per tile, the bounds of those grown cells in it: a record whose
    /// cell lies outside samples none of the cells written.
    void markDirtyCells(int x0, int y0, int x1, int y1) {
        const int gx0 = std::max(0, x0 - 1), gy0 = std::max(0, y0 - 1);
        const int gx1 = std::min(geometry_.width - 1, x1 + 1),
                  gy1 = std::min(geometry_.height - 1, y1 + 1);
        for (int ty = gy0 / kTileCells; ty <= gy1 / kTileCells; ++ty)
            for (int tx = gx0 / kTileCells; tx <= gx1 / kTileCells; ++tx) {
                const int cx = tx * kTileCells, cy = ty * kTileCells;
                const TileCells c{uint8_t(std::max(gx0 - cx, 0)), uint8_t(std::max(gy0 - cy, 0)),
                                  uint8_t(std::min(gx1 - cx, kTileCells - 1)),
                                  uint8_t(std::min(gy1 - cy, kTileCells - 1))};
                markTileCells(ty * geometry_.tilesX + tx, c);
            }
    }
    void markAllDirty() {
        for (int t = 0; t < geometry_.tileCount(); ++t)
            markTileDirty(t);
    }
    /// From now on every tile marked dirty is also noted in `list` (the stack's; null: none),
    /// with this buffer's bit `mark` (not zero).
    void setDirtyList(DirtyTileList* list, uint8_t mark) {
        list_ = list;
        mark_ = mark;
    }

    /// Asks the CPU to start loading a tile's cells and the one-cell margin around it that a
    /// bilinear sample of its records reaches (every cache line of them). Rows of a tile lie a
    /// whole buffer row apart, too far for the hardware prefetcher, so the step requests the
    /// next tile while it works on the current one.
    void prefetchTile(int tile) const {
        const int tx = tile % geometry_.tilesX, ty = tile / geometry_.tilesX;
        const int x0 = std::max(0, tx * kTileCells - 1),
                  x1 = std::min(geometry_.width, tx * kTileCells + kTileCells + 1);
        const int y0 = std::max(0, ty * kTileCells - 1),
                  y1 = std::min(geometry_.height, ty * kTileCells + kTileCells + 1);
        for (int y = y0; y < y1; ++y) {
            const T* rowStart = cells_.data() + size_t(y) * size_t(geometry_.width);
            const uintptr_t begin = reinterpret_cast<uintptr_t>(rowStart + x0) & ~uintptr_t(63);
            const uintptr_t end = reinterpret_cast<uintptr_t>(rowStart + x1);
            for (uintptr_t p = begin; p < end; p += 64)
                __builtin_prefetch(reinterpret_cast<const void*>(p), 0, 3);
        }
    }
    /// Zeroes one tile's cells and clears its flag (instantaneous buffers, after a step).
    void zeroTile(int tile) {
        uint8_t& d = dirty_[size_t(tile)];
        if (!d)
            return;
        d = 0;
        const int tx = tile % geometry_.tilesX, ty = tile / geometry_.tilesX;
        const int x0 = tx * kTileCells, x1 = std::min(geometry_.width, x0 + kTileCells);
        const int y0 = ty * kTileCells, y1 = std::min(geometry_.height, y0 + kTileCells);
        for (int y = y0; y < y1; ++y)
            std::fill(row(y) + x0, row(y) + x1, T(0));
    }
    bool tileDirty(int tile) const { return dirty_[size_t(tile)] != 0; }
    /// Marks a whole tile dirty (every record in it samples again).
    void markTileDirty(int tile) { markTileCells(tile, TileCells{}); }
    /// Marks tile `tile` dirty, and cells `c` of it in the stack's list.
    void markTileCells(int tile, TileCells c) {
        dirty_[size_t(tile)] = 1;
        if (list_)
            list_->add(tile, c, mark_);
    }
    /// Clears one tile's flag (persistent buffers, after a step).
    void clearTile(int tile) { dirty_[size_t(tile)] = 0; }
    void fill(T value) {
        beforeWrite(0, 0, geometry_.width - 1, geometry_.height - 1);
        std::fill(cells_.begin(), cells_.end(), value);
        markAllDirty();
    }

    /// Undo: from now on every tile written is first copied into `log` (nullptr: no more).
    void setTileLog(TileLog<T>* log) {
        log_ = log;
        if (log_)
            log_->saved.assign(size_t(geometry_.tileCount()), 0);
    }
    /// Called by every writer before it writes cells [x0, x1] x [y0, y1]: one branch when no
    /// log is attached, a tile copy the first time a tile is written when one is.
    void beforeWrite(int x0, int y0, int x1, int y1) {
        if (!log_) [[likely]]
            return;
        const int tx0 = std::max(0, x0) / kTileCells,
                  tx1 = std::min(geometry_.width - 1, x1) / kTileCells;
        const int ty0 = std::max(0, y0) / kTileCells,
                  ty1 = std::min(geometry_.height - 1, y1) / kTileCells;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) {
                const int t = ty * geometry_.tilesX + tx;
                if (log_->saved[size_t(t)])
                    continue;
                log_->saved[size_t(t)] = 1;
                log_->tiles.push_back(t);
                log_->before.resize(log_->before.size() + size_t(kTileCells * kTileCells));
                copyTile(t, log_->before.data() + log_->before.size() -
                                size_t(kTileCells * kTileCells));
            }
    }
    /// A tile's cells into / from kTileCells * kTileCells values (edge tiles: the rest unused).
    void copyTile(int tile, T* out) const {
        const int tx = tile % geometry_.tilesX, ty = tile / geometry_.tilesX;
        const int x0 = tx * kTileCells, w = std::min(geometry_.width, x0 + kTileCells) - x0;
        const int y0 = ty * kTileCells, h = std::min(geometry_.height, y0 + kTileCells) - y0;
        for (int y = 0; y < h; ++y)
            std::copy_n(cells_.data() + size_t(y0 + y) * size_t(geometry_.width) + size_t(x0), w,
                        out + y * kTileCells);
    }
    void writeTile(int tile, const T* in) {
        const int tx = tile % geometry_.tilesX, ty = tile / geometry_.tilesX;
        const int x0 = tx * kTileCells, w = std::min(geometry_.width, x0 + kTileCells) - x0;
        const int y0 = ty * kTileCells, h = std::min(geometry_.height, y0 + kTileCells) - y0;
        for (int y = 0; y < h; ++y)
            std::copy_n(in + y * kTileCells, w,
                        cells_.data() + size_t(y0 + y) * size_t(geometry_.width) + size_t(x0));
    }

  private:
    BufferGeometry geometry_;
    std::vector<T, CellAllocator<T>> cells_;
    std::vector<uint8_t> dirty_;
    DirtyTileList* list_ = nullptr;
    uint8_t mark_ = 0;
    TileLog<T>* log_ = nullptr;
};

using ScalarBuffer = Buffer<float>;
using Vec2Buffer = Buffer<glm::vec2>;
using RybBuffer = Buffer<glm::vec3>;
/// The instantaneous buffers' cells: binary16 (a step reads every cell of every tile they
/// mark, and a displacement or an erase probability needs no more than 11 bits of mantissa).
using HalfBuffer = Buffer<Half>;
using HalfVec2Buffer = Buffer<HalfVec2>;

} // namespace npr
