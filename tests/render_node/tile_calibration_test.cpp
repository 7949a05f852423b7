// A render node's calibration: from the config's MPCDI file or its layout; a file that goes
// bad while the wall runs is refused and the calibration shown stays.
#include "calibration/mpcdi.h"
#include "calibration/zip_archive.h"
#include "core/error.h"
#include "test_util.h"
#include "tile_calibration.h"
#include "wall/wall_config.h"

#include <cmath>
#include <fstream>
#include <thread>

namespace npr {
namespace {

void writeConfig(const std::filesystem::path& file, const std::string& calibration) {
    std::ofstream(file)
        << R"({"format": "npr-config", "version": 1, "canvas": {"width": 2800, "height": 2100}, "wall": {)"
        << calibration << R"("tiles": [
      {"id": 0, "region": "proj_r0c0", "rect": [0, 0, 1600, 1200], "output": {"width": 1600, "height": 1200}},
      {"id": 1, "region": "proj_r0c1", "rect": [1200, 0, 1600, 1200], "output": {"width": 1600, "height": 1200}},
      {"id": 2, "region": "proj_r1c0", "rect": [0, 900, 1600, 1200], "output": {"width": 1600, "height": 1200}},
      {"id": 3, "region": "proj_r1c1", "rect": [1200, 900, 1600, 1200], "output": {"width": 1600, "height": 1200}}]}})";
}

TEST(TileCalibration, NoSectionNoPassLayoutOtherwise) {
    const test::TempDir scratch; // removed when the test ends, also after a failure
    const std::filesystem::path& dir = scratch.path();
    writeConfig(dir / "plain.json", "");
    const WallConfig plain = loadWallConfig(dir / "plain.json");
    EXPECT_FALSE(TileCalibrationSource(plain, 0).initial()); // tiles stay bit-exact crops
    writeConfig(dir / "layout.json", R"("calibration": {"blend": {"blackLevel": 0.001}},)");
    const WallConfig layout = loadWallConfig(dir / "layout.json");
    const auto pass = TileCalibrationSource(layout, 1).initial();
    ASSERT_TRUE(pass);
    EXPECT_EQ(pass->warp, PassCalibration::Warp::Identity);
    EXPECT_EQ(pass->alphaWidth, 1600);
    EXPECT_FALSE(pass->beta.empty());
    EXPECT_NEAR(pass->alpha[100 * 1600 + 5], 0.0, 0.01); // tile 1's left edge fades in
}

TEST(TileCalibration, ABadFileKeepsTheCalibrationShown) {
    const test::TempDir scratch; // removed when the test ends, also after a failure
    const std::filesystem::path& dir = scratch.path();
    const auto file = dir / "wall.mpcdi";
    std::filesystem::copy_file(test::sourceDir() /
                                   "tests/data/fixtures/calibration/synthetic_2x2_tabletop.mpcdi",
                               file, std::filesystem::copy_options::overwrite_existing);
    writeConfig(dir / "wall.json", R"("calibration": {"mpcdi": "wall.mpcdi"},)");
    const WallConfig wall = loadWallConfig(dir / "wall.json");
    TileCalibrationSource source(wall, 2);
    const auto first = source.initial();
    ASSERT_TRUE(first);
    EXPECT_EQ(source.source(), file.string());
    EXPECT_EQ(first->alphaWidth, 160);
    EXPECT_FALSE(source.poll()); // unchanged

    // The file is overwritten with something that is not MPCDI: refused, nothing new.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ofstream(file, std::ios::trunc) << "not a zip";
    std::filesystem::last_write_time(file, std::filesystem::last_write_time(file) +
                                               std::chrono::seconds(1));
    EXPECT_FALSE(source.poll());
    // A good file again (our own export, 16-bit maps): taken.
    const calib::MpcdiDocument doc = calib::readMpcdi(
        test::sourceDir() / "tests/data/fixtures/calibration/synthetic_2x2_tabletop.mpcdi");
    calib::MpcdiDocument changed = doc;
    for (auto& fs : changed.filesets)
        fs.alpha->bitDepth = 16;
    calib::writeMpcdi(file, changed);
    std::filesystem::last_write_time(file, std::filesystem::last_write_time(file) +
                                               std::chrono::seconds(2));
    const auto again = source.poll();
    ASSERT_TRUE(again && again->pass);
    EXPECT_EQ(again->pass->alphaWidth, 160);
    EXPECT_EQ(again->tile.x, 0);
    EXPECT_EQ(again->tile.y, 900);

    // The config changes (an import): the node takes its new calibration and rectangle.
    writeConfig(dir / "wall.json", R"("calibration": {"blend": {}},)");
    std::filesystem::last_write_time(dir / "wall.json",
                                     std::filesystem::last_write_time(dir / "wall.json") +
                                         std::chrono::seconds(3));
    const auto layout = source.poll();
    ASSERT_TRUE(layout && layout->pass);
    EXPECT_EQ(layout->pass->alphaWidth, 1600);
    EXPECT_EQ(source.source(), "layout");

    // A node that starts with a broken file shows the layout's blend rather than nothing.
    std::ofstream(file, std::ios::trunc) << "broken";
    TileCalibrationSource late(wall, 2);
    const auto fallback = late.initial();
    ASSERT_TRUE(fallback);
    EXPECT_EQ(late.source(), "layout");
    EXPECT_EQ(fallback->alphaWidth, 1600);
}

TEST(TileCalibration, ConfigProblemsAreReportedTogether) {
    const test::TempDir scratch; // removed when the test ends, also after a failure
    const std::filesystem::path& dir = scratch.path();
    writeConfig(
        dir / "bad.json",
        R"("calibration": {"blend": {"a": 3, "gamma": "x", "blackLevel": -1}, "mpcdi": 5, "lenient": "yes",
                                       "touch": {"sensorToCanvas": [1, 2]}},)");
    try {
        loadWallConfig(dir / "bad.json");
        FAIL() << "a bad calibration section was accepted";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad.json: 6 problem"), std::string::npos) << m;
        EXPECT_NE(m.find("wall.calibration.blend.a must be a number in 0.01..0.99"),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("wall.calibration.mpcdi must be a path"), std::string::npos) << m;
        EXPECT_NE(m.find("sensorToCanvas must be 9 numbers"), std::string::npos) << m;
    }
}

// A mouse in a tile's window lands on the canvas where that pixel shows it: plain tiles by
// their rectangle, calibrated ones back through their warp (homography or lookup map).
TEST(TileCalibration, FramebufferPointsMapBackToTheCanvas) {
    TileConfig tile;
    tile.x = 100, tile.y = 50, tile.width = 400, tile.height = 300;
    auto p = framebufferToCanvas(nullptr, tile, 0.5, 0.25);
    ASSERT_TRUE(p);
    EXPECT_FLOAT_EQ((*p)[0], 300);
    EXPECT_FLOAT_EQ((*p)[1], 125);
    PassCalibration h;
    h.warp = PassCalibration::Warp::Homography;
    h.homography = {0.5f, 0, 0.25f, 0, 0.5f, 0, 0, 0, 1}; // the projector shows the region shrunk
    p = framebufferToCanvas(&h, tile, 1.0, 1.0);
    ASSERT_TRUE(p);
    EXPECT_FLOAT_EQ((*p)[0], 100 + 0.75f * 400);
    EXPECT_FLOAT_EQ((*p)[1], 50 + 0.5f * 300);
    PassCalibration m;
    m.warp = PassCalibration::Warp::Map;
    m.mapWidth = 2, m.mapHeight = 1;
    m.map = {0.1f, 0.2f, std::nanf(""), std::nanf("")}; // the right half is dark
    p = framebufferToCanvas(&m, tile, 0.2, 0.5);
    ASSERT_TRUE(p);
    EXPECT_FLOAT_EQ((*p)[0], 100 + 0.1f * 400);
    EXPECT_FLOAT_EQ((*p)[1], 50 + 0.2f * 300);
    EXPECT_FALSE(framebufferToCanvas(&m, tile, 0.8, 0.5)); // no canvas there
}

} // namespace
} // namespace npr
