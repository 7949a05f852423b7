// GL test: a tile rendered with its own view equals the same rectangle of a full-canvas render.
#include "render/headless_egl.h"
#include "render/render_test_util.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace npr {
namespace {

TEST(TileExact, TilesEqualTheCropOfTheFullRender) {
    constexpr int W = 640, H = 480;
    HeadlessEgl context{W, H};
    Renderer renderer;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Primitive> prims;
    for (uint32_t i = 0; i < 4000; ++i) {
        Primitive p =
            test::primitive(PrimitiveKind(i % 4), u(rng) * W, u(rng) * H, 4 + u(rng) * 40,
                            packRgba(u(rng), u(rng), u(rng), 0.3f + 0.7f * u(rng)), u(rng), i + 1);
        p.angle = u(rng) * 6.2831853f;
        prims.push_back(p);
    }
    const RenderLayer layer{prims, true, 1.0f};
    Image ground;
    ground.width = 37, ground.height = 23, ground.channels = 3;
    ground.pixels.resize(size_t(37) * 23 * 3);
    for (size_t i = 0; i < ground.pixels.size(); ++i)
        ground.pixels[i] = float((i * 7919) % 251) / 250.0f;
    renderer.setBackgroundImage(ground, W, H);
    renderer.draw(std::span(&layer, 1), RenderView{0, 0, W, H}, W, H, {0.5f, 0.4f, 0.3f});
    const Image full = renderer.readPixels(W, H);
    struct Tile {
        int x, y, w, h;
    };
    const Tile tiles[] = {
        {0, 0, 333, 251}, {307, 0, 333, 251}, {0, 229, 333, 251}, {307, 229, 333, 251}};
    for (const Tile& t : tiles) {
        renderer.draw(std::span(&layer, 1),
                      RenderView{float(t.x), float(t.y), float(t.w), float(t.h)}, t.w, t.h,
                      {0.5f, 0.4f, 0.3f});
        const Image tile = renderer.readPixels(t.w, t.h);
        size_t differ = 0;
        float worst = 0;
        for (int y = 0; y < t.h; ++y)
            for (int x = 0; x < t.w * 4; ++x) {
                const float d = std::abs(tile.row(y)[x] - full.row(t.y + y)[size_t(t.x) * 4 + x]);
                if (d > 0 && differ++ < 8)
                    std::printf("tile %d,%d: pixel %d,%d channel %d: %g\n", t.x, t.y, x / 4, y,
                                x % 4, d * 255);
                worst = std::max(worst, d);
            }
        EXPECT_EQ(differ, 0u) << "tile at " << t.x << "," << t.y << " worst " << worst * 255;
    }
}

} // namespace
} // namespace npr
