// GL tests: the renderer on a headless EGL context (llvmpipe without a GPU).
#include "render/gpu_layer.h"
#include "render/headless_egl.h"
#include "render/render_test_util.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

namespace npr {
namespace {

using test::primitive;
constexpr auto make = [](PrimitiveKind kind, float x, float y, float size, uint32_t rgba,
                         float shape = 1.0f,
                         uint32_t id = 1) { return primitive(kind, x, y, size, rgba, shape, id); };

glm::vec4 pixel(const Image& image, int x, int y) {
    const float* p = image.row(y) + size_t(x) * 4;
    return {p[0], p[1], p[2], p[3]};
}

struct RendererTest : ::testing::Test {
    static constexpr int W = 200, H = 150;
    HeadlessEgl context{W, H};
    Renderer renderer;
    const RenderView whole{0, 0, 400, 300}; // canvas 400x300 into 200x150: half scale
    Image draw(std::span<const RenderLayer> layers, const RenderView& view) {
        renderer.draw(layers, view, W, H, {1, 1, 1});
        return renderer.readPixels(W, H);
    }
};

TEST_F(RendererTest, DotLandsWhereTheViewPutsIt) {
    const Primitive dot = make(PrimitiveKind::Dot, 100, 60, 40, packRgba(1, 0, 0, 1));
    const RenderLayer layer{std::span(&dot, 1), true, 1.0f};
    const Image image = draw(std::span(&layer, 1), whole);
    const glm::vec4 centre = pixel(image, 50, 30); // canvas (100, 60) at half scale
    EXPECT_NEAR(centre.r, 1.0f, 0.01f);
    EXPECT_NEAR(centre.g, 0.0f, 0.01f);
    EXPECT_NEAR(pixel(image, 50, 45).g, 1.0f,
                0.01f); // 30 canvas px below: outside the dot's radius of 20
    EXPECT_NEAR(pixel(image, 150, 100).g, 1.0f, 0.01f);
}

TEST_F(RendererTest, HiddenLayersAreSkippedAndOpacityDims) {
    const Primitive dot = make(PrimitiveKind::Dot, 200, 150, 100, packRgba(0, 0, 1, 1));
    RenderLayer layer{std::span(&dot, 1), false, 1.0f};
    EXPECT_NEAR(pixel(draw(std::span(&layer, 1), whole), 100, 75).r, 1.0f, 0.01f);
    layer.visible = true;
    layer.opacity = 0.5f;
    const glm::vec4 half = pixel(draw(std::span(&layer, 1), whole), 100, 75);
    EXPECT_NEAR(half.r, 0.5f, 0.02f); // blue at half opacity over white
    EXPECT_NEAR(half.b, 1.0f, 0.02f);
}

TEST_F(RendererTest, LayersDrawBottomToTop) {
    const Primitive below =
        make(PrimitiveKind::Mosaic, 200, 150, 120, packRgba(0, 1, 0, 1), 0.0f, 1);
    const Primitive above =
        make(PrimitiveKind::Mosaic, 200, 150, 120, packRgba(1, 0, 0, 1), 0.0f, 2);
    const RenderLayer layers[] = {{std::span(&below, 1), true, 1.0f},
                                  {std::span(&above, 1), true, 1.0f}};
    const glm::vec4 c = pixel(draw(layers, whole), 100, 75);
    EXPECT_GT(c.r, 0.9f);
    EXPECT_LT(c.g, 0.1f);
}

TEST_F(RendererTest, ATileViewShowsOnlyItsRectangle) {
    // The right half of the canvas drawn into the whole target: the dot at x = 300 appears at
    // the target's centre column.
    const Primitive dot = make(PrimitiveKind::Dot, 300, 150, 40, packRgba(0, 0, 0, 1));
    const RenderLayer layer{std::span(&dot, 1), true, 1.0f};
    const Image image = draw(std::span(&layer, 1), RenderView{200, 0, 200, 300});
    EXPECT_LT(pixel(image, 100, 75).r, 0.05f);
    EXPECT_NEAR(pixel(image, 20, 75).r, 1.0f, 0.01f);
}

TEST_F(RendererTest, StrokesFollowTheirAngle) {
    // A long thin stroke along y (angle pi/2) covers pixels above and below its centre, not
    // left and right.
    Primitive stroke = make(PrimitiveKind::Stroke, 200, 150, 200, packRgba(0, 0, 0, 1), 1.0f);
    stroke.angle = 3.14159265f / 2;
    const RenderLayer layer{std::span(&stroke, 1), true, 1.0f};
    const Image image = draw(std::span(&layer, 1), whole);
    auto dark = [&](int x, int y) { return pixel(image, x, y).r < 0.8f; };
    EXPECT_TRUE(dark(100, 75 - 25) || dark(101, 75 - 25) || dark(99, 75 - 25));
    EXPECT_FALSE(dark(100 + 25, 75));
    EXPECT_FALSE(dark(100 - 25, 75));
}

TEST_F(RendererTest, UserTexturesAreRegisteredByName) {
    Image solid;
    solid.width = solid.height = 8;
    solid.channels = 1;
    solid.pixels.assign(64, 1.0f);
    const int index = renderer.addStrokeTexture("solid", solid);
    EXPECT_EQ(renderer.strokeTexture("solid"), index);
    EXPECT_EQ(renderer.strokeTexture("nope"), -1);
    Primitive stroke = make(PrimitiveKind::Stroke, 200, 150, 160, packRgba(0, 0, 0, 1), 0.0f);
    stroke.texture = uint16_t(index);
    const RenderLayer layer{std::span(&stroke, 1), true, 1.0f};
    // A solid texture fills its whole quad: the corners of the 160x160 quad are black too.
    const Image image = draw(std::span(&layer, 1), whole);
    EXPECT_LT(pixel(image, 100 - 35, 75 - 35).r, 0.05f);
}

} // namespace
} // namespace npr

namespace npr {
namespace {

TEST_F(RendererTest, IncrementalLayerMatchesAFreshUpload) {
    // Build a layer by changes (create, update, remove) and compare its picture with the same
    // records uploaded whole.
    std::vector<Primitive> records;
    for (uint32_t i = 0; i < 300; ++i)
        records.push_back(make(PrimitiveKind(i % 3), 10.0f + float(i % 20) * 19.0f,
                               10.0f + float(i / 20) * 19.0f, 24,
                               packRgba(float(i % 7) / 7.0f, 0.5f, 0.2f, 1), 0.5f, i + 1));
    GpuLayer incremental;
    incremental.reset(std::span(records).first(270));
    incremental.flush();
    for (size_t i = 270; i < records.size(); ++i)
        incremental.create(records[i]);
    for (size_t i = 0; i < records.size(); i += 20) {
        records[i].rgba = packRgba(0, 0, 1, 1);
        records[i].x += 3;
        incremental.update(records[i]);
    }
    std::vector<Primitive> kept;
    for (size_t i = 0; i < records.size(); ++i) {
        if (i % 25 == 3)
            incremental.remove(records[i].id);
        else
            kept.push_back(records[i]);
    }
    incremental.flush();
    EXPECT_EQ(incremental.size(), kept.size());
    // The appended records and the scattered changes, not the layer.
    EXPECT_LT(incremental.uploadedBytes(), records.size() * sizeof(Primitive) / 3);

    const GpuLayerRef ref{&incremental, true, 1.0f};
    renderer.draw(std::span(&ref, 1), whole, W, H, {1, 1, 1});
    const Image a = renderer.readPixels(W, H);
    const RenderLayer fresh{kept, true, 1.0f};
    const Image b = draw(std::span(&fresh, 1), whole);
    EXPECT_EQ(compareImages(a, b, 0.0f).pixelsOver, 0u);
}

} // namespace
} // namespace npr

namespace npr {
namespace {

TEST_F(RendererTest, BackgroundImageShowsWhereNoPrimitiveIs) {
    Image green;
    green.width = green.height = 16;
    green.channels = 3;
    green.pixels.assign(16 * 16 * 3, 0.0f);
    for (size_t i = 0; i < 256; ++i)
        green.pixels[i * 3 + 1] = 1.0f;
    renderer.setBackgroundImage(green, 400, 300);
    const Primitive dot =
        test::primitive(PrimitiveKind::Dot, 200, 150, 60, packRgba(1, 0, 0, 1), 1.0f, 1);
    const RenderLayer layer{std::span(&dot, 1), true, 1.0f};
    const Image image = draw(std::span(&layer, 1), whole);
    EXPECT_NEAR(pixel(image, 10, 10).g, 1.0f, 0.01f); // the picture, not the white clear colour
    EXPECT_NEAR(pixel(image, 10, 10).r, 0.0f, 0.01f);
    EXPECT_NEAR(pixel(image, 100, 75).r, 1.0f, 0.01f); // the dot on top
    renderer.setBackgroundImage({}, 0, 0);
    EXPECT_NEAR(pixel(draw(std::span(&layer, 1), whole), 10, 10).r, 1.0f, 0.01f);
}

} // namespace
} // namespace npr
