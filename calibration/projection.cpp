// Projection simulation.
#include "calibration/projection.h"

#include <algorithm>
#include <cmath>

namespace npr::calib {

namespace {

/// Bilinear sample of channel c at framebuffer point p (0..1), pixel centres at (i + 0.5) / w.
float sampleImage(const Image& im, double px, double py, int c) {
    const double gx = std::clamp(px * im.width - 0.5, 0.0, double(im.width - 1));
    const double gy = std::clamp(py * im.height - 0.5, 0.0, double(im.height - 1));
    const int i = std::min(int(gx), im.width - 1), j = std::min(int(gy), im.height - 1);
    const int i1 = std::min(i + 1, im.width - 1), j1 = std::min(j + 1, im.height - 1);
    const float fx = float(gx - i), fy = float(gy - j);
    const auto at = [&](int x, int y) {
        return im.row(y)[size_t(x) * size_t(im.channels) + size_t(std::min(c, im.channels - 1))];
    };
    return (at(i, j) * (1 - fx) + at(i1, j) * fx) * (1 - fy) +
           (at(i, j1) * (1 - fx) + at(i1, j1) * fx) * fy;
}

} // namespace

Image simulateProjection(const WallCalibration& cal, const std::vector<Image>& fbs, int canvasWidth,
                         int canvasHeight, const ProjectionOptions& o) {
    const int step = std::max(1, o.step);
    Image out;
    out.width = canvasWidth / step, out.height = canvasHeight / step, out.channels = 3;
    out.pixels.assign(size_t(out.width) * size_t(out.height) * 3, 0.0f);
    const double b = o.blackLevel;
    for (size_t t = 0; t < cal.tiles.size() && t < fbs.size(); ++t) {
        const TileCalibration& tc = cal.tiles[t];
        const Image& fb = fbs[t];
        const InverseWarp inverse(tc.warp, std::max(16, tc.outputWidth / 4),
                                  std::max(16, tc.outputHeight / 4));
        const bool meshWarp = tc.warp.kind == TileWarp::Kind::Mesh;
#pragma omp parallel for schedule(dynamic, 8)
        for (int y = 0; y < out.height; ++y) {
            float* row = out.row(y);
            for (int x = 0; x < out.width; ++x) {
                const double cx = (x + 0.5) * step, cy = (y + 0.5) * step;
                const glm::vec2 uv(float((cx - tc.rect.x) / tc.rect.width),
                                   float((cy - tc.rect.y) / tc.rect.height));
                // Meshes are only known over the region; a projective map reaches past it (a
                // projector lights its whole frustum, black outside the region).
                if (meshWarp && (uv.x < 0 || uv.y < 0 || uv.x > 1 || uv.y > 1))
                    continue;
                const glm::vec2 p = inverse.framebufferAt(uv);
                if (!(p.x >= 0 && p.y >= 0 && p.x <= 1 && p.y <= 1))
                    continue;
                for (int c = 0; c < 3; ++c) {
                    const double s = sampleImage(fb, p.x, p.y, c);
                    row[size_t(x) * 3 + size_t(c)] += float(b + (1 - b) * tc.response.decode(s, c));
                }
            }
        }
    }
    return out;
}

Image applyCalibration(const TileCalibration& t, const Image& content) {
    Image out;
    out.width = t.outputWidth, out.height = t.outputHeight, out.channels = 3;
    out.pixels.assign(size_t(out.width) * size_t(out.height) * 3, 0.0f);
#pragma omp parallel for schedule(dynamic, 8)
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const double px = (x + 0.5) / out.width, py = (y + 0.5) / out.height;
            const glm::vec2 uv = t.warp.map({float(px), float(py)});
            if (!(uv.x >= 0 && uv.y >= 0 && uv.x <= 1 && uv.y <= 1))
                continue;
            const double alpha = t.alpha.values.empty() ? 1.0 : t.alpha.sample(px, py);
            const double beta = t.beta.values.empty() ? 0.0 : t.beta.sample(px, py);
            for (int c = 0; c < 3; ++c) {
                const double in = sampleImage(content, uv.x, uv.y, c);
                const double light =
                    std::pow(std::max(in, 0.0), t.contentGamma) * alpha * (1 - beta) + beta;
                out.row(y)[size_t(x) * 3 + size_t(c)] = float(t.response.encode(light, c));
            }
        }
    return out;
}

Image lightToSignal(const Image& light, double floor, double b, double gamma) {
    Image out = light;
    for (float& v : out.pixels)
        v = float(std::pow(std::clamp((double(v) - floor) / (1 - b), 0.0, 1.0), 1 / gamma));
    return out;
}

double psnr(const Image& a, const Image& b, int border) {
    double sum = 0;
    size_t n = 0;
    for (int y = border; y < std::min(a.height, b.height) - border; ++y)
        for (int x = border; x < std::min(a.width, b.width) - border; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = a.row(y)[size_t(x) * size_t(a.channels) + size_t(c)] -
                                 b.row(y)[size_t(x) * size_t(b.channels) + size_t(c)];
                sum += d * d;
                ++n;
            }
    const double mse = n ? sum / double(n) : 0;
    return mse <= 0 ? 200.0 : 10 * std::log10(1.0 / mse);
}

} // namespace npr::calib
