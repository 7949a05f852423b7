// Edge blending and black-level maps from the wall's layout: where tiles overlap, each
// projector's light fades with Paul Bourke's ramp and the weights of all projectors covering a
// point are normalised to sum to one in linear light (the four-projector centre of a 2x2 grid
// included); the black-level lift (beta) raises the darker single- and double-covered areas
// to the black of the most-covered ones.
#pragma once

#include "calibration/warp.h"

#include <vector>

namespace npr::calib {

/// Bourke's blend ramp: a (2t)^p for t < 0.5, else 1 - (1 - a)(2(1 - t))^p; 0 at t = 0,
/// 1 at t = 1, `a` at the middle. With a = 0.5, f(t) + f(1 - t) = 1.
double bourke(double t, double a = 0.5, double p = 2.0);

struct BlendParams {
    double a = 0.5, p = 2.0;
    double blackLevel =
        0; ///< a projector's light at signal 0 relative to full white (1/contrast); 0: no lift
};

struct CanvasRect {
    double x = 0, y = 0, width = 0, height = 0;
    bool contains(double px, double py) const {
        return px >= x && py >= y && px < x + width && py < y + height;
    }
};

/// A single-channel float map over a projector's framebuffer, rows top first; sampled with
/// texel centres at ((i + 0.5) / width, (j + 0.5) / height).
struct Map {
    int width = 0, height = 0;
    std::vector<float> values;
    float at(int i, int j) const { return values[size_t(j) * size_t(width) + size_t(i)]; }
    /// Bilinear sample at framebuffer point p (0..1), clamped at the edges.
    float sample(double px, double py) const;
};

class BlendLayout {
  public:
    BlendLayout(std::vector<CanvasRect> tiles, BlendParams params);

    /// Unnormalised ramp of tile i at a canvas point (0 outside its rectangle).
    double ramp(size_t tile, double x, double y) const;
    /// Tile i's share of the light at a canvas point; the shares of all tiles sum to 1 wherever
    /// any tile covers the point.
    double weight(size_t tile, double x, double y) const;
    /// How many tiles cover the point.
    int coverage(double x, double y) const;
    /// The most tiles covering any point of the canvas.
    int maxCoverage() const { return maxCoverage_; }
    /// Tile i's black-level lift at a canvas point: (N - n) b / (n (1 - b)) for n covering tiles
    /// of N at most, so that n projectors at beta give the black of N at zero.
    double beta(size_t tile, double x, double y) const;

    const std::vector<CanvasRect>& tiles() const { return tiles_; }
    const BlendParams& params() const { return params_; }

    /// Tile i's alpha map (linear weights) of width x height texels over its framebuffer:
    /// each texel looks up its canvas point through the warp. Texels the warp leaves outside
    /// the tile's rectangle get 0.
    Map alphaMap(size_t tile, const TileWarp& warp, int width, int height) const;
    Map betaMap(size_t tile, const TileWarp& warp, int width, int height) const;

  private:
    struct Sides {
        double left = 0, right = 0, top = 0, bottom = 0; ///< blend width on each side, canvas px
    };
    std::vector<CanvasRect> tiles_;
    std::vector<Sides> sides_;
    BlendParams params_;
    int maxCoverage_ = 1;
};

} // namespace npr::calib
