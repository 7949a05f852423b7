// Textures by content on a wall of real processes: the render nodes hold no file of the
// master's. A node that joins late, in a working folder of its own with an empty cache, asks
// for the textures the snapshot lists and draws a texture captured from the paint (which only
// ever existed in the master's memory) and a picture the master read from its own folder.
#include "image/image_io.h"
#include "image/texture.h"
#include "wall/wall_harness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

namespace npr {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test::nodeStats;
using test::Process;
using test::psnr;

std::set<std::string> texFiles(const fs::path& dir) {
    std::set<std::string> names;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".tex")
                names.insert(e.path().filename().string());
    return names;
}

Texture readTex(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    Texture t;
    std::string error;
    EXPECT_TRUE(decodeTexture(bytes, t, error)) << file << ": " << error;
    return t;
}

TEST(Wall, ALateNodeInItsOwnFolderDrawsACapturedTextureItNeverHad) {
    const fs::path dir = test::testDir("texture_wall");
    const fs::path config = test::writeWallConfig(dir, test::freePorts());
    const fs::path session = fs::path(NPR_SOURCE_DIR) / "tests/data/wall_texture_session.json";
    const fs::path early = dir / "early", late = dir / "late";
    fs::create_directories(early), fs::create_directories(late);
    Process master({test::masterBinary(), "--config", config.string(), "--session",
                    session.string(), "--start-delay", "3", "--hash-log",
                    (dir / "master.hash").string(), "--stats-json",
                    (dir / "master-stats.json").string(), "--save", (dir / "final.npr").string()},
                   dir / "master.log");
    // Tile 0 from the start: the capture reaches it while the wall runs.
    Process tile0({test::nodeBinary(), "--config", config.string(), "--tile", "0", "--headless",
                   "--last-frame", (early / "last.png").string()},
                  dir / "node-0.log", {}, early);
    // The whole canvas, after the capture; its first texture message is damaged on arrival.
    ASSERT_TRUE(
        test::eventually([&] { return test::readHashLog(dir / "master.hash").size() > 70; }, 90s))
        << master.log();
    Process canvas({test::nodeBinary(), "--config", config.string(), "--tile", "canvas",
                    "--headless", "--last-frame", (late / "last.png").string()},
                   dir / "node-canvas.log", {"NPR_NODE_TEST_HOOKS=corrupt-textures=1"}, late);
    ASSERT_EQ(master.wait(120s), 0) << master.log();
    ASSERT_EQ(tile0.wait(20s), 0) << tile0.log();
    ASSERT_EQ(canvas.wait(20s), 0) << canvas.log();

    // The late node's cache holds exactly the canvas's user textures, the bytes the master
    // saved in its document.
    const std::set<std::string> saved = texFiles(dir / "final.npr/textures");
    ASSERT_EQ(saved.size(), 2u) << "the added picture and the capture";
    EXPECT_EQ(texFiles(late / "texture-cache"), saved) << canvas.log();
    EXPECT_EQ(texFiles(early / "texture-cache"), saved) << tile0.log();
    for (const std::string& name : saved) {
        const Texture want = readTex(dir / "final.npr/textures" / name);
        const Texture got = readTex(late / "texture-cache" / name);
        EXPECT_EQ(got.hash, want.hash);
        EXPECT_EQ(got.pixels, want.pixels) << name;
    }
    std::ifstream statsFile(dir / "master-stats.json");
    const nlohmann::json stats = nlohmann::json::parse(statsFile, nullptr, false);
    ASSERT_TRUE(stats.is_object()) << master.log();
    const nlohmann::json lateStats = nodeStats(stats, 1023), earlyStats = nodeStats(stats, 0);
    ASSERT_TRUE(lateStats.is_object() && earlyStats.is_object()) << stats.dump(2);
    EXPECT_EQ(lateStats["textures"]["fromDisk"], 0) << "it had nothing on disk";
    EXPECT_EQ(lateStats["textures"]["missing"], 0);
    EXPECT_GE(lateStats["textures"]["received"].get<int>(), 2);
    EXPECT_GE(lateStats["malformed"].get<int>(), 1) << "the damaged message was dropped";
    EXPECT_EQ(earlyStats["textures"]["missing"], 0);
    EXPECT_GE(stats["texturesSent"].get<int>(), 4);

    // Both nodes show the same last frame, tile 0 a crop of the whole canvas outside the
    // blended overlaps, and the whole canvas is the master's own render of its last frame: the
    // captured and the added textures drawn, not squares standing in for them.
    const Image whole = readImage(late / "last.png"), crop = readImage(early / "last.png");
    ASSERT_EQ(whole.width, 640);
    size_t differ = 0;
    for (int y = 0; y < 228; ++y)
        for (int x = 0; x < 304; ++x)
            for (int c = 0; c < 3; ++c)
                differ += crop.row(y)[size_t(x) * size_t(crop.channels) + size_t(c)] !=
                          whole.row(y)[size_t(x) * size_t(whole.channels) + size_t(c)];
    EXPECT_EQ(differ, 0u);
    Process render({test::masterBinary(), "--document", (dir / "final.npr").string(), "--render",
                    (dir / "master.png").string(), "--size", "640x480"},
                   dir / "render.log");
    ASSERT_EQ(render.wait(120s), 0) << render.log();
    const Image reference = readImage(dir / "master.png");
    EXPECT_GT(psnr(whole, reference, 0, 480), 40.0);
    EXPECT_GT(psnr(whole, reference, 320, 440), 40.0) << "the band painted in the added picture";
    EXPECT_GT(psnr(whole, reference, 40, 160), 40.0) << "the band painted in the capture";
}

} // namespace
} // namespace npr
