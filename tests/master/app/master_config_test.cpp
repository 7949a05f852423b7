// The master's one config: every section typed from one read, every problem in one list.
#include "app/master_config.h"
#include "core/error.h"
#include "test_util.h"

#include <fstream>

namespace npr {
namespace {

std::filesystem::path write(const test::TempDir& dir, const std::string& name,
                            const std::string& text) {
    const auto file = dir / name;
    std::ofstream(file, std::ios::trunc) << text;
    return file;
}

TEST(MasterConfig, EverySectionFromOneFile) {
    test::TempDir dir;
    const auto file = write(dir, "wall.json", R"({
      "format": "npr-config", "version": 1,
      "canvas": {"width": 800, "height": 600, "bufferScale": 0.5},
      "window": {"title": "table", "width": 640, "height": 480},
      "undo": {"levels": 10},
      "wall": {"rate": 25, "swapSync": "software",
               "tiles": [{"id": 0, "rect": [0, 0, 400, 600]}, {"id": 1, "rect": [400, 0, 400, 600]}]},
      "input": {"windows": false, "sources": [{"type": "tuio", "port": 3334, "user": 2}]},
      "interface": {"palettes": [{"at": [200, 500]}, {"at": [600, 100], "angle": 180}]}
    })");
    const MasterConfig c = loadMasterConfig(file);
    EXPECT_EQ(c.file, file);
    EXPECT_EQ(c.desktop.canvas.width, 800);
    EXPECT_EQ(c.desktop.canvas.bufferScale, 0.5f);
    EXPECT_EQ(c.desktop.window.title, "table");
    EXPECT_EQ(c.desktop.undoOptions.levels, 10);
    EXPECT_EQ(c.wall.canvasWidth, 800);
    ASSERT_EQ(c.wall.tiles.size(), 2u);
    EXPECT_EQ(c.wall.tiles[1].x, 400);
    EXPECT_EQ(c.wall.swapSync, SwapSyncMode::Software);
    EXPECT_EQ(c.wall.rate, 25);
    EXPECT_FALSE(c.input.windows);
    ASSERT_EQ(c.input.sources.size(), 1u);
    EXPECT_EQ(c.input.sources[0].port, 3334);
    EXPECT_EQ(c.input.sources[0].user, 2);
    EXPECT_EQ(c.interface.palettes.size(), 2u);
    EXPECT_EQ(c.desktop.interface.palettes.size(), 2u);
}

TEST(MasterConfig, AWallWithoutAnInterfaceSectionHasNoPalettesButTheDesktopHasOne) {
    test::TempDir dir;
    const MasterConfig c =
        loadMasterConfig(write(dir, "plain.json", R"({"format": "npr-config", "version": 1,
      "canvas": {"width": 400, "height": 300}, "wall": {"tiles": [{"rect": [0, 0, 400, 300]}]}})"));
    EXPECT_TRUE(c.interface.palettes.empty());
    EXPECT_EQ(c.desktop.interface.palettes.size(), 1u);
    EXPECT_EQ(c.wall.swapSync, SwapSyncMode::Auto);
}

TEST(MasterConfig, TextureDirIsResolvedBesideTheConfigAndMustBeAFolder) {
    test::TempDir dir;
    const MasterConfig c = loadMasterConfig(write(dir, "dir.json", R"({"format": "npr-config",
      "version": 1, "canvas": {"width": 400, "height": 300}, "textureDir": "pictures"})"));
    EXPECT_EQ(c.desktop.textureDir, dir.path() / "pictures") << "made when the master starts";
    write(dir, "afile", "x");
    const auto bad = write(dir, "bad-dir.json", R"({"format": "npr-config", "version": 1,
      "canvas": {"width": 400, "height": 300}, "textureDir": "afile", "window": {"vsync": 3}})");
    try {
        loadMasterConfig(bad);
        FAIL() << "a file as textureDir loaded";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("textureDir: " + (dir.path() / "afile").string() + " is not a folder"),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("2 problem(s)"), std::string::npos) << "listed with the others";
    }
}

TEST(MasterConfig, ProblemsOfEverySectionInOneList) {
    test::TempDir dir;
    const auto file =
        write(dir, "bad.json", R"({"format": "npr-config", "version": 1, "sourceImag": "x.png",
      "window": {"vsync": "yes"},
      "wall": {"rate": 0, "tiles": [{"rect": [0, 0, 10, 10], "hots": "a"}]},
      "input": {"sources": [{"type": "hid"}]}})");
    try {
        loadMasterConfig(file);
        FAIL() << "a bad config loaded";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(file.string() + ": 5 problem(s)", 0), 0u) << what;
        size_t at = 0;
        for (const char* needle :
             {"sourceImag is not a setting", "window.vsync must be true or false",
              "wall.rate must be", "wall.tiles[0].hots is not a setting",
              "input.sources[0].device must be"}) {
            const size_t found = what.find(needle, at);
            EXPECT_NE(found, std::string::npos) << needle << " (in order) in " << what;
            if (found != std::string::npos)
                at = found;
        }
    }
}

} // namespace
} // namespace npr
