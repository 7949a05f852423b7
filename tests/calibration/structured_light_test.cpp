// Structured light end to end with a simulated camera: four projectors, each with a known
// keystone and barrel distortion, seen by a camera at an angle with vignetting, blur and
// noise; the recovered projector-to-canvas maps must land within 0.5 px mean, 1.5 px max.
#include "core/error.h"
#include "structured_light.h"
#include "wall_calibration.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace npr::calib {
namespace {

constexpr int kCanvasW = 1400, kCanvasH = 1050, kProjW = 800, kProjH = 600, kCamW = 1280, kCamH = 960;

/// The truth of one projector: framebuffer pixels -> canvas pixels through barrel distortion
/// of its lens and a keystone onto its rectangle.
struct TrueProjector {
    CanvasRect rect;
    Homography keystone; ///< distorted framebuffer (0..1) -> region (0..1)
    double k1 = 0;

    glm::dvec2 distort(glm::dvec2 n) const {
        const glm::dvec2 d = n - 0.5;
        return 0.5 + d * (1 + k1 * glm::dot(d, d));
    }
    glm::dvec2 toCanvas(glm::dvec2 px) const {
        const glm::dvec2 uv = keystone.apply(distort(px / glm::dvec2(kProjW, kProjH)));
        return {rect.x + uv.x * rect.width, rect.y + uv.y * rect.height};
    }
    glm::dvec2 toFramebuffer(glm::dvec2 canvas) const {
        const glm::dvec2 uv((canvas.x - rect.x) / rect.width, (canvas.y - rect.y) / rect.height);
        const glm::dvec2 d = keystone.inverse().apply(uv);
        glm::dvec2 n = d; // undistort by fixed-point iteration
        for (int i = 0; i < 20; ++i) n = 0.5 + (d - 0.5) / (1 + k1 * glm::dot(n - 0.5, n - 0.5));
        return n * glm::dvec2(kProjW, kProjH);
    }
};

float bilinear(const Image& im, double x, double y) {
    x = std::clamp(x - 0.5, 0.0, double(im.width - 1)), y = std::clamp(y - 0.5, 0.0, double(im.height - 1));
    const int i = std::min(int(x), im.width - 2), j = std::min(int(y), im.height - 2);
    const float fx = float(x - i), fy = float(y - j);
    const auto at = [&](int a, int b) { return im.pixels[size_t(b) * size_t(im.width) + size_t(a)]; };
    return (at(i, j) * (1 - fx) + at(i + 1, j) * fx) * (1 - fy) + (at(i, j + 1) * (1 - fx) + at(i + 1, j + 1) * fx) * fy;
}

/// The camera's picture of one pattern: ambient light, vignetting, the table's albedo, a
/// little defocus, sensor noise.
Image photograph(const Image& light, const std::vector<glm::dvec2>& framebufferOfCameraPixel, std::mt19937& rng) {
    Image clean;
    clean.width = kCamW, clean.height = kCamH, clean.channels = 1;
    clean.pixels.resize(size_t(kCamW) * kCamH);
#pragma omp parallel for
    for (int y = 0; y < kCamH; ++y)
        for (int x = 0; x < kCamW; ++x) {
            const glm::dvec2 p = framebufferOfCameraPixel[size_t(y) * kCamW + size_t(x)];
            const bool lit = p.x >= 0 && p.y >= 0 && p.x < kProjW && p.y < kProjH;
            const double dx = (x - kCamW / 2.0) / kCamW, dy = (y - kCamH / 2.0) / kCamW;
            const double v = 1 / (1 + 2.2 * (dx * dx + dy * dy)), vignette = v * v; // about 0.55 in the corners
            clean.pixels[size_t(y) * kCamW + size_t(x)] = float(0.04 + vignette * 0.85 * (lit ? 0.002 + 0.998 * bilinear(light, p.x, p.y) : 0.0));
        }
    // Sensor noise from a table of normal samples at a random offset per picture (drawing
    // 1.2 million fresh samples per picture would be most of this test's time).
    static const std::vector<float> table = [] {
        std::mt19937 r(99);
        std::normal_distribution<float> g(0, 0.01f);
        std::vector<float> t(size_t(1) << 21);
        for (float& v : t) v = g(r);
        return t;
    }();
    const size_t offset = rng() & (table.size() - 1);
    Image out;
    out.width = kCamW, out.height = kCamH, out.channels = 1;
    out.pixels.resize(clean.pixels.size());
#pragma omp parallel for
    for (int y = 0; y < kCamH; ++y) {
        for (int x = 0; x < kCamW; ++x) {
            float s = 0;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i) {
                    const int xx = std::clamp(x + i, 0, kCamW - 1), yy = std::clamp(y + j, 0, kCamH - 1);
                    s += clean.pixels[size_t(yy) * kCamW + size_t(xx)] * float((2 - std::abs(i)) * (2 - std::abs(j)));
                }
            const float noise = table[(size_t(y) * kCamW + size_t(x) + offset) & (table.size() - 1)];
            out.pixels[size_t(y) * kCamW + size_t(x)] = std::clamp(s / 16 + noise, 0.0f, 1.0f);
        }
    }
    return out;
}

TEST(StructuredLight, PatternsDecodeExactlyWithoutACamera) {
    const PatternSequence s = PatternSequence::make(200, 120);
    EXPECT_EQ(s.count(), 2 + 2 * (5 + 4) + 16);
    std::vector<Image> shots;
    for (int k = 0; k < s.count(); ++k) shots.push_back(s.light(k));
    const Decoded d = decodeCaptures(s, shots);
    EXPECT_EQ(d.valid, size_t(200 * 120));
    for (int y = 0; y < 120; y += 7)
        for (int x = 0; x < 200; x += 11) {
            const glm::vec2 p = d.projector[size_t(y) * 200 + size_t(x)];
            ASSERT_NEAR(p.x, x + 0.5, 1e-3) << x << "," << y;
            ASSERT_NEAR(p.y, y + 0.5, 1e-3) << x << "," << y;
        }
    EXPECT_EQ(s.name(2), "gray-x-0");
    EXPECT_EQ(s.name(s.count() - 1), "phase-y-7");
    shots.pop_back();
    EXPECT_THROW(decodeCaptures(s, shots), InputError);
}

TEST(StructuredLight, SimulatedCameraRecoversFourProjectors) {
    // The camera sees the table at an angle.
    const std::vector<glm::dvec2> canvasCorners = {{0, 0}, {kCanvasW, 0}, {kCanvasW, kCanvasH}, {0, kCanvasH}};
    const std::vector<glm::dvec2> cameraCorners = {{95, 70}, {1205, 40}, {1250, 925}, {40, 890}};
    std::vector<Correspondence> view;
    for (int i = 0; i < 4; ++i) view.push_back({canvasCorners[size_t(i)], cameraCorners[size_t(i)]});
    const Homography canvasToCamera = fitHomographyDlt(view);
    // The technician's fiducials: corners and edge midpoints, marked to a fifth of a pixel.
    std::mt19937 rng(11);
    std::normal_distribution<double> mark(0, 0.2);
    std::vector<Correspondence> fiducials;
    for (double fy : {0.0, 0.5, 1.0})
        for (double fx : {0.0, 0.5, 1.0}) {
            const glm::dvec2 c(fx * kCanvasW, fy * kCanvasH);
            fiducials.push_back({canvasToCamera.apply(c) + glm::dvec2(mark(rng), mark(rng)), c});
        }
    const Homography cameraToCanvas = fitHomographyDlt(fiducials);

    const double keys[4][4] = {{0.03, -0.02, 0.012, 0.04}, {-0.025, 0.02, -0.01, -0.03}, {0.02, 0.025, 0.008, 0.05}, {-0.02, -0.015, -0.012, 0.03}};
    const PatternSequence seq = PatternSequence::make(kProjW, kProjH);
    double allMean = 0, allMax = 0;
    for (int t = 0; t < 4; ++t) {
        TrueProjector truth;
        truth.rect = {t % 2 ? 600.0 : 0.0, t / 2 ? 450.0 : 0.0, 800, 600};
        truth.keystone.m = {1.08, keys[t][2], -0.04, keys[t][2], 1.08, -0.04, keys[t][0], keys[t][1], 1};
        truth.k1 = keys[t][3];
        std::vector<glm::dvec2> fbOfCam(size_t(kCamW) * kCamH);
        const Homography cameraToCanvasTrue = canvasToCamera.inverse();
        for (int y = 0; y < kCamH; ++y)
            for (int x = 0; x < kCamW; ++x) fbOfCam[size_t(y) * kCamW + size_t(x)] = truth.toFramebuffer(cameraToCanvasTrue.apply({x + 0.5, y + 0.5}));
        std::vector<Image> shots;
        for (int k = 0; k < seq.count(); ++k) shots.push_back(photograph(seq.light(k), fbOfCam, rng));
        const Decoded decoded = decodeCaptures(seq, shots);
        const ProjectorMapping m = mapProjector(decoded, cameraToCanvas, kProjW, kProjH);
        double sum = 0, worst = 0, worstGlobal = 0;
        size_t n = 0;
        for (int y = 0; y <= kProjH; y += 4)
            for (int x = 0; x <= kProjW; x += 4) {
                const glm::dvec2 want = truth.toCanvas({double(x), double(y)});
                const glm::dvec2 cam = canvasToCamera.apply(want);
                if (want.x < 0 || want.y < 0 || want.x > kCanvasW || want.y > kCanvasH || cam.x < 2 || cam.y < 2 || cam.x > kCamW - 2 || cam.y > kCamH - 2)
                    continue;
                const glm::dvec2 got(m.mesh.sample({float(x) / kProjW, float(y) / kProjH}));
                const double e = glm::length(got - want);
                sum += e, worst = std::max(worst, e), ++n;
                worstGlobal = std::max(worstGlobal, glm::length(m.global.apply({double(x), double(y)}) - want));
            }
        const double mean = sum / double(n);
        std::printf("projector %d: %zu of %d camera pixels decode, %zu correspondences kept; error mean %.3f px, max %.3f px "
                    "(a homography alone: max %.2f px)\n",
                    t, decoded.valid, kCamW * kCamH, m.inliers, mean, worst, worstGlobal);
        EXPECT_LE(mean, 0.5) << "projector " << t;
        EXPECT_LE(worst, 1.5) << "projector " << t;
        EXPECT_GT(worstGlobal, 2.0) << "the distortion should need the mesh";
        allMean += mean / 4, allMax = std::max(allMax, worst);
    }
    std::printf("all four: mean %.3f px, max %.3f px\n", allMean, allMax);
}

} // namespace
} // namespace npr::calib
