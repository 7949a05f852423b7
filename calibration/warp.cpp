// Warps: mesh sampling, conversion to meshes, numerical inversion.
#include "calibration/warp.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace npr::calib {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool finite(glm::vec2 v) {
    return std::isfinite(v.x) && std::isfinite(v.y);
}

/// Catmull-Rom weights for a sample at fraction t between the second and third of four nodes.
void catmullRom(float t, float w[4]) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2 * t2 - t);
    w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5f * (t3 - t2);
}

} // namespace

glm::vec2 WarpMesh::sample(glm::vec2 p) const {
    if (width < 2 || height < 2 || !(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1))
        return {kNaN, kNaN};
    const float gx = p.x * float(width - 1), gy = p.y * float(height - 1);
    const int i = std::min(int(gx), width - 2), j = std::min(int(gy), height - 2);
    const float fx = gx - float(i), fy = gy - float(j);
    const glm::vec2 a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
    const glm::vec2 linear = (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
    if (interpolation == Interpolation::Linear || !finite(linear))
        return linear;
    float wx[4], wy[4];
    catmullRom(fx, wx);
    catmullRom(fy, wy);
    glm::vec2 sum(0);
    for (int dj = -1; dj <= 2; ++dj)
        for (int di = -1; di <= 2; ++di) {
            // Past the edge the grid is continued linearly (reflected differences), so the
            // border cells are not pulled towards a clamped node.
            const int ii = std::clamp(i + di, 0, width - 1), jj = std::clamp(j + dj, 0, height - 1);
            glm::vec2 v = at(ii, jj);
            if (ii != i + di)
                v = 2.0f * at(ii, jj) - at(std::clamp(2 * ii - (i + di), 0, width - 1), jj);
            if (jj != j + dj) {
                const int jr = std::clamp(2 * jj - (j + dj), 0, height - 1);
                glm::vec2 r = at(ii, jr);
                if (ii != i + di)
                    r = 2.0f * at(ii, jr) - at(std::clamp(2 * ii - (i + di), 0, width - 1), jr);
                v = 2.0f * v - r;
            }
            if (!finite(v))
                return linear; // a hole nearby: stay with what the four nodes say
            sum += v * (wx[di + 1] * wy[dj + 1]);
        }
    return sum;
}

glm::vec2 TileWarp::map(glm::vec2 p) const {
    switch (kind) {
    case Kind::Identity:
        return p;
    case Kind::Homography:
        return glm::vec2(h.apply(glm::dvec2(p)));
    case Kind::Mesh:
        return mesh.sample(p);
    }
    return p;
}

WarpMesh TileWarp::toMesh(int width, int height) const {
    if (kind == Kind::Mesh && mesh.width == width && mesh.height == height)
        return mesh;
    WarpMesh m;
    m.width = width, m.height = height;
    m.interpolation = kind == Kind::Mesh ? mesh.interpolation : Interpolation::Linear;
    m.nodes.resize(size_t(width) * size_t(height));
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i)
            m.nodes[size_t(j) * size_t(width) + size_t(i)] =
                map({float(i) / float(width - 1), float(j) / float(height - 1)});
    return m;
}

InverseWarp::InverseWarp(const TileWarp& warp, int width, int height)
    : warp_(warp), width_(width), height_(height) {
    if (warp.kind == TileWarp::Kind::Homography)
        inverse_ = warp.h.inverse();
    if (warp.kind != TileWarp::Kind::Mesh)
        return;
    // Seeds: forward-map a dense set of framebuffer points and keep, per region cell, the
    // one landing closest to the cell's centre.
    seed_.assign(size_t(width) * size_t(height), {kNaN, kNaN});
    std::vector<float> best(seed_.size(), std::numeric_limits<float>::max());
    // Three forward samples per cell and axis, so every cell the warp reaches gets a seed.
    const int sx = 3 * std::max(64, width), sy = 3 * std::max(64, height);
    for (int y = 0; y <= sy; ++y)
        for (int x = 0; x <= sx; ++x) {
            const glm::vec2 p(float(x) / float(sx), float(y) / float(sy));
            const glm::vec2 r = warp.map(p);
            if (!finite(r) || r.x < 0 || r.y < 0 || r.x > 1 || r.y > 1)
                continue;
            const int cx = std::min(int(r.x * float(width)), width - 1),
                      cy = std::min(int(r.y * float(height)), height - 1);
            const glm::vec2 centre((float(cx) + 0.5f) / float(width),
                                   (float(cy) + 0.5f) / float(height));
            const float d = glm::dot(r - centre, r - centre);
            const size_t k = size_t(cy) * size_t(width) + size_t(cx);
            if (d < best[k])
                best[k] = d, seed_[k] = p;
        }
}

glm::vec2 InverseWarp::framebufferAt(glm::vec2 r) const {
    switch (warp_.kind) {
    case TileWarp::Kind::Identity:
        return r;
    case TileWarp::Kind::Homography:
        return glm::vec2(inverse_.apply(glm::dvec2(r)));
    case TileWarp::Kind::Mesh:
        break;
    }
    if (!(r.x >= 0 && r.y >= 0 && r.x <= 1 && r.y <= 1))
        return {kNaN, kNaN};
    const int cx = std::min(int(r.x * float(width_)), width_ - 1),
              cy = std::min(int(r.y * float(height_)), height_ - 1);
    glm::vec2 p = seed_[size_t(cy) * size_t(width_) + size_t(cx)];
    for (int dy = -1; dy <= 1 && !finite(p); ++dy) // an empty cell at the edge: a neighbour's seed
        for (int dx = -1; dx <= 1 && !finite(p); ++dx) {
            const int nx = std::clamp(cx + dx, 0, width_ - 1),
                      ny = std::clamp(cy + dy, 0, height_ - 1);
            p = seed_[size_t(ny) * size_t(width_) + size_t(nx)];
        }
    if (!finite(p))
        return p;
    // Newton on warp(p) = r with a finite-difference Jacobian.
    const float e = 1e-4f;
    for (int it = 0; it < 8; ++it) {
        const glm::vec2 f = warp_.map(p) - r;
        if (!finite(f))
            return {kNaN, kNaN};
        if (glm::dot(f, f) < 1e-14f)
            break;
        const glm::vec2 fx =
            (warp_.map(p + glm::vec2(e, 0)) - warp_.map(p - glm::vec2(e, 0))) / (2 * e);
        const glm::vec2 fy =
            (warp_.map(p + glm::vec2(0, e)) - warp_.map(p - glm::vec2(0, e))) / (2 * e);
        const float det = fx.x * fy.y - fy.x * fx.y;
        if (!std::isfinite(det) || std::abs(det) < 1e-12f)
            break;
        p -= glm::vec2(fy.y * f.x - fy.x * f.y, -fx.y * f.x + fx.x * f.y) / det;
        p = glm::clamp(p, glm::vec2(0), glm::vec2(1));
    }
    const glm::vec2 f = warp_.map(p) - r;
    if (!finite(f) || glm::length(f) > 1e-3f)
        return {kNaN, kNaN};
    return p;
}

} // namespace npr::calib
