// Golden images: fixed scenes rendered headless and compared with committed PNGs (see
// golden_check.h for the tolerance and how to approve a deliberate change).
#include "render/golden_check.h"
#include "render/headless_egl.h"
#include "render/render_test_util.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace npr {
namespace {

constexpr int W = 320, H = 240;

Primitive make(PrimitiveKind kind, float x, float y, float size, float angle, float shape,
               glm::vec3 rgb, uint16_t texture = 0, uint32_t id = 1, float alpha = 1.0f) {
    Primitive p =
        test::primitive(kind, x, y, size, packRgba(rgb.x, rgb.y, rgb.z, alpha), shape, id);
    p.angle = angle;
    p.texture = texture;
    return p;
}

class Golden : public ::testing::Test {
  protected:
    HeadlessEgl context{W, H};
    Renderer renderer;

    void check(const std::string& name, std::span<const RenderLayer> layers,
               RenderView view = {0, 0, 640, 480}) {
        renderer.draw(layers, view, W, H, {0.96f, 0.94f, 0.9f});
        test::checkGolden(name, renderer.readPixels(W, H));
    }
};

TEST_F(Golden, EveryKind) {
    std::vector<Primitive> p;
    uint32_t id = 1;
    for (int i = 0; i < 4; ++i) // each bristle texture, turned a little more each time
        p.push_back(make(PrimitiveKind::Stroke, 90.0f + 150.0f * float(i), 80, 130, 0.4f * float(i),
                         0.4f, {0.15f + 0.2f * float(i), 0.25f, 0.6f}, uint16_t(i), id++));
    for (int i = 0; i < 4; ++i) // dots from flat to round
        p.push_back(make(PrimitiveKind::Dot, 90.0f + 150.0f * float(i), 220, 90, 0.3f,
                         float(i) / 3.0f, {0.8f, 0.3f, 0.1f}, 0, id++));
    for (int i = 0; i < 4; ++i) // mosaic tiles from flat to deeply bevelled
        p.push_back(make(PrimitiveKind::Mosaic, 90.0f + 150.0f * float(i), 330, 100, 0,
                         float(i) / 3.0f, {0.2f, 0.55f, 0.5f}, 0, id++));
    p.push_back(make(PrimitiveKind::Image, 160, 420, 110, 0.2f, 0, {1, 1, 1}, 0, id++)); // leaf
    p.push_back(make(PrimitiveKind::Image, 450, 420, 110, 0, 0, {0.9f, 0.7f, 0.5f}, 1,
                     id++)); // teapot, tinted
    const RenderLayer layer{p, true, 1.0f};
    check("every_kind", std::span(&layer, 1));
}

TEST_F(Golden, LayersHiddenAndDimmed) {
    std::vector<Primitive> bottom, middle, top;
    for (int i = 0; i < 6; ++i)
        bottom.push_back(make(PrimitiveKind::Stroke, 80.0f + 100.0f * float(i), 240, 260, 1.2f,
                              0.2f, {0.1f, 0.2f, 0.5f}, uint16_t(i % 4), uint32_t(1 + i)));
    for (int i = 0; i < 5; ++i)
        middle.push_back(make(PrimitiveKind::Dot, 120.0f + 100.0f * float(i), 240, 120, 0, 1,
                              {0.9f, 0.1f, 0.1f}, 0, uint32_t(10 + i)));
    for (int i = 0; i < 4; ++i)
        top.push_back(make(PrimitiveKind::Mosaic, 160.0f + 100.0f * float(i), 120, 80, 0, 0.5f,
                           {0.9f, 0.8f, 0.2f}, 0, uint32_t(20 + i)));
    // The middle layer is hidden; the bottom one is inactive and shown dimmed.
    const RenderLayer layers[] = {{bottom, true, 0.35f}, {middle, false, 1.0f}, {top, true, 1.0f}};
    check("layers_hidden_dimmed", layers);
}

TEST_F(Golden, OverlappingStrokesInZOrder) {
    std::vector<Primitive> p;
    for (int i = 0; i < 12; ++i) {
        const float t = float(i) / 11.0f;
        p.push_back(make(PrimitiveKind::Stroke, 160.0f + 320.0f * t,
                         200.0f + 80.0f * std::sin(6.0f * t), 220, -0.5f + t, 0.3f,
                         {t, 0.4f, 1.0f - t}, uint16_t(i % 4), uint32_t(i + 1), 0.85f));
    }
    const RenderLayer layer{p, true, 1.0f};
    check("overlapping_strokes", std::span(&layer, 1));
}

TEST_F(Golden, TileRectangle) {
    // The lower-right quarter of a 640x480 canvas, as one tile of a 2x2 wall would draw it.
    std::vector<Primitive> p;
    uint32_t id = 1;
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x)
            p.push_back(make(PrimitiveKind::Mosaic, 40.0f + 80.0f * float(x),
                             40.0f + 80.0f * float(y), 76, 0, 0.4f,
                             {float(x) / 7.0f, float(y) / 5.0f, 0.5f}, 0, id++));
    const RenderLayer layer{p, true, 1.0f};
    check("tile_lower_right", std::span(&layer, 1), RenderView{320, 240, 320, 240});
}

} // namespace
} // namespace npr
