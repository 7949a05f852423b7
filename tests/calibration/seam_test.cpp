// GL tests of the calibration pass and the seams it leaves: the pass agrees with its CPU twin,
// a white canvas comes out uniform on the simulated table, and figure1 survives four
// blended projectors.
#include "app/render_canvas.h"
#include "calibration/projection.h"
#include "calibration/wall_calibration.h"
#include "render/headless_egl.h"
#include "render/pattern_renderer.h"
#include "render/renderer.h"
#include "render/warp_blend_pass.h"
#include "session/session_runner.h"
#include "tile_calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace npr {
namespace {

using namespace calib;

/// A wall of four projectors over a canvas, overlapping by a quarter of a projector.
WallConfig wall2x2(int canvasW, int canvasH, int tileW, int tileH, double blackLevel) {
    WallConfig w;
    w.canvasWidth = canvasW, w.canvasHeight = canvasH;
    for (int i = 0; i < 4; ++i) {
        TileConfig t;
        t.id = i;
        t.region = "tile" + std::to_string(i);
        t.x = i % 2 ? canvasW - tileW : 0, t.y = i / 2 ? canvasH - tileH : 0;
        t.width = t.outputWidth = tileW, t.height = t.outputHeight = tileH;
        w.tiles.push_back(t);
    }
    w.calibration.present = true;
    w.calibration.blackLevel = blackLevel;
    return w;
}

/// Luminance of every simulated pixel against the target; returns the worst relative error.
double worstWhite(const Image& light, double target, int border, double& mean) {
    double worst = 0, sum = 0;
    size_t n = 0;
    for (int y = border; y < light.height - border; ++y)
        for (int x = border; x < light.width - border; ++x) {
            const float* p = light.row(y) + size_t(x) * 3;
            const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            worst = std::max(worst, std::abs(l / target - 1));
            sum += l, ++n;
        }
    mean = sum / double(n);
    return worst;
}

/// Renders each tile's white through the GPU pass; returns the framebuffers.
std::vector<Image> gpuWhite(const WallCalibration& cal, const WallConfig& wall) {
    std::vector<Image> out;
    for (const TileCalibration& t : cal.tiles) {
        HeadlessEgl context(t.outputWidth, t.outputHeight);
        PatternRenderer patterns;
        WarpBlendPass pass;
        pass.set(toPass(t));
        pass.begin(t.outputWidth, t.outputHeight);
        patterns.draw(
            {PatternKind::White, 255},
            RenderView{float(t.rect.x), float(t.rect.y), float(t.rect.width), float(t.rect.height)},
            float(wall.canvasWidth), float(wall.canvasHeight), t.outputWidth, t.outputHeight);
        pass.apply(t.outputWidth, t.outputHeight);
        out.push_back(Renderer().readPixels(t.outputWidth, t.outputHeight));
    }
    return out;
}

TEST(CalibrationPass, GpuMatchesTheCpuTwin) {
    WallConfig wall = wall2x2(800, 600, 480, 360, 0.002);
    Homography h;
    h.m = {0.96, 0.03, 0.01, -0.02, 0.97, 0.02, 0.04, -0.03, 1};
    WarpMesh mesh = TileWarp::homography(h).toMesh(9, 7);
    mesh.interpolation = Interpolation::Cubic;
    const WallCalibration cal =
        layoutCalibration(wall, {{0, TileWarp::homography(h)}, {1, TileWarp::fromMesh(mesh)}});
    // Smooth content, so the two samplers' small differences stay small.
    Image content;
    content.width = 480, content.height = 360, content.channels = 4;
    for (int y = 0; y < 360; ++y)
        for (int x = 0; x < 480; ++x)
            content.pixels.insert(content.pixels.end(), {float(x) / 479, float(y) / 359,
                                                         0.5f + 0.4f * std::sin(x * 0.02f), 1});
    for (int tile : {0, 1, 3}) {
        const TileCalibration& t = cal.tiles[size_t(tile)];
        HeadlessEgl context(t.outputWidth, t.outputHeight);
        PatternRenderer picture;
        WarpBlendPass pass;
        pass.set(toPass(t));
        pass.begin(480, 360);
        picture.drawImage(content, 480, 360);
        pass.apply(t.outputWidth, t.outputHeight);
        const Image gpu = Renderer().readPixels(t.outputWidth, t.outputHeight);
        const Image cpu = applyCalibration(t, content);
        double worst = 0, sum = 0;
        for (int y = 0; y < gpu.height; ++y)
            for (int x = 0; x < gpu.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const double d = std::abs(gpu.row(y)[size_t(x) * 4 + size_t(c)] -
                                              cpu.row(y)[size_t(x) * 3 + size_t(c)]);
                    worst = std::max(worst, d), sum += d;
                }
        const double mean = sum / (double(gpu.width) * gpu.height * 3);
        std::printf("tile %d: GPU vs CPU pass mean %.3f, worst %.2f of 255\n", tile, mean * 255,
                    worst * 255);
        EXPECT_LT(mean * 255, 0.6) << "tile " << tile;
        // Region edges (a texel in or out) may differ by a step; nothing else by more than 2.
        EXPECT_LT(worst * 255, 60) << "tile " << tile;
    }
}

TEST(Seams, WhiteIsUniformOnTheSimulatedTable) {
    const double b = 0.001;
    for (int mode : {0, 1, 2}) { // aligned, keystoned (homographies), keystoned as bicubic meshes
        const bool warped = mode > 0;
        const char* name = mode == 0 ? "aligned" : mode == 1 ? "keystoned" : "keystoned mesh";
        const WallConfig wall = wall2x2(1400, 1050, 800, 600, b);
        std::vector<std::pair<int, TileWarp>> warps;
        if (warped) {
            // Each projector keystoned a little differently; its framebuffer reaches past its
            // rectangle, so the region is covered and the edge falls inside the picture.
            const double k[4][3] = {{0.02, -0.015, 0.01},
                                    {-0.015, 0.02, -0.01},
                                    {0.01, 0.02, 0.008},
                                    {-0.02, -0.01, -0.008}};
            for (int i = 0; i < 4; ++i) {
                Homography h;
                h.m = {1.1, k[i][2], -0.05, k[i][2], 1.1, -0.05, k[i][0], k[i][1], 1};
                for (glm::dvec2 corner :
                     {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1), glm::dvec2(1, 1)}) {
                    const glm::dvec2 r =
                        h.apply(corner); // the framebuffer's corners lie outside the region
                    ASSERT_TRUE((r.x < 0 || r.x > 1) && (r.y < 0 || r.y > 1)) << i;
                }
                if (mode == 1)
                    warps.push_back({i, TileWarp::homography(h)});
                else {
                    WarpMesh mesh = TileWarp::homography(h).toMesh(26, 20);
                    mesh.interpolation = Interpolation::Cubic;
                    warps.push_back({i, TileWarp::fromMesh(std::move(mesh))});
                }
            }
        }
        const WallCalibration cal = layoutCalibration(wall, warps);
        const Image light = simulateProjection(cal, gpuWhite(cal, wall), wall.canvasWidth,
                                               wall.canvasHeight, {b, 1});
        // The target: one projector's white above the black of the most-covered point.
        const double target = (1 - b) + 4 * b;
        double mean = 0;
        const double worst = worstWhite(light, target, 2, mean);
        std::printf("%s: white luminance mean %.5f of target, worst deviation %.3f%%\n", name,
                    mean / target, worst * 100);
        EXPECT_LT(worst, 0.01) << name;
    }
    // Without the blend the overlaps are twice as bright: the test can fail.
    WallConfig wall = wall2x2(1400, 1050, 800, 600, 0);
    WallCalibration unblended = layoutCalibration(wall);
    for (auto& t : unblended.tiles)
        t.alpha.values.clear();
    double mean = 0;
    EXPECT_GT(worstWhite(simulateProjection(unblended, gpuWhite(unblended, wall), 1400, 1050), 1.0,
                         2, mean),
              0.9);
}

TEST(Seams, ATileGivenOverToABufferBlendsWithNoCanvasTile) {
    const WallConfig plain = wall2x2(1400, 1050, 800, 600, 0.002);
    WallConfig withBuffer = plain;
    TileConfig view; // the whole canvas's orientation buffer, over every canvas tile
    view.id = 4, view.region = "tile4", view.showBuffer = 2;
    view.width = view.outputWidth = 1400, view.height = view.outputHeight = 1050;
    withBuffer.tiles.push_back(view);
    const WallCalibration a = layoutCalibration(plain), b = layoutCalibration(withBuffer);
    ASSERT_EQ(b.tiles.size(), 5u);
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(b.tiles[i].alpha.values, a.tiles[i].alpha.values) << "tile " << i;
        EXPECT_EQ(b.tiles[i].beta.values, a.tiles[i].beta.values) << "tile " << i;
    }
    const auto& alpha = b.tiles[4].alpha.values;
    ASSERT_FALSE(alpha.empty());
    EXPECT_EQ(*std::min_element(alpha.begin(), alpha.end()), 1.0f) << "alone: full light";
}

TEST(Seams, Figure1SurvivesFourBlendedProjectors) {
    const Session s =
        loadSession(std::filesystem::path(NPR_SOURCE_DIR) / "configs/sessions/figure1.json");
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    for (uint64_t f = 0; !runner.finished(f); ++f) {
        runner.applyFrame(f);
        canvas.step();
    }
    const int W = canvas.config().width, H = canvas.config().height;
    const double b = 0.001;
    // The synthetic fixture's geometry: four 1600x1200 projectors overlapping 400/300 px.
    const WallConfig wall = wall2x2(W, H, W * 4 / 7, H * 4 / 7, b);
    const WallCalibration cal = layoutCalibration(wall);
    const CanvasRenderScene scene(canvas);
    const glm::vec3 background = canvas.parameters().background;
    Image reference;
    {
        HeadlessEgl context(W, H);
        Renderer renderer;
        renderer.draw(scene.layers(), RenderView{0, 0, float(W), float(H)}, W, H, background);
        reference = renderer.readPixels(W, H);
    }
    std::vector<Image> framebuffers;
    for (const TileCalibration& t : cal.tiles) {
        HeadlessEgl context(t.outputWidth, t.outputHeight);
        Renderer renderer;
        WarpBlendPass pass;
        pass.set(toPass(t));
        pass.begin(t.outputWidth, t.outputHeight);
        renderer.draw(
            scene.layers(),
            RenderView{float(t.rect.x), float(t.rect.y), float(t.rect.width), float(t.rect.height)},
            t.outputWidth, t.outputHeight, background);
        pass.apply(t.outputWidth, t.outputHeight);
        framebuffers.push_back(renderer.readPixels(t.outputWidth, t.outputHeight));
    }
    const Image light = simulateProjection(cal, framebuffers, W, H, {b, 1});
    const Image seen = lightToSignal(light, 4 * b, b, 2.2);
    const double db = psnr(seen, reference);
    std::printf("figure1 on four blended projectors: PSNR %.2f dB against the canvas render\n", db);
    EXPECT_GE(db, 40.0);
    // And the test can tell: one projector a little too bright is far below.
    std::vector<Image> off = framebuffers;
    for (float& v : off[3].pixels)
        v = std::min(1.0f, v * 1.08f);
    EXPECT_LT(
        psnr(lightToSignal(simulateProjection(cal, off, W, H, {b, 1}), 4 * b, b, 2.2), reference),
        40.0);
}

} // namespace
} // namespace npr
