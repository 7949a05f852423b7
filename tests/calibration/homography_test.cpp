// Homography estimation: exact recovery, noise, outliers, degenerate input; warps.
#include "calibration/homography.h"
#include "calibration/warp.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <random>

using namespace npr::calib;

namespace {

Homography truth() {
    Homography h;
    h.m = {1.1, 0.08, 30, -0.05, 0.95, 12, 2e-4, -1e-4, 1};
    return h;
}

std::vector<Correspondence> grid(const Homography& h, int n, double noise, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, noise);
    std::vector<Correspondence> out;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const glm::dvec2 p(1400.0 * i / (n - 1), 1050.0 * j / (n - 1));
            out.push_back({p, h.apply(p) + glm::dvec2(g(rng), g(rng))});
        }
    return out;
}

double worst(const Homography& a, const Homography& b) {
    double w = 0;
    for (double y = 0; y <= 1050; y += 75)
        for (double x = 0; x <= 1400; x += 100)
            w = std::max(w, glm::length(a.apply({x, y}) - b.apply({x, y})));
    return w;
}

} // namespace

TEST(Homography, DltRecoversExactMaps) {
    const auto four = grid(truth(), 2, 0, 1);
    EXPECT_LT(worst(fitHomographyDlt(four), truth()), 1e-6);
    EXPECT_LT(worst(fitHomographyDlt(grid(truth(), 7, 0, 1)), truth()), 1e-6);
    const Homography inv = truth().inverse();
    const glm::dvec2 p(321, 654);
    EXPECT_LT(glm::length(inv.apply(truth().apply(p)) - p), 1e-9);
    EXPECT_LT(glm::length((truth() * inv).apply(p) - p), 1e-9);
}

TEST(Homography, RefinementDoesNotLoseToDltOnNoise) {
    const auto points = grid(truth(), 9, 0.5, 7);
    const Homography dlt = fitHomographyDlt(points);
    const Homography refined = refineHomography(dlt, points);
    double rmsDlt, rmsRefined, max;
    reprojectionError(dlt, points, rmsDlt, max);
    reprojectionError(refined, points, rmsRefined, max);
    EXPECT_LE(rmsRefined, rmsDlt + 1e-12);
    EXPECT_LT(worst(refined, truth()), 0.6);
}

TEST(Homography, RansacIgnoresOutliers) {
    auto points = grid(truth(), 10, 0.3, 3);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1500);
    for (size_t i = 0; i < points.size(); i += 3)
        points[i].to = {u(rng), u(rng)};                     // a third are wrong
    EXPECT_GT(worst(fitHomographyDlt(points), truth()), 20); // least squares is dragged away
    const HomographyFit fit = fitHomographyRansac(points);
    EXPECT_LT(worst(fit.h, truth()), 0.6);
    EXPECT_GE(fit.inliers, 66u);
    EXPECT_LE(fit.inliers, 68u);
    EXPECT_LT(fit.rmsError, 1.0);
}

TEST(Homography, DegeneratePointsAreRefused) {
    std::vector<Correspondence> line;
    for (int i = 0; i < 6; ++i)
        line.push_back({{i * 10.0, i * 5.0}, {i * 3.0, i * 7.0 + 1}});
    EXPECT_THROW(fitHomographyDlt(line), DegenerateError);
    EXPECT_THROW(fitHomographyRansac(line), DegenerateError);
    const std::vector<Correspondence> three = {
        {{0, 0}, {0, 0}}, {{1, 0}, {1, 0}}, {{0, 1}, {0, 1}}};
    EXPECT_THROW(fitHomographyDlt(three), DegenerateError);
    // Three of four on a line: no unique map.
    const std::vector<Correspondence> bent = {
        {{0, 0}, {0, 0}}, {{1, 0}, {1, 0}}, {{2, 0}, {2, 0}}, {{0, 1}, {0, 1}}};
    try {
        fitHomographyDlt(bent);
        FAIL() << "three collinear points of four gave a homography";
    } catch (const DegenerateError& e) {
        EXPECT_NE(std::string(e.what()).find("homography"), std::string::npos);
    }
}

TEST(Warp, MeshesInterpolateAndInvert) {
    Homography h;
    h.m = {0.9, 0.05, 0.03, -0.04, 1.05, 0.01, 0.08, -0.05, 1};
    const TileWarp exact = TileWarp::homography(h);
    WarpMesh linear = exact.toMesh(17, 13), cubic = linear;
    cubic.interpolation = Interpolation::Cubic;
    double errLinear = 0, errCubic = 0, edgeCubic = 0;
    for (float y = 0.01f; y < 1; y += 0.037f)
        for (float x = 0.01f; x < 1; x += 0.041f) {
            const glm::vec2 want = exact.map({x, y});
            const bool edge = x < 1 / 16.0f || x > 15 / 16.0f || y < 1 / 12.0f || y > 11 / 12.0f;
            const double c = glm::length(cubic.sample({x, y}) - want);
            (edge ? edgeCubic : errCubic) = std::max(edge ? edgeCubic : errCubic, c);
            errLinear = std::max(errLinear, double(glm::length(linear.sample({x, y}) - want)));
        }
    EXPECT_LT(errLinear, 2e-3);
    // The point of bicubic: curved maps from coarse grids. The border cells, continued
    // linearly past the edge, are no worse than linear.
    EXPECT_LT(errCubic, errLinear / 4);
    EXPECT_LT(edgeCubic, errLinear);
    // Nodes are hit exactly; outside the framebuffer there is nothing.
    EXPECT_LT(glm::length(linear.sample({0.25f, 0.5f}) - exact.map({0.25f, 0.5f})), 1e-6f);
    EXPECT_TRUE(std::isnan(linear.sample({1.2f, 0.5f}).x));
    // The inverse lands where the forward map came from.
    const TileWarp mesh = TileWarp::fromMesh(cubic);
    const InverseWarp inverse(mesh, 256, 192);
    for (glm::vec2 p : {glm::vec2(0.3f, 0.4f), glm::vec2(0.9f, 0.1f), glm::vec2(0.55f, 0.95f)}) {
        const glm::vec2 back = inverse.framebufferAt(mesh.map(p));
        EXPECT_LT(glm::length(back - p), 1e-4f) << p.x << "," << p.y;
    }
}
