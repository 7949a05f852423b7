// Structured light end to end with a simulated camera: four projectors, each with a known
// keystone and barrel distortion, seen by a camera at an angle with vignetting, blur and
// noise; the recovered projector-to-canvas maps must land within 0.5 px mean, 1.5 px max.
#include "calibration/structured_light.h"
#include "calibration/wall_calibration.h"
#include "core/error.h"
#include "simulated_camera.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace npr::calib {
namespace {

constexpr int kCanvasW = 1400, kCanvasH = 1050, kProjW = 800, kProjH = 600, kCamW = 1280,
              kCamH = 960;

TEST(StructuredLight, PatternsDecodeExactlyWithoutACamera) {
    const PatternSequence s = PatternSequence::make(200, 120);
    EXPECT_EQ(s.count(), 2 + 2 * (5 + 4) + 16);
    std::vector<Image> shots;
    for (int k = 0; k < s.count(); ++k)
        shots.push_back(s.light(k));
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
    const sim::Table table = sim::Table::make(kCanvasW, kCanvasH, kProjW, kProjH, kCamW, kCamH);
    const Homography cameraToCanvas = fitHomographyDlt(table.fiducials(11));
    const PatternSequence seq = PatternSequence::make(kProjW, kProjH);
    double allMean = 0, allMax = 0;
    std::vector<std::pair<int, TileWarp>> recovered;
    uint32_t seed = 1;
    for (size_t t = 0; t < 4; ++t) {
        const std::vector<std::vector<glm::dvec2>> maps = {table.framebufferOfCamera(t)};
        std::vector<Image> shots;
        for (int k = 0; k < seq.count(); ++k) {
            const Image light = seq.light(k);
            shots.push_back(table.photograph({&light}, maps, seed++));
        }
        const Decoded decoded = decodeCaptures(seq, shots);
        const ProjectorMapping m = mapProjector(decoded, cameraToCanvas, kProjW, kProjH);
        double mean, worst, meanGlobal, worstGlobal;
        table.compare(
            t,
            [&](int x, int y) {
                return m.mesh.sample({float(x) / kProjW, float(y) / kProjH});
            },
            4, mean, worst);
        table.compare(
            t,
            [&](int x, int y) {
                return m.global.apply({double(x), double(y)});
            },
            4, meanGlobal, worstGlobal);
        std::printf("projector %zu: %zu of %d camera pixels decode, %zu correspondences kept; "
                    "error mean %.3f px, max %.3f px "
                    "(a homography alone: max %.2f px)\n",
                    t, decoded.valid, kCamW * kCamH, m.inliers, mean, worst, worstGlobal);
        EXPECT_LE(mean, 0.5) << "projector " << t;
        EXPECT_LE(worst, 1.5) << "projector " << t;
        EXPECT_GT(worstGlobal, 2.0) << "the distortion should need the mesh";
        allMean += mean / 4, allMax = std::max(allMax, worst);
        const sim::TrueProjector& p = table.projectors[t];
        recovered.emplace_back(int(t), regionWarp(m.mesh, p.x, p.y, p.width, p.height));
    }
    std::printf("all four: mean %.3f px, max %.3f px\n", allMean, allMax);
    // What capture would write: blend maps through the measured warps, as MPCDI (it reads
    // back strict; docs/CALIBRATION.md's pictures are made from it).
    WallConfig wall;
    wall.canvasWidth = kCanvasW, wall.canvasHeight = kCanvasH;
    for (int t = 0; t < 4; ++t) {
        TileConfig tile;
        tile.id = t, tile.region = "tile" + std::to_string(t);
        tile.x = t % 2 ? 600 : 0, tile.y = t / 2 ? 450 : 0, tile.width = tile.outputWidth = kProjW,
        tile.height = tile.outputHeight = kProjH;
        wall.tiles.push_back(tile);
    }
    wall.calibration.present = true;
    const auto file =
        std::filesystem::path(NPR_TEST_OUT) / "calibration" / "simulated-capture.mpcdi";
    std::filesystem::create_directories(file.parent_path());
    writeMpcdi(file, toMpcdi(layoutCalibration(wall, recovered), wall));
    const WallCalibration back = fromMpcdi(readMpcdi(file), wall, file.string());
    ASSERT_EQ(back.tiles.size(), 4u);
    EXPECT_EQ(back.tiles[2].warp.kind, TileWarp::Kind::Mesh);
    const glm::vec2 a = back.tiles[2].warp.map({0.3f, 0.6f}),
                    b = recovered[2].second.map({0.3f, 0.6f});
    EXPECT_LT(glm::length(a - b) * 800, 0.05f); // the file keeps the warp to a twentieth of a pixel
}

} // namespace
} // namespace npr::calib
