// LineStore: one layer's lines, in id order (z order), with what changed in them since the
// last step.
#pragma once

#include "primitives/line.h"

#include <cstdint>
#include <span>
#include <vector>

namespace npr {

/// Undo's copy of a layer's lines before the first change of a paint record.
struct LineLog {
    bool saved = false;
    std::vector<Line> before;
};

/// What changed in one line since it was last reported (the step turns it into a LineUpdate).
struct LinePending {
    uint64_t points = 0;
    std::array<uint8_t, kLineMaxPoints> masks{};
};

/// Lines are few next to primitives (each is up to 64 points), so they are one flat array
/// sorted by id: new lines have the newest ids and go at the end. Beside each line is its
/// pending change, written by whoever changes a point (the line tool appending one, the step
/// resampling) and collected by the step.
class LineStore {
  public:
    /// A new line (its id above every other's), flagged new.
    void add(const Line& line);
    Line* find(uint32_t id);
    const Line* find(uint32_t id) const;
    /// The index of a line found by find().
    size_t indexOf(const Line* line) const { return size_t(line - lines_.data()); }
    std::span<Line> lines() { return lines_; }
    std::span<const Line> lines() const { return lines_; }
    size_t size() const { return lines_.size(); }
    bool empty() const { return lines_.empty(); }

    /// Marks point `i` of the line at `index` changed in `fields` (PrimitiveField bits).
    void touch(size_t index, int point, uint8_t fields) {
        LinePending& p = pending_[index];
        if (!p.points)
            dirty_.push_back(uint32_t(index));
        p.points |= uint64_t(1) << point;
        p.masks[size_t(point)] |= fields;
    }
    /// The pending change of the line at `index`, for a writer that calls markDirty(index)
    /// afterwards (the step's threads write their own lines' entries, then one marks them).
    LinePending& pending(size_t index) { return pending_[index]; }
    void markDirty(size_t index) { dirty_.push_back(uint32_t(index)); }

    /// Drops the lines flagged dead (flags without kPrimitiveAlive), keeping the order.
    void compact();
    void clear();
    /// Replaces every line (undo and redo); flags become alive only, nothing is pending.
    void replace(const std::vector<Line>& lines);

    /// The lines flagged new, unflagged, in id order; then the changes of the others as
    /// updates (in `layer`), in id order. Clears what was pending.
    void takeChanges(uint32_t layer, std::vector<Line>& created, std::vector<LineUpdate>& updated);

    /// Undo: the whole store is copied into `log` before its first change from now on.
    void setLog(LineLog* log) {
        log_ = log;
        if (log_)
            log_->saved = false;
    }
    void beforeWrite() {
        if (!log_ || log_->saved) [[likely]]
            return;
        log_->saved = true;
        log_->before = lines_;
    }

  private:
    std::vector<Line> lines_;
    std::vector<LinePending> pending_; ///< beside lines_
    std::vector<uint32_t> dirty_;      ///< indices with something pending, unsorted
    LineLog* log_ = nullptr;
};

} // namespace npr
