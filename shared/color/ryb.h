// RYB <-> RGB conversion on the Gossett and Chen (2004) trilinear colour cube.
#pragma once

#include <glm/glm.hpp>
#include <glm/vec3.hpp>

namespace npr {

namespace ryb_detail {
// Corners indexed by r + 2y + 4b (Gossett and Chen 2004, "Paint Inspired Color Mixing").
inline constexpr float kCorners[8][3] = {
    {1.0f, 1.0f, 1.0f},     // 000 white
    {1.0f, 0.0f, 0.0f},     // 100 red
    {1.0f, 1.0f, 0.0f},     // 010 yellow
    {1.0f, 0.5f, 0.0f},     // 110 orange
    {0.163f, 0.373f, 0.6f}, // 001 blue
    {0.5f, 0.0f, 0.5f},     // 101 purple
    {0.0f, 0.66f, 0.2f},    // 011 green
    {0.2f, 0.094f, 0.0f},   // 111 near black
};
inline glm::vec3 corner(int i) {
    return {kCorners[i][0], kCorners[i][1], kCorners[i][2]};
}
} // namespace ryb_detail

/// RYB (red, yellow, blue paint amounts, each 0..1) to display RGB by trilinear interpolation
/// of the cube's corners. (0,0,0) is white paper; mixing toward (1,1,1) darkens like paint.
/// Inline: the step converts every revisited primitive's colour.
inline glm::vec3 rybToRgb(glm::vec3 ryb) {
    using ryb_detail::corner;
    const float r = ryb.x, y = ryb.y, b = ryb.z;
    const glm::vec3 c00 = corner(0) + r * (corner(1) - corner(0));
    const glm::vec3 c10 = corner(2) + r * (corner(3) - corner(2));
    const glm::vec3 c01 = corner(4) + r * (corner(5) - corner(4));
    const glm::vec3 c11 = corner(6) + r * (corner(7) - corner(6));
    const glm::vec3 c0 = c00 + y * (c10 - c00);
    const glm::vec3 c1 = c01 + y * (c11 - c01);
    return c0 + b * (c1 - c0);
}

/// The 3x3 Jacobian d(rgb)/d(ryb) at ryb, column j = derivative along ryb[j].
void rybToRgbJacobian(glm::vec3 ryb, glm::vec3 columns[3]);

/// RGB to RYB by Gauss-Newton on the cube, clamped to [0,1]^3. In-gamut colours round-trip
/// to within 1e-5; out-of-gamut colours land on the nearest reachable RYB in RGB distance.
glm::vec3 rgbToRyb(glm::vec3 rgb);

/// A 33^3 lookup table baked from rgbToRyb, refined by one Gauss-Newton step per call: the
/// fast path for converting whole images (a source photograph into the colour buffer).
class RgbToRybTable {
  public:
    RgbToRybTable();
    glm::vec3 convert(glm::vec3 rgb) const;

  private:
    static constexpr int kSize = 33;
    glm::vec3 lookup(glm::vec3 rgb) const;
    glm::vec3 table_[kSize * kSize * kSize];
};

} // namespace npr
