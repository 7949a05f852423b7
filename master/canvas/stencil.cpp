// Stencil construction and cache.
#include "canvas/stencil.h"

#include <algorithm>
#include <cmath>

namespace npr {

Stencil Stencil::make(float radiusCells, float falloff) {
    Stencil s;
    s.radius = std::max(radiusCells, 0.25f);
    s.falloff = std::max(falloff, 0.0f);
    s.extent = int(std::ceil(s.radius));
    const int side = 2 * s.extent + 1;
    s.weights.assign(size_t(side) * size_t(side), 0.0f);
    s.rowSpan.assign(size_t(side), {int16_t(1), int16_t(0)}); // empty: first > last
    for (int dy = -s.extent; dy <= s.extent; ++dy) {
        auto& span = s.rowSpan[size_t(dy + s.extent)];
        for (int dx = -s.extent; dx <= s.extent; ++dx) {
            const float t2 = float(dx * dx + dy * dy) / (s.radius * s.radius);
            if (t2 >= 1.0f)
                continue;
            const float w = s.falloff == 0.0f ? 1.0f : std::pow(1.0f - t2, s.falloff);
            if (w <= 0.0f)
                continue;
            s.weights[size_t((dy + s.extent) * side + (dx + s.extent))] = w;
            if (span.first > span.second)
                span = {int16_t(dx), int16_t(dx)};
            span.first = std::min<int16_t>(span.first, int16_t(dx));
            span.second = std::max<int16_t>(span.second, int16_t(dx));
        }
    }
    s.weights3.resize(s.weights.size() * 3);
    for (size_t i = 0; i < s.weights.size(); ++i)
        s.weights3[3 * i] = s.weights3[3 * i + 1] = s.weights3[3 * i + 2] = s.weights[i];
    return s;
}

const Stencil& StencilCache::get(float radiusCells, float falloff) {
    const std::pair<int, int> key{int(std::lround(radiusCells * 4.0f)),
                                  int(std::lround(falloff * 64.0f))};
    auto it = cache_.find(key);
    if (it == cache_.end())
        it = cache_
                 .emplace(key, std::make_unique<Stencil>(Stencil::make(float(key.first) / 4.0f,
                                                                       float(key.second) / 64.0f)))
                 .first;
    return *it->second;
}

} // namespace npr
