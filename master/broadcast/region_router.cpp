// The region router.
#include "broadcast/region_router.h"

#include "protocol/line_wire.h"
#include "protocol/quantize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace npr {

namespace {

/// |cos| and |sin| of every angle the wire can carry (a quantised record's angle is one of
/// 4096 steps): a look-up per changed primitive instead of two trigonometric calls.
struct AngleTable {
    std::array<std::array<float, 2>, size_t(wire::kAngleSteps)> cs;
    AngleTable() {
        for (size_t k = 0; k < cs.size(); ++k) {
            const float a = wire::dequantizeAngle(uint16_t(k));
            cs[k] = {std::abs(std::cos(a)), std::abs(std::sin(a))};
        }
    }
};
const AngleTable kAngles;

} // namespace

Extent extentOf(const Primitive& q) {
    const HalfSize h = halfSize(q);
    const auto [c, s] = kAngles.cs[wire::quantizeAngle(q.angle)];
    const float ex = c * h.x + s * h.y, ey = s * h.x + c * h.y;
    return {q.x - ex, q.y - ey, q.x + ex, q.y + ey};
}

namespace {

Extent unite(const Extent& a, const Extent& b) {
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

} // namespace

void RoutedPart::clear() {
    created.clear();
    createdLayer.clear();
    createdExtent.clear();
    updated.clear();
    updatedExtent.clear();
    removed.clear();
    removedExtent.clear();
    createdLines.clear();
    createdLineLayer.clear();
    updatedLines.clear();
    removedLines.clear();
}

RegionRouter::RegionRouter(const RegionGrid& grid)
    : grid_(grid), sums_(grid.count() + 1, 0), parts_(grid.count() + 1),
      isChanged_(grid.count() + 1, 0), versions_(grid.count() + 1, 0),
      check_(grid.count() + 1, kClean), checking_(grid.count() + 1, 0),
      checkOnly_(grid.count() + 1, 0) {}

RegionRouter::Entry& RegionRouter::entry(uint32_t id) {
    if (id >= entries_.size())
        entries_.resize(std::max<size_t>(size_t(id) + 1, entries_.size() * 2));
    return entries_[id];
}

RoutedPart& RegionRouter::touch(uint32_t region) {
    if (!isChanged_[region]) {
        isChanged_[region] = 1;
        if (region != grid_.global())
            changed_.push_back(region);
    }
    return parts_[region];
}

void RegionRouter::place(Entry& e, uint32_t layer, const Primitive& q) {
    e.hash = recordHash(layer, q);
    e.extent = extentOf(q);
    e.home = grid_.home(q);
    e.alive = 1;
    sums_[e.home] += e.hash;
    total_ += e.hash;
}

void RegionRouter::rebuild(const Canvas& canvas) {
    // Every region is checked again: the sums start from the canvas.
    std::fill(check_.begin(), check_.end(), kUnchecked);
    std::fill(entries_.begin(), entries_.end(), Entry{});
    std::fill(sums_.begin(), sums_.end(), 0);
    total_ = 0;
    layers_.clear();
    lines_.clear();
    for (const auto& l : canvas.layers()) {
        layers_.push_back(l->id);
        l->primitives.forEach(
            [&](const Primitive& p) { place(entry(p.id), l->id, wire::quantize(p)); });
        for (const Line& line : l->lines.lines())
            placeLine(lines_[line.id], l->id, line);
    }
}

void RegionRouter::unplaceLine(const LineEntry& e) {
    sums_[e.home] -= e.hash;
    total_ -= e.hash;
}

void RegionRouter::placeLine(LineEntry& e, uint32_t layer, const Line& line) {
    const Line q = quantizeLine(line);
    grid_.lineRegions(q, e.regions);
    e.home = e.regions.front();
    e.hash = lineHash(layer, q);
    sums_[e.home] += e.hash;
    total_ += e.hash;
}

void RegionRouter::arriveLine(const Line& line, uint32_t layer) {
    auto [it, fresh] = lines_.try_emplace(line.id);
    if (!fresh) // brought back while the router still held it: it leaves first
        unplaceLine(it->second);
    placeLine(it->second, layer, line);
    for (uint32_t r : it->second.regions) {
        RoutedPart& p = touch(r);
        p.createdLines.push_back(line);
        p.createdLineLayer.push_back(layer);
    }
}

void RegionRouter::updateLine(const LineUpdate& u) {
    const auto it = lines_.find(u.state.id);
    if (it == lines_.end())
        return arriveLine(u.state, u.layer); // not expected: nodes get it whole
    LineEntry& e = it->second;
    unplaceLine(e);
    before_ = e.regions;
    placeLine(e, u.layer, u.state);
    // Regions it stays in get the update, those it enters the whole line, those it leaves
    // its removal (both lists increase: one merge).
    size_t a = 0, b = 0;
    while (a < before_.size() || b < e.regions.size()) {
        if (b == e.regions.size() || (a < before_.size() && before_[a] < e.regions[b])) {
            touch(before_[a++]).removedLines.push_back(u.state.id);
        } else if (a == before_.size() || e.regions[b] < before_[a]) {
            RoutedPart& p = touch(e.regions[b++]);
            p.createdLines.push_back(u.state);
            p.createdLineLayer.push_back(u.layer);
        } else {
            touch(e.regions[b]).updatedLines.push_back(u);
            ++a, ++b;
        }
    }
}

void RegionRouter::removeLine(uint32_t id) {
    const auto it = lines_.find(id);
    if (it == lines_.end())
        return;
    unplaceLine(it->second);
    for (uint32_t r : it->second.regions)
        touch(r).removedLines.push_back(id);
    lines_.erase(it);
}

void RegionRouter::routeLines(const ChangeSet& c) {
    for (size_t i = 0; i < c.createdLines.size(); ++i)
        arriveLine(c.createdLines[i],
                   i < c.createdLineLayer.size() ? c.createdLineLayer[i] : c.layer);
    for (const LineUpdate& u : c.updatedLines)
        updateLine(u);
    for (uint32_t id : c.removedLines)
        removeLine(id);
}

void RegionRouter::arrive(const Primitive& record, uint32_t layer) {
    Entry& e = entry(record.id);
    if (e.alive) { // brought back while the router still held it: it leaves first
        sums_[e.home] -= e.hash;
        total_ -= e.hash;
    }
    place(e, layer, wire::quantize(record));
    RoutedPart& p = touch(e.home);
    p.created.push_back(record);
    p.createdLayer.push_back(layer);
    p.createdExtent.push_back(e.extent);
}

void RegionRouter::update(const PrimitiveUpdate& u, uint32_t layer) {
    Entry& e = entry(u.state.id);
    if (!e.alive)
        return arrive(u.state, layer); // not expected: nodes get it whole
    const Entry before = e;
    sums_[e.home] -= e.hash;
    total_ -= e.hash;
    place(e, layer, wire::quantize(u.state));
    if (e.home == before.home) {
        RoutedPart& p = touch(e.home);
        p.updated.push_back(u);
        p.updatedExtent.push_back(unite(before.extent, e.extent));
        return;
    }
    RoutedPart& from = touch(before.home);
    from.removed.push_back(u.state.id);
    from.removedExtent.push_back(before.extent);
    RoutedPart& to = touch(e.home);
    to.created.push_back(u.state);
    to.createdLayer.push_back(layer);
    to.createdExtent.push_back(e.extent);
}

void RegionRouter::remove(uint32_t id) {
    Entry& e = entry(id);
    if (!e.alive)
        return;
    sums_[e.home] -= e.hash;
    total_ -= e.hash;
    e.alive = 0;
    RoutedPart& p = touch(e.home);
    p.removed.push_back(id);
    p.removedExtent.push_back(e.extent);
}

bool RegionRouter::layerRemoved(const Canvas& canvas) {
    const auto& layers = canvas.layers();
    const bool gone = std::any_of(layers_.begin(), layers_.end(), [&](uint32_t id) {
        return std::none_of(layers.begin(), layers.end(),
                            [&](const auto& l) { return l->id == id; });
    });
    layers_.clear();
    for (const auto& l : layers)
        layers_.push_back(l->id);
    return gone;
}

void RegionRouter::settleChecks(bool check) {
    const uint32_t global = grid_.global();
    const auto settle = [&](uint32_t r) { // r has a part this frame
        if (check_[r] == kDue)
            checking_[r] = 1, check_[r] = kClean;
        else
            check_[r] = kUnchecked;
    };
    for (uint32_t r : changed_)
        settle(r);
    if (isChanged_[global])
        settle(global);
    if (!check)
        return;
    // Due since the last check frame and no part since: a part of its own, with the sum only.
    for (uint32_t r = 0; r <= global; ++r) {
        if (check_[r] == kDue) {
            touch(r);
            checking_[r] = 1, checkOnly_[r] = 1, check_[r] = kClean;
        } else if (check_[r] == kUnchecked) {
            check_[r] = kDue;
        }
    }
}

void RegionRouter::route(const Canvas& canvas, const ChangeSet& c, bool check) {
    for (uint32_t r : changed_)
        parts_[r].clear(), isChanged_[r] = 0, checking_[r] = 0, checkOnly_[r] = 0;
    changed_.clear();
    const uint32_t global = grid_.global();
    parts_[global].clear();
    isChanged_[global] = checking_[global] = checkOnly_[global] = 0;
    if (std::exchange(headerPending_, false))
        touch(global);

    for (size_t i = 0; i < c.created.size(); ++i)
        arrive(c.created[i], i < c.createdLayer.size() ? c.createdLayer[i] : c.layer);
    for (const PrimitiveUpdate& u : c.updated)
        update(u, c.layer);
    for (uint32_t id : c.removed)
        remove(id);
    routeLines(c);
    // A layer that went took its primitives with it, unlisted: the sums start again from
    // the canvas (the nodes drop the layer's records the same way, from the layer list).
    if (c.layersChanged && layerRemoved(canvas))
        rebuild(canvas);
    settleChecks(check);
    std::sort(changed_.begin(), changed_.end());
}

} // namespace npr
