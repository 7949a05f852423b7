// Structured-light capture end to end with real processes: four headless render nodes, then
// npr-calibrate capture in the master's place driving them pattern by pattern and a
// simulated camera photographing what they show; the written calibration recovers the
// table's true projector maps, imports into the config, and the running nodes take it.
#include "calibration/mpcdi.h"
#include "calibration/wall_calibration.h"
#include "simulated_camera.h"
#include "wall/wall_config.h"
#include "wall/wall_harness.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace npr::test {
namespace {

constexpr int kCanvasW = 700, kCanvasH = 525, kProjW = 400, kProjH = 300;

TEST(Capture, StructuredLightThroughTheRenderNodes) {
    const auto dir = testDir("capture");
    const auto ports = freePorts();
    const calib::sim::Table table =
        calib::sim::Table::make(kCanvasW, kCanvasH, kProjW, kProjH, 640, 480);
    nlohmann::json tiles = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
        const auto& p = table.projectors[size_t(i)];
        tiles.push_back({{"id", i},
                         {"rect", {int(p.x), int(p.y), kProjW, kProjH}},
                         {"output", {{"width", kProjW}, {"height", kProjH}}}});
    }
    const nlohmann::json wall = {
        {"master",
         {{"host", "127.0.0.1"}, {"publishPort", ports.first}, {"controlPort", ports.second}}},
        {"heartbeatMs", 200},
        {"calibration", {{"blend", {{"gamma", 2.2}}}}},
        {"tiles", tiles}};
    const auto config = dir / "wall.json";
    std::ofstream(config) << nlohmann::json{
        {"format", "npr-config"},
        {"version", 1},
        {"canvas", {{"width", kCanvasW}, {"height", kCanvasH}}},
        {"wall", wall}}.dump(2);
    nlohmann::json points = nlohmann::json::array();
    for (const auto& f : table.fiducials(3))
        points.push_back({{"camera", {f.from.x, f.from.y}}, {"canvas", {f.to.x, f.to.y}}});
    std::ofstream(dir / "fiducials.json")
        << nlohmann::json{{"format", "npr-fiducials"}, {"points", points}}.dump(2);

    std::vector<std::unique_ptr<Process>> nodes;
    for (int i = 0; i < 4; ++i)
        nodes.push_back(std::make_unique<Process>(
            std::vector<std::string>{nodeBinary(), "--config", config.string(), "--tile",
                                     std::to_string(i), "--headless", "--dump",
                                     (dir / ("tile-" + std::to_string(i))).string(),
                                     "--dump-format", "pfm"},
            dir / ("node-" + std::to_string(i) + ".log")));
    const std::string camera =
        std::string(NPR_CAMERA_BIN) + " --dumps " + dir.string() + " --out {file}";
    Process capture({NPR_CALIBRATE_BIN, "capture", "--config", config.string(), "--captures",
                     (dir / "captures").string(), "--camera-command", camera, "--fiducials",
                     (dir / "fiducials.json").string(), "--out", (dir / "table.mpcdi").string(),
                     "--settle-ms", "0", "--picture-format", "pfm", "--shifts", "4"},
                    dir / "capture.log");
    const int rc = capture.wait(std::chrono::seconds(280));
    const std::string log = capture.log();
    ASSERT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("tile 3 (4 of 4): pattern 34 of 34 (phase-y-3) captured"), std::string::npos)
        << log; // progress, every picture
    EXPECT_NE(log.find("wrote " + (dir / "table.mpcdi").string()), std::string::npos);

    // The file is conformant and its warps are the table's truth.
    const calib::MpcdiDocument doc = calib::readMpcdi(dir / "table.mpcdi");
    const WallConfig wallConfig = loadWallConfig(config);
    const calib::WallCalibration cal = calib::fromMpcdi(doc, wallConfig, "table.mpcdi");
    for (size_t t = 0; t < 4; ++t) {
        const calib::TileCalibration& tc = cal.tiles[t];
        double mean, worst;
        table.compare(
            t,
            [&](int x, int y) {
                const glm::vec2 uv = tc.warp.map({float(x) / kProjW, float(y) / kProjH});
                return glm::dvec2(tc.rect.x + uv.x * tc.rect.width,
                                  tc.rect.y + uv.y * tc.rect.height);
            },
            4, mean, worst);
        std::printf("tile %zu through the nodes: error mean %.3f px, max %.3f px\n", t, mean,
                    worst);
        EXPECT_LE(mean, 0.5) << "tile " << t;
        EXPECT_LE(worst, 1.5) << "tile " << t;
    }
    // Back to the canvas: the nodes left pattern mode.
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(eventually(
            [&] { return nodes[size_t(i)]->log().find("capture over") != std::string::npos; },
            std::chrono::seconds(5)))
            << i;

    // Imported, the running nodes take the new calibration within seconds.
    Process import({NPR_CALIBRATE_BIN, "import", "--config", config.string(), "--mpcdi",
                    (dir / "table.mpcdi").string()},
                   dir / "import.log");
    ASSERT_EQ(import.wait(std::chrono::seconds(60)), 0) << import.log();
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(eventually(
            [&] {
                return nodes[size_t(i)]->log().find(
                           "the calibration changed: " + (dir / "table.mpcdi").string() +
                           " applied") != std::string::npos;
            },
            std::chrono::seconds(10)))
            << nodes[size_t(i)]->log();
    // And a node started now shows it too.
    Process again({nodeBinary(), "--config", config.string(), "--tile", "1", "--headless",
                   "--pattern", "grid", "--last-frame", (dir / "grid-1.png").string()},
                  dir / "again.log");
    ASSERT_EQ(again.wait(std::chrono::seconds(60)), 0) << again.log();
    EXPECT_NE(
        again.log().find("calibration from " + (dir / "table.mpcdi").string() + " (mesh warp"),
        std::string::npos)
        << again.log();
}

} // namespace
} // namespace npr::test
