// The buffer made visible on a wall of real processes: a tile given over to the orientation
// buffer ("show": "buffer:orientation") beside a tile showing the canvas. The render nodes hold
// no buffers: the master sends the picture, and the canvas tile shows the size buffer while the
// palette's view is on, then the canvas again.
#include "image/image_io.h"
#include "wall/wall_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace npr {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test::nodeStats;
using test::Process;
using test::psnr;

TEST(Wall, ATileShowsTheOrientationBufferBesideATileShowingTheCanvas) {
    const fs::path dir = test::testDir("buffer_wall");
    const nlohmann::json tiles = {
        {"tiles",
         {{{"id", 0}, {"rect", {0, 0, 336, 252}}},
          {{"id", 1}, {"rect", {304, 0, 336, 252}}},
          {{"id", 4}, {"rect", {0, 0, 640, 480}}, {"show", "buffer:orientation"}}}}};
    const fs::path config = test::writeWallConfig(dir, test::freePorts(), tiles);
    const fs::path session = fs::path(NPR_SOURCE_DIR) / "tests/data/wall_buffer_session.json";
    Process master({test::masterBinary(), "--config", config.string(), "--session",
                    session.string(), "--start-delay", "3", "--stats-json",
                    (dir / "master-stats.json").string(), "--save", (dir / "final.npr").string()},
                   dir / "master.log");
    Process canvasTile({test::nodeBinary(), "--config", config.string(), "--tile", "0",
                        "--headless", "--last-frame", (dir / "tile0.png").string()},
                       dir / "node-0.log");
    Process bufferTile({test::nodeBinary(), "--config", config.string(), "--tile", "4",
                        "--headless", "--last-frame", (dir / "tile4.png").string()},
                       dir / "node-4.log");
    ASSERT_EQ(master.wait(120s), 0) << master.log();
    ASSERT_EQ(canvasTile.wait(20s), 0) << canvasTile.log();
    ASSERT_EQ(bufferTile.wait(20s), 0) << bufferTile.log();

    std::ifstream statsFile(dir / "master-stats.json");
    const nlohmann::json stats = nlohmann::json::parse(statsFile, nullptr, false);
    ASSERT_TRUE(stats.is_object()) << master.log();
    const nlohmann::json buffer = nodeStats(stats, 4), canvas = nodeStats(stats, 0);
    ASSERT_TRUE(buffer.is_object() && canvas.is_object()) << stats.dump(2);
    EXPECT_EQ(buffer["show"], "buffer:orientation");
    EXPECT_EQ(buffer["primitivesHeld"], 0) << "a tile given over to a buffer holds no primitives";
    EXPECT_GE(buffer["bufferImages"]["shown"].get<int>(), 2) << "the field, then the late dab";
    EXPECT_EQ(canvas["show"], "canvas") << "the palette's view is off at the end";
    EXPECT_GE(canvas["bufferImages"]["shown"].get<int>(), 1) << "the size view while it was on";
    EXPECT_GT(canvas["primitivesHeld"].get<int>(), 0);
    // Sent when the pictures change, not every frame (about 110 frames ran).
    EXPECT_GE(stats["bufferImagesSent"].get<int>(), 3);
    EXPECT_LT(stats["bufferImagesSent"].get<int>(), 40);

    // The buffer tile is the master's own picture of the final orientation buffer (the late
    // radial dab included); the canvas tile is the master's render of the canvas there.
    Process view({test::masterBinary(), "--document", (dir / "final.npr").string(), "--render",
                  (dir / "orientation.png").string(), "--size", "640x480", "--show-buffer",
                  "orientation"},
                 dir / "view.log");
    ASSERT_EQ(view.wait(60s), 0) << view.log();
    Process render({test::masterBinary(), "--document", (dir / "final.npr").string(), "--render",
                    (dir / "canvas.png").string(), "--size", "640x480"},
                   dir / "render.log");
    ASSERT_EQ(render.wait(60s), 0) << render.log();
    const Image tile4 = readImage(dir / "tile4.png"),
                orientation = readImage(dir / "orientation.png");
    const Image tile0 = readImage(dir / "tile0.png"), whole = readImage(dir / "canvas.png");
    ASSERT_EQ(tile4.width, 640);
    ASSERT_EQ(tile0.width, 336);
    EXPECT_GT(psnr(tile4, orientation), 35.0) << bufferTile.log();
    EXPECT_GT(psnr(tile0, whole), 35.0) << canvasTile.log();
    EXPECT_LT(psnr(tile0, orientation), 20.0) << "the canvas tile does not show the buffer";
}

} // namespace
} // namespace npr
