// The create tool: a jittered lattice, so repeated and overlapping dabs reach the density exactly.
#include "tools/create_tool.h"

#include "canvas/canvas.h"
#include "core/hash.h"

#include <algorithm>
#include <cmath>

namespace npr {

size_t applyCreate(Canvas& canvas, const ToolSettings& t, glm::vec2 centre) {
    if (!canvas.hasActiveLayer() || t.density <= 0.0f || t.radius <= 0.0f)
        return 0;
    Layer& layer = canvas.activeLayer();
    // One site per lattice cell of side `cell`: density sites per 100x100 pixels. Each site sits
    // at a hashed place in the middle half of its cell, so sites are at least cell / 2 apart and
    // a site already taken (a primitive within cell / 4 of it) is never filled twice. The lattice
    // is fixed by the seed, the layer and the density, not by the dab: overlapping dabs along a
    // stroke fill the swept area to the density, no more.
    const float cell = 100.0f / std::sqrt(t.density);
    const float taken = std::max(cell * 0.25f, t.spacing);
    const uint64_t seed = mix64(canvas.seed() ^ 0xc2b2ae3d27d4eb4full) ^
                          mix64(uint64_t(layer.id) << 32 | uint32_t(std::lround(t.density * 64)));
    const float w = float(canvas.geometry().canvasWidth), h = float(canvas.geometry().canvasHeight);
    const int i0 = int(std::floor((centre.x - t.radius) / cell)),
              i1 = int(std::floor((centre.x + t.radius) / cell));
    const int j0 = int(std::floor((centre.y - t.radius) / cell)),
              j1 = int(std::floor((centre.y + t.radius) / cell));
    const float r2 = t.radius * t.radius;
    size_t made = 0;
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const uint64_t site = uint64_t(uint32_t(i)) << 32 | uint32_t(j);
            const float jx = hashUnit(seed, site, 0), jy = hashUnit(seed, site, 1);
            const glm::vec2 p((float(i) + 0.25f + 0.5f * jx) * cell,
                              (float(j) + 0.25f + 0.5f * jy) * cell);
            const glm::vec2 d = p - centre;
            if (d.x * d.x + d.y * d.y > r2)
                continue;
            if (p.x < 0 || p.y < 0 || p.x >= w || p.y >= h)
                continue;
            if (layer.primitives.anyWithin(p, taken))
                continue;
            canvas.createPrimitive(t.createKind, t.createTexture, p.x, p.y);
            ++made;
        }
    return made;
}

} // namespace npr
