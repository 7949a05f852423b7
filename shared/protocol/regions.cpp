// Regions, bounds and the summed state hash.
#include "protocol/regions.h"

#include "core/hash.h"

#include <xxhash.h>

#include <algorithm>
#include <cmath>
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

} // namespace

RegionGrid::RegionGrid(std::span<const CanvasRect> tiles, float smallestMargin, float margin) {
    if (!(smallestMargin >= 1.0f) || !(margin >= smallestMargin) || margin > 1e6f)
        throw std::invalid_argument("region margins must satisfy 1 <= smallest <= margin");
    for (float m = smallestMargin;; m = std::min(margin, m * 2.0f)) {
        if (classes_.size() == kMaxClasses)
            throw std::invalid_argument("more than 16 size classes between the region margins");
        classes_.push_back({m, cutsAt(tiles, m, false), cutsAt(tiles, m, true), 0});
        if (m >= margin)
            break;
    }
    number();
}

RegionGrid RegionGrid::fromClasses(std::vector<RegionClass> classes) {
    if (classes.size() > kMaxClasses)
        throw std::invalid_argument("more than 16 size classes");
    for (size_t i = 0; i < classes.size(); ++i) {
        if (!(classes[i].margin >= 1.0f) || classes[i].margin > 1e6f ||
            (i > 0 && classes[i].margin <= classes[i - 1].margin))
            throw std::invalid_argument("region margins must be increasing, from 1 px");
        requireIncreasing(classes[i].xCuts);
        requireIncreasing(classes[i].yCuts);
    }
    RegionGrid g;
    g.classes_ = std::move(classes);
    g.number();
    return g;
}

void RegionGrid::number() {
    uint64_t n = 0;
    for (RegionClass& c : classes_) {
        c.first = uint32_t(std::min<uint64_t>(n, kMaxRegions));
        n += uint64_t(c.columns()) * c.rows();
    }
    if (n > kMaxRegions)
        throw std::invalid_argument("the wall's tiles make " + std::to_string(n) +
                                    " regions, more than " + std::to_string(kMaxRegions));
    count_ = uint32_t(n);
}

namespace {

/// The column (row) of a coordinate: how many cuts are at or before it.
uint32_t cell(const std::vector<float>& cuts, float v) {
    return uint32_t(std::upper_bound(cuts.begin(), cuts.end(), v) - cuts.begin());
}

} // namespace

uint32_t RegionGrid::home(const Primitive& p) const {
    const float r = boundingRadius(p);
    for (const RegionClass& c : classes_)
        if (r <= c.margin)
            return c.first + cell(c.yCuts, p.y) * c.columns() + cell(c.xCuts, p.x);
    return global();
}

std::vector<uint32_t> RegionGrid::around(const CanvasRect& rect) const {
    std::vector<uint32_t> out;
    for (const RegionClass& c : classes_) {
        const float m = c.margin + kSlack;
        // The cells whose span [cut before, cut after) meets [x - m, x + w + m).
        const uint32_t x0 = cell(c.xCuts, rect.x - m),
                       x1 = uint32_t(std::lower_bound(c.xCuts.begin(), c.xCuts.end(),
                                                      rect.x + rect.width + m) -
                                     c.xCuts.begin());
        const uint32_t y0 = cell(c.yCuts, rect.y - m),
                       y1 = uint32_t(std::lower_bound(c.yCuts.begin(), c.yCuts.end(),
                                                      rect.y + rect.height + m) -
                                     c.yCuts.begin());
        for (uint32_t y = y0; y <= y1; ++y)
            for (uint32_t x = x0; x <= x1; ++x)
                out.push_back(c.first + y * c.columns() + x);
    }
    return out;
}

std::vector<uint32_t> RegionGrid::all() const {
    std::vector<uint32_t> out(count_);
    for (uint32_t i = 0; i < count_; ++i)
        out[i] = i;
    return out;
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

uint64_t combineStateHash(uint64_t headerDigest, uint64_t recordsSum) {
    return mix64(headerDigest ^ mix64(recordsSum + 0x9e3779b97f4a7c15ull));
}

bool parseTopic(std::span<const uint8_t> bytes, TopicName& out) {
    if (bytes.size() != 2)
        return false;
    const uint32_t v = uint32_t(bytes[0]) << 8 | bytes[1];
    if (v == 0)
        out = {TopicName::Kind::Global, 0};
    else if (v < kNodeTopics + 1024)
        out = {TopicName::Kind::Node, v - kNodeTopics};
    else if (v >= kRegionTopics)
        out = {TopicName::Kind::Region, v - kRegionTopics};
    else
        return false;
    return true;
}

} // namespace npr
