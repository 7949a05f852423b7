// GL tests of lines: a ribbon coloured point by point, even across its joins, drawn between the
// strokes and the dots, and tiles that are exact crops of the whole.
#include "primitives/line.h"
#include "render/gpu_layer.h"
#include "render/headless_egl.h"
#include "render/render_test_util.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <random>

namespace npr {
namespace {

glm::vec4 pixel(const Image& image, int x, int y) {
    const float* p = image.row(y) + size_t(x) * 4;
    return {p[0], p[1], p[2], p[3]};
}

/// A line of n points from (x0, y0) in steps of (dx, dy), width 24, no taper, nib along x.
Line straightLine(uint32_t id, int n, float x0, float y0, float dx, float dy, uint32_t rgba) {
    Line l;
    l.id = id;
    l.count = uint8_t(n);
    l.texture = 0;
    for (int i = 0; i < n; ++i)
        l.points[size_t(i)] = {x0 + dx * float(i), y0 + dy * float(i), 24, 0, 0, rgba};
    return l;
}

struct LineRenderTest : ::testing::Test {
    static constexpr int W = 400, H = 300;
    HeadlessEgl context{W, H};
    Renderer renderer;
    Image draw(std::span<const Primitive> prims, std::span<const Line> lines,
               RenderView view = {0, 0, W, H}, int w = W, int h = H) {
        RenderLayer layer{prims, true, 1.0f, lines};
        renderer.draw(std::span(&layer, 1), view, w, h, {1, 1, 1});
        return renderer.readPixels(w, h);
    }
};

TEST_F(LineRenderTest, LineAcrossAColourBoundaryShowsBothColours) {
    // Red points on the left half, blue on the right: the ribbon shades from one to the other.
    Line l = straightLine(1, 31, 50, 150, 10, 0, 0);
    for (int i = 0; i < l.count; ++i)
        l.points[size_t(i)].rgba = i < 15 ? packRgba(1, 0, 0, 1) : packRgba(0, 0, 1, 1);
    const Image image = draw({}, std::span(&l, 1));
    int red = 0, blue = 0, painted = 0;
    for (int x = 50; x <= 350; ++x) {
        const glm::vec4 p = pixel(image, x, 150);
        if (p.r > 0.6f && p.b < 0.4f && p.g < 0.4f)
            ++red;
        if (p.b > 0.6f && p.r < 0.4f && p.g < 0.4f)
            ++blue;
        painted += p.g < 0.9f;
    }
    EXPECT_GT(red, 60) << "red along the left of the line";
    EXPECT_GT(blue, 60) << "blue along the right of the line";
    EXPECT_GT(painted, 200) << "the ribbon covers most of its length";
    // Across the line: inside its half width of 12 the paint, beyond it the paper.
    EXPECT_LT(pixel(image, 120, 150).g, 0.5f);
    EXPECT_GT(pixel(image, 120, 150 + 16).g, 0.99f);
    EXPECT_GT(pixel(image, 120, 150 - 16).g, 0.99f);
}

TEST_F(LineRenderTest, TranslucentLineIsEvenAcrossItsJoins) {
    // A zigzag: each join is shared by two segments, and no pixel is drawn by both.
    Line l;
    l.id = 1;
    l.count = 9;
    for (int i = 0; i < 9; ++i)
        l.points[size_t(i)] = {40.0f + 40.0f * float(i), i % 2 ? 120.0f : 180.0f, 30, 0.7f, 0,
                               packRgba(0, 0, 0, 0.5f)};
    // A flat texture: the built-in strokes are bristly, so compare against a plain square.
    Image plain;
    plain.width = plain.height = 4;
    plain.channels = 1;
    plain.pixels.assign(16, 1.0f);
    l.texture = uint16_t(renderer.addStrokeTexture("plain", plain));
    const Image image = draw({}, std::span(&l, 1));
    float darkest = 1;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            darkest = std::min(darkest, pixel(image, x, y).r);
    EXPECT_NEAR(darkest, 0.5f, 0.01f) << "half black once, never twice";
    EXPECT_LT(pixel(image, 80, 120).r, 0.51f) << "the join at the second point is covered";
}

TEST_F(LineRenderTest, LinesDrawOverStrokesAndUnderDots) {
    const Primitive stroke =
        test::primitive(PrimitiveKind::Stroke, 200, 150, 120, packRgba(1, 0, 0, 1), 1.0f, 5);
    const Primitive dot =
        test::primitive(PrimitiveKind::Dot, 260, 150, 30, packRgba(0, 1, 0, 1), 1.0f, 1);
    const Primitive prims[] = {dot, stroke};
    Image plain;
    plain.width = plain.height = 4;
    plain.channels = 1;
    plain.pixels.assign(16, 1.0f);
    Line l = straightLine(3, 21, 100, 150, 10, 0, packRgba(0, 0, 1, 1));
    l.texture = uint16_t(renderer.addStrokeTexture("plain", plain));
    const Image image = draw(prims, std::span(&l, 1));
    const glm::vec4 overStroke = pixel(image, 200, 150), underDot = pixel(image, 260, 150);
    EXPECT_GT(overStroke.b, 0.9f) << "the line is above the stroke";
    EXPECT_GT(underDot.g, 0.9f) << "the dot is above the line";
}

TEST_F(LineRenderTest, LineTilesEqualTheCropOfTheFullRender) {
    // Lines crossing both seams of a 2x2 split, at every angle, tapered, with the nib.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Line> lines;
    for (uint32_t k = 0; k < 40; ++k) {
        Line l;
        l.id = k + 1;
        l.texture = uint16_t(k % 3);
        l.count = uint8_t(8 + k % 40);
        float x = u(rng) * W, y = u(rng) * H, a = u(rng) * 6.28f;
        for (int i = 0; i < l.count; ++i) {
            a += (u(rng) - 0.5f) * 0.6f;
            x = std::clamp(x + 9 * std::cos(a), 0.0f, float(W));
            y = std::clamp(y + 9 * std::sin(a), 0.0f, float(H));
            l.points[size_t(i)] = {x,
                                   y,
                                   6 + 30 * u(rng),
                                   u(rng) * 6.28f,
                                   u(rng),
                                   packRgba(u(rng), u(rng), u(rng), 0.4f + 0.6f * u(rng))};
        }
        lines.push_back(l);
    }
    const Image full = draw({}, lines);
    struct Tile {
        int x, y, w, h;
    };
    const Tile tiles[] = {
        {0, 0, 211, 157}, {189, 0, 211, 157}, {0, 143, 211, 157}, {189, 143, 211, 157}};
    for (const Tile& t : tiles) {
        const Image tile =
            draw({}, lines, {float(t.x), float(t.y), float(t.w), float(t.h)}, t.w, t.h);
        size_t differ = 0;
        for (int y = 0; y < t.h; ++y)
            for (int x = 0; x < t.w * 4; ++x)
                differ += tile.row(y)[x] != full.row(t.y + y)[size_t(t.x) * 4 + x];
        EXPECT_EQ(differ, 0u) << "tile at " << t.x << "," << t.y;
    }
}

TEST_F(LineRenderTest, GpuLinesUpdateOneSlotAndMatchAFreshUpload) {
    std::vector<Line> lines;
    for (uint32_t k = 0; k < 6; ++k)
        lines.push_back(straightLine(10 + k, 20, 20, 30 + 40.0f * float(k), 15, 1,
                                     packRgba(0.2f * float(k), 0.5f, 0.3f, 1)));
    GpuLayer incremental;
    incremental.lines().reset(lines);
    incremental.flush();
    Line moved = lines[2];
    moved.points[5].y += 20;
    moved.count = 14;
    incremental.lines().update(moved);
    incremental.lines().remove(lines[4].id);
    incremental.flush();
    EXPECT_EQ(incremental.uploadedBytes(), 2 * sizeof(LineVertex) * kLineMaxPoints);
    lines[2] = moved;
    lines.erase(lines.begin() + 4);
    GpuLayerRef ref{&incremental, true, 1.0f};
    renderer.draw(std::span(&ref, 1), {0, 0, W, H}, W, H, {1, 1, 1});
    const Image a = renderer.readPixels(W, H);
    const Image b = draw({}, lines);
    EXPECT_EQ(a.pixels, b.pixels);
}

} // namespace
} // namespace npr
