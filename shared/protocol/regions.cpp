// Regions, bounds and the summed state hash.
#include "protocol/regions.h"

#include "core/hash.h"

#include <xxhash.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

namespace npr {

namespace {

void requireIncreasing(const std::vector<float>& cuts) {
    for (size_t i = 0; i < cuts.size(); ++i)
        if (!std::isfinite(cuts[i]) || (i > 0 && cuts[i] <= cuts[i - 1]))
            throw std::invalid_argument("region cuts must be finite and increasing");
}

/// How far past a class's margin a node reaches: the renderer snaps corners to 1/256 pixel.
constexpr float kSlack = 1.0f;

/// The cuts of one class: every tile edge grown by the margin (and the slack), once.
std::vector<float> cutsAt(std::span<const CanvasRect> tiles, float margin, bool vertical) {
    margin += kSlack;
    std::vector<float> cuts;
    for (const CanvasRect& t : tiles) {
        const float a = vertical ? t.y : t.x, extent = vertical ? t.height : t.width;
        cuts.push_back(a - margin);
        cuts.push_back(a + extent + margin);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    return cuts;
}

/// The column (row) of a coordinate: how many cuts are at or before it.
uint32_t cellColumn(const std::vector<float>& cuts, float v) {
    return uint32_t(std::upper_bound(cuts.begin(), cuts.end(), v) - cuts.begin());
}

/// The column (row) of the cell that ends at or after `v` (the last a span up to `v` meets).
uint32_t lastColumn(const std::vector<float>& cuts, float v) {
    return uint32_t(std::lower_bound(cuts.begin(), cuts.end(), v) - cuts.begin());
}

} // namespace

RegionGrid::RegionGrid(std::span<const CanvasRect> tiles, float smallestMargin, float margin,
                       float step) {
    if (!(smallestMargin >= 1.0f) || !(margin >= smallestMargin) || margin > 1e6f)
        throw std::invalid_argument("region margins must satisfy 1 <= smallest <= margin");
    if (!(step >= 1.1f))
        throw std::invalid_argument("region classes must grow by 1.1 or more");
    for (float m = smallestMargin;; m = std::min(margin, std::round(m * step))) {
        if (classes_.size() == kMaxClasses)
            throw std::invalid_argument("more than 24 size classes between the region margins");
        classes_.push_back({m, cutsAt(tiles, m, false), cutsAt(tiles, m, true), 0});
        if (m >= margin)
            break;
    }
    number();
    group(tiles);
}

RegionGrid RegionGrid::fromClasses(std::vector<RegionClass> classes,
                                   std::vector<uint32_t> cellRegions) {
    if (classes.size() > kMaxClasses)
        throw std::invalid_argument("more than 24 size classes");
    for (size_t i = 0; i < classes.size(); ++i) {
        if (!(classes[i].margin >= 1.0f) || classes[i].margin > 1e6f ||
            (i > 0 && classes[i].margin <= classes[i - 1].margin))
            throw std::invalid_argument("region margins must be increasing, from 1 px");
        requireIncreasing(classes[i].xCuts);
        requireIncreasing(classes[i].yCuts);
    }
    RegionGrid g;
    g.classes_ = std::move(classes);
    if (g.number() != cellRegions.size())
        throw std::invalid_argument("the grid's cells and their regions do not match");
    uint32_t regions = 0;
    for (uint32_t r : cellRegions) {
        if (r >= kMaxRegions)
            throw std::invalid_argument("a cell's region is out of range");
        regions = std::max(regions, r + 1);
    }
    g.cellRegions_ = std::move(cellRegions);
    g.count_ = regions;
    return g;
}

uint32_t RegionGrid::number() {
    uint64_t n = 0;
    for (RegionClass& c : classes_) {
        c.first = uint32_t(std::min<uint64_t>(n, kMaxCells));
        n += uint64_t(c.columns()) * c.rows();
    }
    if (n > kMaxCells)
        throw std::invalid_argument("the wall's tiles make " + std::to_string(n) +
                                    " cells, more than " + std::to_string(kMaxCells));
    return uint32_t(n);
}

void RegionGrid::group(std::span<const CanvasRect> tiles) {
    // Which tiles need each cell: the cells around each tile's rectangle, per class.
    const uint32_t cells = classes_.empty() ? 0
                                            : classes_.back().first + classes_.back().columns() *
                                                                          classes_.back().rows();
    std::vector<std::vector<uint32_t>> needed(cells);
    for (uint32_t t = 0; t < tiles.size(); ++t)
        for (const RegionClass& c : classes_) {
            const float m = c.margin + kSlack;
            const uint32_t x0 = cellColumn(c.xCuts, tiles[t].x - m),
                           x1 = lastColumn(c.xCuts, tiles[t].x + tiles[t].width + m);
            const uint32_t y0 = cellColumn(c.yCuts, tiles[t].y - m),
                           y1 = lastColumn(c.yCuts, tiles[t].y + tiles[t].height + m);
            for (uint32_t y = y0; y <= y1; ++y)
                for (uint32_t x = x0; x <= x1; ++x)
                    needed[c.first + y * c.columns() + x].push_back(t);
        }
    // One region per set of tiles, numbered as they first appear.
    std::map<std::vector<uint32_t>, uint32_t> regions;
    cellRegions_.resize(cells);
    for (uint32_t cell = 0; cell < cells; ++cell) {
        const auto [it, added] = regions.try_emplace(needed[cell], uint32_t(regions.size()));
        cellRegions_[cell] = it->second;
    }
    if (regions.size() > kMaxRegions)
        throw std::invalid_argument("the wall's tiles make " + std::to_string(regions.size()) +
                                    " regions, more than " + std::to_string(kMaxRegions));
    count_ = uint32_t(regions.size());
}

uint32_t RegionGrid::cellOf(const RegionClass& c, float x, float y) const {
    return c.first + cellColumn(c.yCuts, y) * c.columns() + cellColumn(c.xCuts, x);
}

uint32_t RegionGrid::home(const Primitive& p) const {
    const float r = boundingRadius(p);
    for (const RegionClass& c : classes_)
        if (r <= c.margin)
            return cellRegions_[cellOf(c, p.x, p.y)];
    return global();
}

std::vector<uint32_t> RegionGrid::around(const CanvasRect& rect) const {
    std::vector<uint32_t> out;
    for (const RegionClass& c : classes_) {
        const float m = c.margin + kSlack;
        const uint32_t x0 = cellColumn(c.xCuts, rect.x - m),
                       x1 = lastColumn(c.xCuts, rect.x + rect.width + m);
        const uint32_t y0 = cellColumn(c.yCuts, rect.y - m),
                       y1 = lastColumn(c.yCuts, rect.y + rect.height + m);
        for (uint32_t y = y0; y <= y1; ++y)
            for (uint32_t x = x0; x <= x1; ++x)
                out.push_back(cellRegions_[c.first + y * c.columns() + x]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void RegionGrid::lineRegions(const Line& q, std::vector<uint32_t>& out) const {
    out.clear();
    if (classes_.empty()) {
        out.push_back(global());
        return;
    }
    const LineBounds b = lineBounds(q);
    const RegionClass& c = classes_.front();
    const uint32_t x0 = cellColumn(c.xCuts, b.x0 - kSlack), x1 = lastColumn(c.xCuts, b.x1 + kSlack);
    const uint32_t y0 = cellColumn(c.yCuts, b.y0 - kSlack), y1 = lastColumn(c.yCuts, b.y1 + kSlack);
    for (uint32_t y = y0; y <= y1; ++y)
        for (uint32_t x = x0; x <= x1; ++x)
            out.push_back(cellRegions_[c.first + y * c.columns() + x]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
}

uint32_t RegionGrid::lineHome(const Line& q) const {
    thread_local std::vector<uint32_t> regions;
    lineRegions(q, regions);
    return regions.front();
}

std::vector<uint32_t> RegionGrid::all() const {
    std::vector<uint32_t> out(count_);
    for (uint32_t i = 0; i < count_; ++i)
        out[i] = i;
    return out;
}

uint64_t RegionGrid::digest() const {
    XXH3_state_t* st = XXH3_createState();
    XXH3_64bits_reset(st);
    for (const RegionClass& c : classes_) {
        XXH3_64bits_update(st, &c.margin, sizeof c.margin);
        for (const auto* cuts : {&c.xCuts, &c.yCuts}) {
            const uint64_t n = cuts->size();
            XXH3_64bits_update(st, &n, sizeof n);
            XXH3_64bits_update(st, cuts->data(), cuts->size() * sizeof(float));
        }
    }
    XXH3_64bits_update(st, cellRegions_.data(), cellRegions_.size() * sizeof(uint32_t));
    const uint64_t h = XXH3_64bits_digest(st);
    XXH3_freeState(st);
    return h;
}

HalfSize halfSize(const Primitive& p) {
    const float half = 0.5f * p.size;
    if (p.kind == PrimitiveKind::Stroke)
        return {half, half / (1.0f + 3.0f * p.shape)};
    if (p.kind == PrimitiveKind::Dot)
        return {half, half * (0.35f + 0.65f * p.shape)};
    return {half, half};
}

float boundingRadius(const Primitive& p) {
    const HalfSize h = halfSize(p);
    return std::sqrt(h.x * h.x + h.y * h.y);
}

uint64_t recordHash(uint32_t layer, const Primitive& q) {
    struct {
        Primitive record;
        uint32_t layer;
    } key{q, layer};
    key.record.flags = kPrimitiveAlive;
    return XXH3_64bits(&key, sizeof key);
}

uint64_t lineHash(uint32_t layer, const Line& q) {
    uint8_t key[12 + sizeof(LinePoint) * kLineMaxPoints] = {};
    const size_t points = sizeof(LinePoint) * std::min<size_t>(q.count, kLineMaxPoints);
    std::memcpy(key, &layer, 4);
    std::memcpy(key + 4, &q.id, 4);
    std::memcpy(key + 8, &q.texture, 2);
    key[10] = q.count;
    key[11] = 'L'; // a line's key is never a record's
    std::memcpy(key + 12, q.points.data(), points);
    return XXH3_64bits(key, 12 + points);
}

uint64_t combineStateHash(uint64_t headerDigest, uint64_t recordsSum) {
    return mix64(headerDigest ^ mix64(recordsSum + 0x9e3779b97f4a7c15ull));
}

Topic topicOf(uint32_t v) {
    Topic t;
    if (v < 0x80)
        t.bytes = {uint8_t(v), 0, 0}, t.length = 1;
    else if (v < 0x4000)
        t.bytes = {uint8_t(0x80 | (v >> 8)), uint8_t(v), 0}, t.length = 2;
    else
        t.bytes = {uint8_t(0xc0 | ((v >> 16) & 0x3f)), uint8_t(v >> 8), uint8_t(v)}, t.length = 3;
    return t;
}

bool parseTopic(std::span<const uint8_t> bytes, TopicName& out) {
    if (bytes.empty())
        return false;
    const size_t length = bytes[0] < 0x80 ? 1 : bytes[0] < 0xc0 ? 2 : 3;
    if (bytes.size() != length)
        return false;
    uint32_t v = bytes[0] & (length == 1 ? 0x7f : 0x3f);
    for (size_t i = 1; i < length; ++i)
        v = v << 8 | bytes[i];
    if (v == 0)
        out = {TopicName::Kind::Global, 0};
    else if (v % 2 == 1)
        out = {TopicName::Kind::Node, (v - 1) / 2};
    else
        out = {TopicName::Kind::Region, (v - 2) / 2};
    return true;
}

} // namespace npr
