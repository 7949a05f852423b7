// LineStore: the flat array of a layer's lines and their pending changes.
#include "canvas/line_store.h"

#include "primitives/primitive.h"

#include <algorithm>

namespace npr {

void LineStore::add(const Line& line) {
    beforeWrite();
    lines_.push_back(line);
    lines_.back().flags |= kPrimitiveAlive | kPrimitiveNew;
    pending_.emplace_back();
}

Line* LineStore::find(uint32_t id) {
    auto it = std::lower_bound(lines_.begin(), lines_.end(), id,
                               [](const Line& l, uint32_t v) { return l.id < v; });
    return it != lines_.end() && it->id == id ? &*it : nullptr;
}

const Line* LineStore::find(uint32_t id) const {
    return const_cast<LineStore*>(this)->find(id);
}

void LineStore::compact() {
    size_t out = 0;
    for (size_t i = 0; i < lines_.size(); ++i) {
        if (!(lines_[i].flags & kPrimitiveAlive))
            continue;
        if (out != i) {
            lines_[out] = lines_[i];
            pending_[out] = pending_[i];
        }
        ++out;
    }
    if (out == lines_.size())
        return;
    lines_.resize(out);
    pending_.resize(out);
    dirty_.clear();
    for (size_t i = 0; i < out; ++i)
        if (pending_[i].points)
            dirty_.push_back(uint32_t(i));
}

void LineStore::clear() {
    lines_.clear();
    pending_.clear();
    dirty_.clear();
}

void LineStore::replace(const std::vector<Line>& lines) {
    lines_ = lines;
    for (Line& l : lines_)
        l.flags = kPrimitiveAlive;
    pending_.assign(lines_.size(), LinePending{});
    dirty_.clear();
}

void LineStore::takeChanges(uint32_t layer, std::vector<Line>& created,
                            std::vector<LineUpdate>& updated) {
    const size_t firstCreated = created.size();
    // New lines are the newest: they are at the end.
    for (size_t i = lines_.size(); i-- > 0 && (lines_[i].flags & kPrimitiveNew);) {
        lines_[i].flags &= uint8_t(~kPrimitiveNew);
        created.push_back(lines_[i]);
        pending_[i] = LinePending{};
    }
    std::reverse(created.begin() + long(firstCreated), created.end());
    std::sort(dirty_.begin(), dirty_.end());
    for (uint32_t i : dirty_) {
        LinePending& p = pending_[i];
        if (!p.points)
            continue; // a new line's (reported whole above)
        LineUpdate u;
        u.layer = layer;
        u.points = p.points;
        u.masks = p.masks;
        u.state = lines_[i];
        updated.push_back(u);
        p = LinePending{};
    }
    dirty_.clear();
}

} // namespace npr
