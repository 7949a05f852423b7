// The buffer made visible: a known orientation field drawn as segments, and a size map with
// its legend, against their golden pictures; and what each view must show.
#include "canvas/buffer_view.h"
#include "color/ryb.h"
#include "render/golden_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace npr {
namespace {

/// A 640x480 canvas at buffer scale 0.5 whose orientation circles its centre and whose size
/// grows from 8 px at the left to 40 px at the right.
std::unique_ptr<BufferStack> knownStack() {
    auto stack = std::make_unique<BufferStack>(BufferGeometry::make(640, 480, 0.5f));
    const BufferGeometry& g = stack->geometry();
    auto o = stack->orientation.cells();
    auto s = stack->size.cells();
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            const size_t i = size_t(y) * size_t(g.width) + size_t(x);
            const glm::vec2 d(float(x - g.width / 2), float(y - g.height / 2));
            const float len = std::max(1.0f, std::sqrt(d.x * d.x + d.y * d.y));
            o[i] = glm::vec2(-d.y, d.x) / len; // circular, as the orientation tool makes it
            s[i] = 8.0f + 32.0f * float(x) / float(g.width - 1);
        }
    return stack;
}

TEST(BufferView, GoldenOrientationFieldCirclingTheCentre) {
    test::checkGolden("buffer_orientation",
                      renderBufferView(*knownStack(), BufferView::Orientation, 320, 240, 16));
}

TEST(BufferView, GoldenSizeMapWithItsLegend) {
    test::checkGolden("buffer_size", renderBufferView(*knownStack(), BufferView::Size, 320, 240));
}

TEST(BufferView, SegmentsRunAlongTheFieldAndTheMapsFollowTheirValues) {
    BufferStack stack(BufferGeometry::make(640, 480, 0.5f));
    stack.orientation.fill({1, 0}); // every axis horizontal
    const Image field = renderBufferView(stack, BufferView::Orientation, 320, 240, 16);
    // Ink along each grid row, none on the rows between them.
    const auto ink = [&](int x, int y) { return field.row(y)[size_t(x) * 3] < 0.5f; };
    int onRow = 0, between = 0;
    for (int x = 0; x < 320; ++x)
        onRow += ink(x, 8), between += ink(x, 16);
    EXPECT_GT(onRow, 200);
    EXPECT_EQ(between, 0);
    // Size: the smallest cells dark, the largest light (the legend's ends).
    const Image size = renderBufferView(*knownStack(), BufferView::Size, 320, 240);
    const auto lightness = [&](int x, int y) {
        const float* p = size.row(y) + size_t(x) * 3;
        return p[0] + p[1] + p[2];
    };
    EXPECT_LT(lightness(4, 100), lightness(315, 100));
    // Colour: the paint as RGB.
    stack.colour.fill({0.0f, 1.0f, 0.0f}); // pure yellow in RYB
    const Image colour = renderBufferView(stack, BufferView::Colour, 64, 48);
    const glm::vec3 rgb = glm::clamp(rybToRgb({0.0f, 1.0f, 0.0f}), 0.0f, 1.0f);
    EXPECT_NEAR(colour.row(20)[30], rgb.r, 1e-5f);
    EXPECT_NEAR(colour.row(20)[31], rgb.g, 1e-5f);
    // Motion: no arrows while nothing moves.
    const Image still = renderBufferView(stack, BufferView::Motion, 64, 48, 16);
    size_t dark = 0;
    for (float v : still.pixels)
        dark += v < 0.5f;
    EXPECT_EQ(dark, 0u);
}

TEST(BufferView, NamesRoundTrip) {
    BufferView v = BufferView::Colour;
    for (int i = 0; i < kBufferViewCount; ++i) {
        ASSERT_TRUE(bufferViewFrom(toString(BufferView(i)), v));
        EXPECT_EQ(int(v), i);
    }
    EXPECT_FALSE(bufferViewFrom("erase", v));
}

} // namespace
} // namespace npr
