// The watched textureDir: pictures at the top as strokes, in images/ as image primitives, a new
// file read once it has settled, a bad one named and left out, a changed one read again.
#include "canvas/texture_folder.h"
#include "image/image_io.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <fstream>

namespace npr {
namespace {

using namespace std::chrono_literals;

void writePicture(const std::filesystem::path& file, int period) {
    Image im;
    im.width = im.height = 24;
    im.channels = 1;
    for (int i = 0; i < 24 * 24; ++i)
        im.pixels.push_back((i % 24) / period % 2 ? 1.0f : 0.0f);
    writeImage(file, im);
}

TEST(TextureFolder, PicturesJoinAsTheirKindOnceSettledAndABadOneIsLeftOut) {
    test::TempDir dir;
    const auto folder = dir / "textures";
    std::filesystem::create_directories(folder / "images");
    writePicture(folder / "wave.png", 3);
    writePicture(folder / "images" / "tile.png", 5);
    std::ofstream(folder / "README.txt") << "drop pictures here\n";
    TextureLibrary library;
    const size_t strokes = library.list(TextureKind::Stroke).size();
    const size_t images = library.list(TextureKind::Image).size();
    TextureFolder watch(folder, 0ms);
    EXPECT_EQ(watch.loadAll(library), 2);
    ASSERT_EQ(library.list(TextureKind::Stroke).size(), strokes + 1);
    EXPECT_EQ(library.list(TextureKind::Stroke).back().name, "wave");
    ASSERT_EQ(library.list(TextureKind::Image).size(), images + 1);
    EXPECT_EQ(library.list(TextureKind::Image).back().name, "tile");
    EXPECT_EQ(watch.poll(library), 0) << "nothing new";

    // A new picture is read on the look after the one that first saw it.
    writePicture(folder / "ripple.png", 2);
    std::ofstream(folder / "broken.png") << "not a picture";
    const uint64_t version = library.version();
    EXPECT_EQ(watch.poll(library), 0) << "seen once: it may still be copying";
    EXPECT_EQ(library.version(), version);
    EXPECT_EQ(watch.poll(library), 1);
    EXPECT_EQ(library.names(TextureKind::Stroke).back(), "ripple");
    EXPECT_EQ(watch.poll(library), 0) << "the broken one is not read again until it changes";
    EXPECT_EQ(library.list(TextureKind::Stroke).size(), strokes + 2);

    // A picture written again with other bytes is a new texture; the old one stays.
    writePicture(folder / "wave.png", 7);
    std::filesystem::last_write_time(folder / "wave.png",
                                     std::filesystem::file_time_type::clock::now() + 5s);
    watch.poll(library);
    EXPECT_EQ(watch.poll(library), 1);
    EXPECT_EQ(library.list(TextureKind::Stroke).size(), strokes + 3);
    EXPECT_EQ(library.names(TextureKind::Stroke).back(), "wave 2");
}

TEST(TextureFolder, AMissingFolderIsMadeAndNoneGivesNoWatcher) {
    test::TempDir dir;
    TextureLibrary library;
    EXPECT_EQ(watchTextureDir({}, library), nullptr);
    const auto watch = watchTextureDir(dir / "new", library);
    ASSERT_NE(watch, nullptr);
    EXPECT_TRUE(std::filesystem::is_directory(dir / "new" / "images"));
    EXPECT_TRUE(isPictureFile("a.PNG"));
    EXPECT_TRUE(isPictureFile("b.exr"));
    EXPECT_FALSE(isPictureFile("c.txt"));
    EXPECT_FALSE(isPictureFile("png"));
}

} // namespace
} // namespace npr
