// Stencil: a precomputed attenuation kernel for one radius and falloff, cached per tool setting.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace npr {

/// Weights f(d / R) = (1 - (d/R)^2)^falloff of the cells around a dab centre, d measured from
/// the centre cell's centre in cells; f = 1 at the centre and 0 from d >= R on. Strength is
/// applied by the caller. Rows store the span of cells with non-zero weight, so a dab loops over
/// the disc and not its bounding square.
struct Stencil {
    float radius = 0; ///< in cells
    float falloff = 0;
    int extent = 0;             ///< the kernel covers [-extent, extent]^2
    std::vector<float> weights; ///< (2 extent + 1)^2, row-major, offset (-extent, -extent) first
    /// The same weights with each repeated three times: a vec3 buffer's row then blends as one
    /// contiguous run of floats, which vectorises without shuffles.
    std::vector<float> weights3;
    std::vector<std::pair<int16_t, int16_t>>
        rowSpan; ///< per row: first and last dx with weight > 0

    static Stencil make(float radiusCells, float falloff);
    float at(int dx, int dy) const {
        return weights[size_t((dy + extent) * (2 * extent + 1) + (dx + extent))];
    }
};

/// Builds each kernel once. Keys are the radius in quarter cells and the falloff in 1/64ths.
class StencilCache {
  public:
    const Stencil& get(float radiusCells, float falloff);
    size_t size() const { return cache_.size(); }

  private:
    std::map<std::pair<int, int>, std::unique_ptr<Stencil>> cache_;
};

} // namespace npr
