// Blend and black-level maps.
#include "calibration/blend.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace npr::calib {

double bourke(double t, double a, double p) {
    t = std::clamp(t, 0.0, 1.0);
    return t < 0.5 ? a * std::pow(2 * t, p) : 1 - (1 - a) * std::pow(2 * (1 - t), p);
}

float Map::sample(double px, double py) const {
    if (width <= 0 || height <= 0)
        return 0;
    const double gx = std::clamp(px * width - 0.5, 0.0, double(width - 1)),
                 gy = std::clamp(py * height - 0.5, 0.0, double(height - 1));
    const int i = std::min(int(gx), width - 1), j = std::min(int(gy), height - 1);
    const int i1 = std::min(i + 1, width - 1), j1 = std::min(j + 1, height - 1);
    const float fx = float(gx - i), fy = float(gy - j);
    return (at(i, j) * (1 - fx) + at(i1, j) * fx) * (1 - fy) +
           (at(i, j1) * (1 - fx) + at(i1, j1) * fx) * fy;
}

BlendLayout::BlendLayout(std::vector<CanvasRect> tiles, BlendParams params)
    : tiles_(std::move(tiles)), params_(params) {
    sides_.resize(tiles_.size());
    for (size_t i = 0; i < tiles_.size(); ++i) {
        const CanvasRect& a = tiles_[i];
        Sides& s = sides_[i];
        for (size_t j = 0; j < tiles_.size(); ++j) {
            if (i == j)
                continue;
            const CanvasRect& b = tiles_[j];
            const double ox = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
            const double oy = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
            if (ox <= 0 || oy <= 0)
                continue;
            // A neighbour reaching past one side: blend across the overlap on that side.
            if (b.x < a.x)
                s.left = std::max(s.left, std::min(ox, a.width));
            if (b.x + b.width > a.x + a.width)
                s.right = std::max(s.right, std::min(ox, a.width));
            if (b.y < a.y)
                s.top = std::max(s.top, std::min(oy, a.height));
            if (b.y + b.height > a.y + a.height)
                s.bottom = std::max(s.bottom, std::min(oy, a.height));
        }
    }
    // The most-covered point lies in one of the cells between distinct edges.
    std::set<double> xs, ys;
    for (const auto& t : tiles_)
        xs.insert({t.x, t.x + t.width}), ys.insert({t.y, t.y + t.height});
    const std::vector<double> vx(xs.begin(), xs.end()), vy(ys.begin(), ys.end());
    for (size_t i = 0; i + 1 < vx.size(); ++i)
        for (size_t j = 0; j + 1 < vy.size(); ++j)
            maxCoverage_ =
                std::max(maxCoverage_, coverage((vx[i] + vx[i + 1]) / 2, (vy[j] + vy[j + 1]) / 2));
}

double BlendLayout::ramp(size_t i, double x, double y) const {
    const CanvasRect& r = tiles_[i];
    if (!r.contains(x, y))
        return 0;
    const Sides& s = sides_[i];
    const auto side = [&](double distance, double width) {
        return width > 0 ? bourke(distance / width, params_.a, params_.p) : 1.0;
    };
    return side(x - r.x, s.left) * side(r.x + r.width - x, s.right) * side(y - r.y, s.top) *
           side(r.y + r.height - y, s.bottom);
}

double BlendLayout::weight(size_t i, double x, double y) const {
    const double own = ramp(i, x, y);
    if (own <= 0)
        return 0;
    double sum = 0;
    for (size_t j = 0; j < tiles_.size(); ++j)
        sum += j == i ? own : ramp(j, x, y);
    return own / sum;
}

int BlendLayout::coverage(double x, double y) const {
    int n = 0;
    for (const auto& t : tiles_)
        n += t.contains(x, y);
    return n;
}

double BlendLayout::beta(size_t i, double x, double y) const {
    const double b = params_.blackLevel;
    if (b <= 0 || !tiles_[i].contains(x, y))
        return 0;
    const int n = coverage(x, y);
    return double(maxCoverage_ - n) * b / (double(n) * (1 - b));
}

namespace {

template <class F>
Map makeMap(const CanvasRect& r, const TileWarp& warp, int width, int height, F value) {
    Map m;
    m.width = width, m.height = height;
    m.values.resize(size_t(width) * size_t(height));
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            const glm::vec2 uv =
                warp.map({(float(i) + 0.5f) / float(width), (float(j) + 0.5f) / float(height)});
            float v = 0;
            if (uv.x >= 0 && uv.y >= 0 && uv.x <= 1 && uv.y <= 1) // NaN fails every comparison
                v = float(value(r.x + double(uv.x) * r.width, r.y + double(uv.y) * r.height));
            m.values[size_t(j) * size_t(width) + size_t(i)] = v;
        }
    return m;
}

/// A point on the rectangle's far edge counts as inside (texel centres can land there).
double inside(double v, double lo, double size) {
    return std::min(v, lo + size * (1 - 1e-9));
}

} // namespace

Map BlendLayout::alphaMap(size_t tile, const TileWarp& warp, int width, int height) const {
    const CanvasRect& r = tiles_[tile];
    return makeMap(r, warp, width, height, [&](double x, double y) {
        return weight(tile, inside(x, r.x, r.width), inside(y, r.y, r.height));
    });
}

Map BlendLayout::betaMap(size_t tile, const TileWarp& warp, int width, int height) const {
    const CanvasRect& r = tiles_[tile];
    return makeMap(r, warp, width, height, [&](double x, double y) {
        return beta(tile, inside(x, r.x, r.width), inside(y, r.y, r.height));
    });
}

} // namespace npr::calib
