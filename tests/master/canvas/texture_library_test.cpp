// The canvas's textures: built-in ones first, artists' ones by content, captures equal to the
// paint they were cut from, documents that carry their textures to another machine.
#include "canvas/document.h"
#include "canvas/texture_library.h"
#include "core/error.h"
#include "core/hash.h"
#include "test_util.h"
#include "tools/contact_tools.h"
#include "tools/dab.h"

#include <fstream>

namespace npr {
namespace {

Image checker(int side) {
    Image im;
    im.width = im.height = side, im.channels = 1;
    im.pixels.resize(size_t(side) * size_t(side));
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
            im.row(y)[x] = ((x / 8 + y / 8) % 2) ? 1.0f : 0.0f;
    return im;
}

TEST(TextureLibrary, BuiltinsFirstThenByContent) {
    TextureLibrary lib;
    EXPECT_EQ(lib.list(TextureKind::Stroke).size(), 4u);
    EXPECT_EQ(lib.list(TextureKind::Image).size(), 2u);
    EXPECT_EQ(lib.names(TextureKind::Image)[1], "teapot");
    const uint64_t v = lib.version();
    const int a = lib.add(makeTexture(checker(64), TextureKind::Stroke, "checks"));
    EXPECT_EQ(a, 4);
    EXPECT_GT(lib.version(), v);
    // The same bytes under another name: the same texture.
    EXPECT_EQ(lib.add(makeTexture(checker(64), TextureKind::Stroke, "again")), a);
    // Other bytes under the same name: a new texture with the name made unique.
    const int b = lib.add(makeTexture(checker(32), TextureKind::Stroke, "checks"));
    EXPECT_EQ(b, 5);
    EXPECT_EQ(lib.list(TextureKind::Stroke)[5].name, "checks 2");
}

TEST(TextureLibrary, CaptureEqualsThePaintItWasCutFromResampledTheSameWay) {
    auto canvas = test::smallCanvas(400, 300, 0.5f);
    ToolSettings t;
    t.tool = ToolKind::Colour;
    t.colour = {0, 0, 1};
    t.radius = 30;
    t.strength = 1;
    t.falloff = 0;
    applyDab(canvas->activeStack(), t, {{200, 150}, {0, 0}, {0, 0}}, canvas->stencils());
    const Texture captured = captureTexture(canvas->activeStack(), 150, 100, 250, 200, "cut");
    ASSERT_EQ(captured.pixels.size(), size_t(256 * 256));
    const Image cut = captureLuminance(canvas->activeStack(), 250, 200, 150, 100); // any corners
    EXPECT_EQ(cut.width, 50); // 100 canvas pixels at half resolution
    const Texture expected = makeTexture(cut, TextureKind::Stroke, "cut");
    EXPECT_EQ(captured.pixels, expected.pixels);
    // White paper covers, the blue dab in the middle less: luminance is the coverage.
    EXPECT_GT(captured.pixels[0], 250);
    EXPECT_LT(captured.pixels[128 * 256 + 128], 100);
    EXPECT_TRUE(captureTexture(canvas->activeStack(), 10, 10, 10, 50, "none").pixels.empty());
}

TEST(TextureLibrary, CapturedTextureServesTheLineToolAndTravelsInDocuments) {
    test::TempDir dir;
    auto canvas = test::smallCanvas(400, 300, 0.5f);
    ContactTools contacts(*canvas);
    ToolSettings& t = canvas->parameters().users[0];
    t.tool = ToolKind::Colour;
    t.colour = {1, 0, 1};
    t.radius = 25;
    t.strength = 1;
    contacts.down(1, {120, 120}); // a dark mark to cut out
    contacts.move(1, {180, 140});
    contacts.up(1);
    canvas->step();
    t.tool = ToolKind::Capture;
    contacts.down(2, {100, 100});
    contacts.move(2, {200, 160});
    contacts.up(2);
    ASSERT_EQ(canvas->textures().list(TextureKind::Stroke).size(), 5u);
    EXPECT_EQ(canvas->textures().list(TextureKind::Stroke)[4].name, "capture-1");
    EXPECT_EQ(t.createTexture, 4) << "the new texture is the user's at once";
    t.tool = ToolKind::Line;
    contacts.down(3, {20, 250});
    contacts.move(3, {380, 250});
    contacts.up(3);
    canvas->step();
    ASSERT_EQ(canvas->activeLayer().lines.size(), 1u);
    EXPECT_EQ(canvas->activeLayer().lines.lines()[0].texture, 4);
    // A tap is no capture.
    t.tool = ToolKind::Capture;
    contacts.down(4, {50, 50});
    contacts.up(4);
    EXPECT_EQ(canvas->textures().list(TextureKind::Stroke).size(), 5u);
    // The document carries the texture: opened elsewhere, the same canvas.
    saveDocument(*canvas, dir / "doc");
    EXPECT_TRUE(std::filesystem::exists(
        dir / "doc/textures" /
        (hexDigest(canvas->textures().list(TextureKind::Stroke)[4].hash) + ".tex")));
    auto back = loadDocument(dir / "doc");
    ASSERT_EQ(back->textures().list(TextureKind::Stroke).size(), 5u);
    EXPECT_EQ(back->textures().list(TextureKind::Stroke)[4].pixels,
              canvas->textures().list(TextureKind::Stroke)[4].pixels);
    EXPECT_EQ(back->stateHash(), canvas->stateHash());
}

TEST(TextureLibrary, DroppedPicturesJoinAndBadOnesAreLeftOut) {
    // The desktop window's drop callback hands its paths to this.
    test::TempDir dir;
    writeImage(dir / "brush.png", checker(48));
    { std::ofstream(dir / "notes.txt") << "not a picture"; }
    TextureLibrary lib;
    uint16_t texture = 0;
    EXPECT_EQ(addDroppedTextures(lib, {dir / "notes.txt", dir / "brush.png"}, texture), 1);
    EXPECT_EQ(texture, 4) << "the dropped picture is the user's texture";
    ASSERT_EQ(lib.list(TextureKind::Stroke).size(), 5u);
    EXPECT_EQ(lib.list(TextureKind::Stroke)[4].name, "brush");
    EXPECT_EQ(addDroppedTextures(lib, {dir / "missing.png"}, texture), 0);
    EXPECT_EQ(texture, 4);
    EXPECT_EQ(lib.list(TextureKind::Stroke).size(), 5u);
}

TEST(TextureLibrary, DocumentWithADamagedTextureNamesIt) {
    test::TempDir dir;
    auto canvas = test::smallCanvas(400, 300, 0.5f);
    const int i = canvas->textures().add(makeTexture(checker(64), TextureKind::Stroke, "checks"));
    saveDocument(*canvas, dir / "doc");
    const auto file =
        dir / "doc/textures" /
        (hexDigest(canvas->textures().list(TextureKind::Stroke)[size_t(i)].hash) + ".tex");
    std::vector<char> bytes(std::filesystem::file_size(file));
    std::ifstream(file, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
    bytes[bytes.size() / 2] ^= 0x40;
    std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    try {
        loadDocument(dir / "doc");
        FAIL() << "a damaged texture loaded";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(".tex"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace npr
