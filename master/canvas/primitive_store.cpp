// PrimitiveStore: per-tile record arrays, swap-removal, new-record tracking.
#include "canvas/primitive_store.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace npr {

PrimitiveStore::PrimitiveStore(const BufferGeometry& geometry)
    : geometry_(geometry), tiles_(size_t(geometry.tileCount())) {}

void PrimitiveStore::add(const Primitive& p) {
    const int t = geometry_.tileAt(p.x, p.y);
    beforeWrite(t);
    tiles_[size_t(t)].push_back(p);
    tiles_[size_t(t)].back().flags |= kPrimitiveAlive | kPrimitiveNew;
    newTiles_.push_back(t);
    ++live_;
}

void PrimitiveStore::removeAt(int tile, uint32_t slot) {
    beforeWrite(tile);
    auto& list = tiles_[size_t(tile)];
    list[slot] = list.back();
    list.pop_back();
    --live_;
}

void PrimitiveStore::moveAt(int tile, uint32_t slot) {
    auto& from = tiles_[size_t(tile)];
    const Primitive p = from[slot];
    const int to = geometry_.tileAt(p.x, p.y);
    if (to == tile)
        return;
    beforeWrite(tile);
    beforeWrite(to);
    from[slot] = from.back();
    from.pop_back();
    tiles_[size_t(to)].push_back(p);
    if (p.flags & kPrimitiveNew)
        newTiles_.push_back(to);
}

void PrimitiveStore::replaceTile(int tile, const std::vector<Primitive>& records) {
    auto& list = tiles_[size_t(tile)];
    live_ = live_ - list.size() + records.size();
    list = records;
    for (Primitive& p : list)
        p.flags = kPrimitiveAlive;
}

void PrimitiveStore::clear() {
    for (auto& list : tiles_)
        list.clear();
    newTiles_.clear();
    live_ = 0;
}

std::vector<Primitive> PrimitiveStore::liveRecords() const {
    std::vector<Primitive> out;
    out.reserve(live_);
    forEach([&](const Primitive& p) { out.push_back(p); });
    std::sort(out.begin(), out.end(),
              [](const Primitive& a, const Primitive& b) { return a.id < b.id; });
    return out;
}

const Primitive* PrimitiveStore::find(uint32_t id) const {
    for (const auto& list : tiles_)
        for (const Primitive& p : list)
            if (p.id == id)
                return &p;
    return nullptr;
}

void PrimitiveStore::takeNew(std::vector<Primitive>& out) {
    const size_t first = out.size();
    std::sort(newTiles_.begin(), newTiles_.end());
    newTiles_.erase(std::unique(newTiles_.begin(), newTiles_.end()), newTiles_.end());
    for (int t : newTiles_)
        for (Primitive& p : tiles_[size_t(t)])
            if (p.flags & kPrimitiveNew) {
                p.flags &= uint8_t(~kPrimitiveNew);
                out.push_back(p);
            }
    newTiles_.clear();
    std::sort(out.begin() + long(first), out.end(),
              [](const Primitive& a, const Primitive& b) { return a.id < b.id; });
}

template <class F> void PrimitiveStore::forTilesAround(glm::vec2 c, float r, F&& f) const {
    const int tx0 = geometry_.tileAt(c.x - r, c.y) % geometry_.tilesX;
    const int tx1 = geometry_.tileAt(c.x + r, c.y) % geometry_.tilesX;
    const int ty0 = geometry_.tileAt(c.x, c.y - r) / geometry_.tilesX;
    const int ty1 = geometry_.tileAt(c.x, c.y + r) / geometry_.tilesX;
    for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx)
            if (!f(tiles_[size_t(ty * geometry_.tilesX + tx)]))
                return;
}

size_t PrimitiveStore::countInCircle(glm::vec2 centre, float radius) const {
    size_t n = 0;
    const float r2 = radius * radius;
    forTilesAround(centre, radius, [&](const std::vector<Primitive>& list) {
        for (const Primitive& p : list) {
            const glm::vec2 d = glm::vec2(p.x, p.y) - centre;
            n += glm::dot(d, d) <= r2;
        }
        return true;
    });
    return n;
}

bool PrimitiveStore::anyWithin(glm::vec2 q, float distance) const {
    bool found = false;
    const float d2 = distance * distance;
    forTilesAround(q, distance, [&](const std::vector<Primitive>& list) {
        for (const Primitive& p : list) {
            const glm::vec2 d = glm::vec2(p.x, p.y) - q;
            if (glm::dot(d, d) < d2) {
                found = true;
                return false;
            }
        }
        return true;
    });
    return found;
}

} // namespace npr
