// PrimitiveStore: one layer's primitives, stored tile by tile so a step streams through memory.
#pragma once

#include "canvas/buffer.h"
#include "primitives/primitive.h"

#include <cstdint>
#include <span>
#include <vector>

namespace npr {

/// Records are kept in one flat array per buffer tile: a step over a dirty tile reads its
/// primitives contiguously and samples buffer cells that are already in cache, instead of
/// chasing indices across the whole layer. Storage order is therefore spatial, not z order:
/// z order is creation order, which is id order (ids only increase), and liveRecords() and
/// the change sets give records sorted by id for documents, the wire and the renderer.
/// A record's place (tile, slot) changes when it moves or a neighbour is removed; its id never.
/// Copy-on-write of a store's tiles for undo: each tile's records before its first change.
struct PrimitiveTileLog {
    std::vector<uint8_t> saved; ///< per tile
    std::vector<int> tiles;     ///< in the order saved
    std::vector<std::vector<Primitive>> before;
};

class PrimitiveStore {
  public:
    explicit PrimitiveStore(const BufferGeometry& geometry);

    const BufferGeometry& geometry() const { return geometry_; }

    /// Adds a record to the tile under its position and flags it new (kPrimitiveNew).
    void add(const Primitive& p);
    /// Removes the record at (tile, slot); the tile's last record takes its slot.
    void removeAt(int tile, uint32_t slot);
    /// Moves the record at (tile, slot) to the tile under its (already updated) position.
    void moveAt(int tile, uint32_t slot);
    void clear();

    /// Undo: every tile is copied into `log` before its first change from now on (nullptr: no
    /// more).
    void setTileLog(PrimitiveTileLog* log) {
        log_ = log;
        if (log_)
            log_->saved.assign(tiles_.size(), 0);
    }
    /// Before a tile's records change (the step calls it for the tiles it will revisit).
    void beforeWrite(int tile) {
        if (!log_ || log_->saved[size_t(tile)]) [[likely]]
            return;
        log_->saved[size_t(tile)] = 1;
        log_->tiles.push_back(tile);
        log_->before.push_back(tiles_[size_t(tile)]);
    }
    /// Replaces a tile's records wholesale (undo and redo); flags become alive only.
    void replaceTile(int tile, const std::vector<Primitive>& records);

    // Inlined by force: GCC otherwise calls them from the step's loops over tiles.
    [[gnu::always_inline]] std::span<Primitive> tile(int t) { return tiles_[size_t(t)]; }
    [[gnu::always_inline]] std::span<const Primitive> tile(int t) const {
        return tiles_[size_t(t)];
    }
    int tileCount() const { return int(tiles_.size()); }
    size_t liveCount() const { return live_; }

    /// Every record, sorted by id (z order).
    std::vector<Primitive> liveRecords() const;
    /// Calls f(const Primitive&) for every record, in storage order.
    template <class F> void forEach(F&& f) const {
        for (const auto& list : tiles_)
            for (const Primitive& p : list)
                f(p);
    }
    /// The record with this id, or nullptr (a scan: for tests and tools, not hot paths).
    const Primitive* find(uint32_t id) const;

    /// Collects the records flagged new, clears the flag and returns them sorted by id.
    void takeNew(std::vector<Primitive>& out);

    /// Live primitives within radius of a canvas point.
    size_t countInCircle(glm::vec2 centre, float radius) const;
    /// Whether any live primitive lies closer than distance to p.
    bool anyWithin(glm::vec2 p, float distance) const;

  private:
    template <class F> void forTilesAround(glm::vec2 centre, float radius, F&& f) const;

    BufferGeometry geometry_;
    std::vector<std::vector<Primitive>> tiles_;
    std::vector<int> newTiles_; ///< tiles that received new records since takeNew
    size_t live_ = 0;
    PrimitiveTileLog* log_ = nullptr;
};

} // namespace npr
