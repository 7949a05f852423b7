// RegionRouter: sorts each step's change set into the global part and one part per region
// that changed (shared/protocol/regions.h), keeping where every primitive lives and every
// region's hash sum. A primitive that moves to another region leaves the old one's part (a
// removal) and arrives whole in the new one's (a creation) in the same frame, so a node that
// holds only one of the two sees it go or come, and one that holds both sees it move. A line
// lives in every region its bounds touch (RegionGrid::lineRegions): each of them gets it, and
// a region it leaves gets its removal.
#pragma once

#include "canvas/canvas.h"
#include "canvas/change_set.h"
#include "protocol/regions.h"

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace npr {

/// A record's axis-aligned bounds on the canvas (the rotated quad the renderer draws).
struct Extent {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool touches(float x, float y, float w, float h) const {
        return x0 < x + w && x1 > x && y0 < y + h && y1 > y;
    }
};
Extent extentOf(const Primitive& quantised);

/// One part's share of a change set, with each entry's bounds (what filtering by bounds
/// would need: the ideal the egress is measured against).
struct RoutedPart {
    std::vector<Primitive> created;
    std::vector<uint32_t> createdLayer;
    std::vector<Extent> createdExtent;
    std::vector<PrimitiveUpdate> updated; ///< in the change set's layer
    std::vector<Extent> updatedExtent;    ///< the union of the bounds before and after
    std::vector<uint32_t> removed;        ///< removals and departures, in the same layer
    std::vector<Extent> removedExtent;    ///< the bounds it had
    // Lines: whole when they arrive in the region, updates while they stay, ids when they go.
    std::vector<Line> createdLines;
    std::vector<uint32_t> createdLineLayer;
    std::vector<LineUpdate> updatedLines;
    std::vector<uint32_t> removedLines;
    void clear();
};

class RegionRouter {
  public:
    explicit RegionRouter(const RegionGrid& grid);

    const RegionGrid& grid() const { return grid_; }
    /// Where every primitive of the canvas lives and every sum, from scratch (a new session,
    /// a document opened, a layer gone with its primitives).
    void rebuild(const Canvas& canvas);
    /// Sorts the step's changes into parts (replacing the last frame's). Checks: a region
    /// that changed goes on unchecked until the next check frame (`check`) makes it due; a due
    /// region's next part carries its sum, and one that has had no part by the check frame
    /// after gets a part of its own that holds only the sum.
    void route(const Canvas& canvas, const ChangeSet& changes, bool check = false);
    /// The frame of a region's last part (0: none yet in this session), and what a part
    /// published now in `frame` makes it.
    uint64_t version(uint32_t region) const { return versions_[region]; }
    void published(uint32_t region, uint64_t frame) { versions_[region] = frame; }
    /// Whether this frame's part of `region` carries its sum.
    bool checked(uint32_t region) const { return checking_[region] != 0; }
    /// Whether the part holds the sum only (nothing to draw: no tile takes part in the frame
    /// for it).
    bool checkOnly(uint32_t region) const { return checkOnly_[region] != 0; }
    /// The header (layers, background, overlay) changes in the frame routed next: the global
    /// part goes out.
    void headerChanged() { headerPending_ = true; }

    /// The regions with a part this frame, in increasing order (the global part not among
    /// them: it is always sent).
    std::span<const uint32_t> changedRegions() const { return changed_; }
    const RoutedPart& part(uint32_t region) const { return parts_[region]; }
    /// Whether the global part has records or a check this frame.
    bool globalTouched() const { return isChanged_[grid_.global()] != 0; }
    /// The hash sum of a region's records (global(): those in the global part).
    uint64_t sum(uint32_t region) const { return sums_[region]; }
    /// The sum over every region: the records' share of the replicated state hash.
    uint64_t total() const { return total_; }
    /// The region a primitive lives in now (global() for one the router does not hold).
    uint32_t homeOf(uint32_t id) const {
        return id < entries_.size() && entries_[id].alive ? entries_[id].home : grid_.global();
    }
    /// The regions a line lives in now (empty for one the router does not hold).
    std::span<const uint32_t> lineRegionsOf(uint32_t id) const {
        const auto it = lines_.find(id);
        return it == lines_.end() ? std::span<const uint32_t>() : it->second.regions;
    }

  private:
    struct Entry {
        uint64_t hash = 0;
        Extent extent;
        uint32_t home = 0;
        uint32_t alive = 0;
    };
    Entry& entry(uint32_t id);
    RoutedPart& touch(uint32_t region);
    void place(Entry& e, uint32_t layer, const Primitive& record);
    void arrive(const Primitive& record, uint32_t layer);
    void update(const PrimitiveUpdate& u, uint32_t layer);
    void remove(uint32_t id);
    struct LineEntry {
        uint64_t hash = 0;
        uint32_t home = 0;
        std::vector<uint32_t> regions; ///< increasing
    };
    /// Takes the line's hash out of its home's sum (before it changes or goes).
    void unplaceLine(const LineEntry& e);
    void placeLine(LineEntry& e, uint32_t layer, const Line& line);
    void arriveLine(const Line& line, uint32_t layer);
    void updateLine(const LineUpdate& u);
    void removeLine(uint32_t id);
    void routeLines(const ChangeSet& changes);
    bool layerRemoved(const Canvas& canvas);
    void settleChecks(bool check);

    RegionGrid grid_;
    std::vector<Entry> entries_;                    ///< by primitive id
    std::unordered_map<uint32_t, LineEntry> lines_; ///< by line id (lines are few)
    std::vector<uint32_t> before_;                  ///< a line's regions before its update
    std::vector<uint64_t> sums_;                    ///< by region, global() last
    uint64_t total_ = 0;
    std::vector<RoutedPart> parts_;
    std::vector<uint8_t> isChanged_;
    std::vector<uint32_t> changed_;
    std::vector<uint32_t> layers_; ///< the layer ids routed last, to notice one that went
    std::vector<uint64_t> versions_;
    enum : uint8_t { kClean, kUnchecked, kDue };
    std::vector<uint8_t> check_;                ///< by region
    std::vector<uint8_t> checking_, checkOnly_; ///< this frame's
    bool headerPending_ = false;
};

} // namespace npr
