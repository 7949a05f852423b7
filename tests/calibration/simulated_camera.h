// A simulated table for structured-light tests: projectors with a known keystone and barrel
// distortion over their canvas rectangles, and a camera that sees the table at an angle with
// vignetting, a little defocus and sensor noise. Shared by the in-process test and the
// camera program the capture wall test runs (npr_test_camera).
#pragma once

#include "calibration/homography.h"
#include "image/image_io.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace npr::calib::sim {

struct TrueProjector {
    double x = 0, y = 0, width = 0, height = 0; ///< its canvas rectangle
    int projW = 0, projH = 0;
    Homography keystone; ///< distorted framebuffer (0..1) -> region (0..1)
    double k1 = 0;       ///< barrel distortion of its lens

    glm::dvec2 distort(glm::dvec2 n) const {
        const glm::dvec2 d = n - 0.5;
        return 0.5 + d * (1 + k1 * glm::dot(d, d));
    }
    /// Framebuffer pixels -> canvas pixels.
    glm::dvec2 toCanvas(glm::dvec2 px) const {
        const glm::dvec2 uv = keystone.apply(distort(px / glm::dvec2(projW, projH)));
        return {x + uv.x * width, y + uv.y * height};
    }
    glm::dvec2 toFramebuffer(glm::dvec2 canvas, const Homography& inverseKeystone) const {
        const glm::dvec2 uv((canvas.x - x) / width, (canvas.y - y) / height);
        const glm::dvec2 d = inverseKeystone.apply(uv);
        glm::dvec2 n = d; // undistort by fixed-point iteration
        for (int i = 0; i < 20; ++i)
            n = 0.5 + (d - 0.5) / (1 + k1 * glm::dot(n - 0.5, n - 0.5));
        return n * glm::dvec2(projW, projH);
    }
};

struct Table {
    int canvasW = 0, canvasH = 0, camW = 0, camH = 0;
    Homography canvasToCamera;
    std::vector<TrueProjector> projectors;

    /// 2x2 projectors of projW x projH overlapping by a quarter, the camera at an angle.
    static Table make(int canvasW, int canvasH, int projW, int projH, int camW, int camH) {
        Table t;
        t.canvasW = canvasW, t.canvasH = canvasH, t.camW = camW, t.camH = camH;
        const double sx = camW / 1280.0, sy = camH / 960.0;
        const std::vector<glm::dvec2> canvas = {
            {0, 0}, {canvasW, 0}, {canvasW, canvasH}, {0, canvasH}};
        const std::vector<glm::dvec2> camera = {
            {95 * sx, 70 * sy}, {1205 * sx, 40 * sy}, {1250 * sx, 925 * sy}, {40 * sx, 890 * sy}};
        std::vector<Correspondence> view;
        for (int i = 0; i < 4; ++i)
            view.push_back({canvas[size_t(i)], camera[size_t(i)]});
        t.canvasToCamera = fitHomographyDlt(view);
        const double keys[4][4] = {{0.03, -0.02, 0.012, 0.04},
                                   {-0.025, 0.02, -0.01, -0.03},
                                   {0.02, 0.025, 0.008, 0.05},
                                   {-0.02, -0.015, -0.012, 0.03}};
        for (int i = 0; i < 4; ++i) {
            TrueProjector p;
            p.x = i % 2 ? canvasW - projW : 0, p.y = i / 2 ? canvasH - projH : 0, p.width = projW,
            p.height = projH;
            p.projW = projW, p.projH = projH;
            p.keystone.m = {1.08,  keys[i][2], -0.04,      keys[i][2], 1.08,
                            -0.04, keys[i][0], keys[i][1], 1};
            p.k1 = keys[i][3];
            t.projectors.push_back(p);
        }
        return t;
    }

    /// The technician's fiducials: corners and edge midpoints, marked to a fifth of a pixel.
    std::vector<Correspondence> fiducials(uint32_t seed) const {
        std::mt19937 rng(seed);
        std::normal_distribution<double> mark(0, 0.2);
        std::vector<Correspondence> out;
        for (double fy : {0.0, 0.5, 1.0})
            for (double fx : {0.0, 0.5, 1.0}) {
                const glm::dvec2 c(fx * canvasW, fy * canvasH);
                out.push_back({canvasToCamera.apply(c) + glm::dvec2(mark(rng), mark(rng)), c});
            }
        return out;
    }

    /// For every camera pixel, the point of projector i's framebuffer it sees (pixels).
    std::vector<glm::dvec2> framebufferOfCamera(size_t i) const {
        std::vector<glm::dvec2> out(size_t(camW) * size_t(camH));
        const Homography toCanvas = canvasToCamera.inverse(),
                         inverseKeystone = projectors[i].keystone.inverse();
#pragma omp parallel for
        for (int y = 0; y < camH; ++y)
            for (int x = 0; x < camW; ++x)
                out[size_t(y) * size_t(camW) + size_t(x)] = projectors[i].toFramebuffer(
                    toCanvas.apply({x + 0.5, y + 0.5}), inverseKeystone);
        return out;
    }

    /// The camera's picture of the projectors' light (one channel, 0..1 each, or empty for a
    /// projector that is off): ambient light, vignetting, albedo, defocus, sensor noise.
    Image photograph(const std::vector<const Image*>& lights,
                     const std::vector<std::vector<glm::dvec2>>& maps, uint32_t seed) const {
        std::vector<float> clean(size_t(camW) * size_t(camH));
#pragma omp parallel for
        for (int y = 0; y < camH; ++y)
            for (int x = 0; x < camW; ++x) {
                const double dx = (x - camW / 2.0) / camW, dy = (y - camH / 2.0) / camW;
                const double v = 1 / (1 + 2.2 * (dx * dx + dy * dy)),
                             vignette = v * v; // about 0.55 in the corners
                double light = 0;
                for (size_t i = 0; i < lights.size(); ++i) {
                    if (!lights[i])
                        continue;
                    const glm::dvec2 p = maps[i][size_t(y) * size_t(camW) + size_t(x)];
                    if (p.x >= 0 && p.y >= 0 && p.x < projectors[i].projW &&
                        p.y < projectors[i].projH)
                        light += 0.002 + 0.998 * bilinear(*lights[i], p.x, p.y);
                }
                clean[size_t(y) * size_t(camW) + size_t(x)] = float(0.04 + vignette * 0.85 * light);
            }
        // Sensor noise from a table of normal samples at a random offset per picture.
        static const std::vector<float> table = [] {
            std::mt19937 r(99);
            std::normal_distribution<float> g(0, 0.01f);
            std::vector<float> t(size_t(1) << 21);
            for (float& v : t)
                v = g(r);
            return t;
        }();
        const size_t offset = std::mt19937(seed)() & (table.size() - 1);
        Image out;
        out.width = camW, out.height = camH, out.channels = 1;
        out.pixels.resize(clean.size());
#pragma omp parallel for
        for (int y = 0; y < camH; ++y)
            for (int x = 0; x < camW; ++x) {
                float s = 0;
                for (int j = -1; j <= 1; ++j)
                    for (int i = -1; i <= 1; ++i) {
                        const int xx = std::clamp(x + i, 0, camW - 1),
                                  yy = std::clamp(y + j, 0, camH - 1);
                        s += clean[size_t(yy) * size_t(camW) + size_t(xx)] *
                             float((2 - std::abs(i)) * (2 - std::abs(j)));
                    }
                const float noise =
                    table[(size_t(y) * size_t(camW) + size_t(x) + offset) & (table.size() - 1)];
                out.pixels[size_t(y) * size_t(camW) + size_t(x)] =
                    std::clamp(s / 16 + noise, 0.0f, 1.0f);
            }
        return out;
    }

    static float bilinear(const Image& im, double x, double y) {
        x = std::clamp(x - 0.5, 0.0, double(im.width - 1)),
        y = std::clamp(y - 0.5, 0.0, double(im.height - 1));
        const int i = std::min(int(x), im.width - 2), j = std::min(int(y), im.height - 2);
        const float fx = float(x - i), fy = float(y - j);
        const auto at = [&](int a, int b) {
            return im.pixels[(size_t(b) * size_t(im.width) + size_t(a)) * size_t(im.channels)];
        };
        return (at(i, j) * (1 - fx) + at(i + 1, j) * fx) * (1 - fy) +
               (at(i, j + 1) * (1 - fx) + at(i + 1, j + 1) * fx) * fy;
    }

    /// Worst and mean distance between a recovered framebuffer->canvas map and the truth,
    /// over framebuffer points every `step` pixels that land on the canvas and in the camera.
    template <class Map>
    void compare(size_t i, Map&& recovered, int step, double& mean, double& worst) const {
        double sum = 0;
        size_t n = 0;
        worst = 0;
        const TrueProjector& p = projectors[i];
        for (int y = 0; y <= p.projH; y += step)
            for (int x = 0; x <= p.projW; x += step) {
                const glm::dvec2 want = p.toCanvas({double(x), double(y)});
                const glm::dvec2 cam = canvasToCamera.apply(want);
                if (want.x < 0 || want.y < 0 || want.x > canvasW || want.y > canvasH || cam.x < 2 ||
                    cam.y < 2 || cam.x > camW - 2 || cam.y > camH - 2)
                    continue;
                const double e = glm::length(glm::dvec2(recovered(x, y)) - want);
                sum += e, worst = std::max(worst, e), ++n;
            }
        mean = n ? sum / double(n) : 1e9;
    }
};

} // namespace npr::calib::sim
