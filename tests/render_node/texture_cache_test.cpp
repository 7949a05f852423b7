// The node's texture cache on a real renderer (headless EGL): squares while a texture is on its
// way, the texture in its place when it comes, the disk on the next start, a damaged file
// removed and asked for again.
#include "image/builtin_textures.h"
#include "protocol/texture_messages.h"
#include "render/headless_egl.h"
#include "render/renderer.h"
#include "test_util.h"
#include "texture_cache.h"

#include <gtest/gtest.h>

#include <fstream>

namespace npr {
namespace {

Texture stripes(int period, const std::string& name) {
    Image im;
    im.width = im.height = 64;
    im.channels = 1;
    im.pixels.resize(64 * 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            im.pixels[size_t(y * 64 + x)] = (x / period) % 2 ? 1.0f : 0.0f;
    return makeTexture(im, TextureKind::Stroke, name);
}

struct CacheTest : ::testing::Test {
    HeadlessEgl context{8, 8};
    test::TempDir dir;
    Texture a = stripes(4, "a"), b = stripes(9, "b");
    const uint32_t first = kBuiltinStrokeCount;
    std::string scene = sceneWithTextures("{}", {{TextureKind::Stroke, first, "a", a.hash},
                                                 {TextureKind::Stroke, first + 1, "b", b.hash}});
};

TEST_F(CacheTest, SquaresUntilTheTexturesComeThenTheDiskOnTheNextStart) {
    const auto now = TextureCache::Clock::now();
    {
        Renderer renderer;
        TextureCache cache(dir / "cache", 0);
        EXPECT_TRUE(cache.need(scene, renderer));
        EXPECT_EQ(cache.missing(), 2u);
        ASSERT_EQ(renderer.strokeTextureCount(), int(first) + 2);
        EXPECT_EQ(renderer.texture(TextureKind::Stroke, int(first))->hash,
                  placeholderTexture(TextureKind::Stroke, "").hash);
        EXPECT_EQ(cache.due(now), (std::vector<uint64_t>{a.hash, b.hash}));
        EXPECT_TRUE(cache.due(now).empty()) << "asked again at once";
        EXPECT_TRUE(cache.arrived({first + 1, b}, renderer));
        EXPECT_EQ(cache.due(now + std::chrono::seconds(2)), std::vector<uint64_t>{a.hash});
        EXPECT_TRUE(cache.arrived({first, a}, renderer));
        EXPECT_EQ(cache.missing(), 0u);
        EXPECT_TRUE(cache.due(now + std::chrono::seconds(4)).empty());
        EXPECT_EQ(renderer.texture(TextureKind::Stroke, int(first))->pixels, a.pixels);
        EXPECT_EQ(renderer.texture(TextureKind::Stroke, int(first) + 1)->pixels, b.pixels);
        EXPECT_FALSE(cache.need(scene, renderer)) << "the renderer has them all";
    }
    Renderer renderer;
    TextureCache cache(dir / "cache", 0);
    EXPECT_TRUE(cache.need(scene, renderer));
    EXPECT_EQ(cache.missing(), 0u);
    EXPECT_EQ(cache.fromDisk(), 2u);
    EXPECT_EQ(renderer.texture(TextureKind::Stroke, int(first) + 1)->pixels, b.pixels);
}

TEST_F(CacheTest, ADamagedCacheFileIsRemovedAndAskedForAgain) {
    {
        Renderer renderer;
        TextureCache cache(dir / "cache", 0);
        cache.need(scene, renderer);
        cache.arrived({first, a}, renderer);
        cache.arrived({first + 1, b}, renderer);
    }
    char name[24];
    snprintf(name, sizeof name, "%016llx.tex", static_cast<unsigned long long>(a.hash));
    const auto file = dir / "cache" / name;
    ASSERT_TRUE(std::filesystem::exists(file));
    std::filesystem::resize_file(file, std::filesystem::file_size(file) - 3);
    Renderer renderer;
    TextureCache cache(dir / "cache", 0);
    cache.need(scene, renderer);
    EXPECT_EQ(cache.fromDisk(), 1u);
    EXPECT_EQ(cache.due(TextureCache::Clock::now()), std::vector<uint64_t>{a.hash});
    EXPECT_FALSE(std::filesystem::exists(file));
}

TEST_F(CacheTest, AnotherScenesTextureOrABuiltInsPlaceIsNotTaken) {
    Renderer renderer;
    TextureCache cache(dir / "cache", 0);
    cache.need(scene, renderer);
    const Texture c = stripes(3, "c");
    EXPECT_FALSE(cache.arrived({first, c}, renderer)) << "the scene puts a there";
    EXPECT_NE(renderer.texture(TextureKind::Stroke, int(first))->hash, c.hash);
    EXPECT_FALSE(cache.arrived({0, c}, renderer)) << "a built-in's place";
    EXPECT_EQ(renderer.texture(TextureKind::Stroke, 0)->name, "bristle-1");
    EXPECT_FALSE(cache.arrived({first + 5000, c}, renderer)) << "far past the end";
    EXPECT_EQ(renderer.strokeTextureCount(), int(first) + 2);
    // One added while the wall runs goes after the scene's.
    EXPECT_TRUE(cache.arrived({first + 2, c}, renderer));
    EXPECT_EQ(renderer.texture(TextureKind::Stroke, int(first) + 2)->hash, c.hash);
}

TEST(SceneTextures, TheListRoundTripsAndBadEntriesAreSkippedAndCounted) {
    const std::vector<TextureRef> refs = {{TextureKind::Stroke, 4, "a", 0x0123456789abcdefull},
                                          {TextureKind::Image, 2, "b", 42}};
    const std::string scene = sceneWithTextures(R"({"background": "x.png"})", refs);
    size_t skipped = 9;
    EXPECT_EQ(sceneTextures(scene, skipped), refs);
    EXPECT_EQ(skipped, 0u);
    EXPECT_NE(scene.find("x.png"), std::string::npos) << "the rest of the scene is kept";
    const std::string bad = R"({"textures": [{"kind": "stroke", "index": 4, "hash": "12"},
        {"kind": "paint", "index": 4, "hash": "0123456789abcdef"},
        {"kind": "image", "index": -1, "hash": "0123456789abcdef"},
        {"kind": "image", "index": 3, "hash": "0123456789abcdeg"}, 7,
        {"kind": "image", "index": 3, "hash": "0123456789abcdef"}]})";
    const auto some = sceneTextures(bad, skipped);
    EXPECT_EQ(skipped, 5u);
    ASSERT_EQ(some.size(), 1u);
    EXPECT_EQ(some[0].index, 3u);
    EXPECT_TRUE(sceneTextures("not json", skipped).empty());
}

} // namespace
} // namespace npr
