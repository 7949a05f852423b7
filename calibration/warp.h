// A projector's geometric warp: for every point of its framebuffer, where in its region of
// the canvas the picture comes from. Both sides are normalised to 0..1 with y down: the
// framebuffer from its top-left corner, the region from the top-left of the tile's canvas
// rectangle. Identity for an aligned projector, a homography for a flat table seen at an
// angle, a mesh for lens distortion or a curved surface.
#pragma once

#include "calibration/homography.h"

#include <glm/vec2.hpp>

#include <vector>

namespace npr::calib {

enum class Interpolation { Linear, Cubic };

/// A grid of nodes spanning the framebuffer edge to edge: node (i, j) sits at
/// (i / (width - 1), j / (height - 1)) and holds region coordinates, NaN where unlit.
struct WarpMesh {
    int width = 0, height = 0;
    std::vector<glm::vec2> nodes; ///< row-major, top row first
    Interpolation interpolation = Interpolation::Linear;

    const glm::vec2& at(int i, int j) const { return nodes[size_t(j) * size_t(width) + size_t(i)]; }
    /// The region coordinate at framebuffer point p (0..1); NaN outside or where unlit.
    glm::vec2 sample(glm::vec2 p) const;
};

struct TileWarp {
    enum class Kind { Identity, Homography, Mesh } kind = Kind::Identity;
    Homography h; ///< framebuffer (0..1) -> region (0..1)
    WarpMesh mesh;

    static TileWarp identity() { return {}; }
    static TileWarp homography(const Homography& h) { return {Kind::Homography, h, {}}; }
    static TileWarp fromMesh(WarpMesh m) { return {Kind::Mesh, {}, std::move(m)}; }

    glm::vec2 map(glm::vec2 p) const;
    /// The warp sampled as a mesh of width x height nodes (a homography or identity made
    /// explicit, for MPCDI files and the GPU).
    WarpMesh toMesh(int width, int height) const;
};

/// Where framebuffer points of `warp` land: inverts the warp numerically at canvas
/// resolution (for simulating the light on the table). Returns NaN where no framebuffer
/// point maps to `region`.
class InverseWarp {
  public:
    /// Builds a lookup of `width` x `height` cells over the region.
    InverseWarp(const TileWarp& warp, int width, int height);
    glm::vec2 framebufferAt(glm::vec2 region) const;

  private:
    const TileWarp& warp_;
    int width_, height_;
    Homography inverse_;
    std::vector<glm::vec2> seed_; ///< a framebuffer point per region cell, refined by Newton steps
};

} // namespace npr::calib
