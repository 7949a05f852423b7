// The buffer tools: stencil weights, orientation modes, colour mixing, size and shape.
#include "canvas/canvas.h"
#include "color/ryb.h"
#include "test_util.h"
#include "tools/dab.h"

#include <glm/glm.hpp>

namespace npr {
namespace {

TEST(Stencil, CentreIsOneAndEdgeIsZero) {
    for (float falloff : {0.0f, 1.0f, 2.0f, 3.5f}) {
        const Stencil s = Stencil::make(20.0f, falloff);
        EXPECT_FLOAT_EQ(s.at(0, 0), 1.0f);
        EXPECT_EQ(s.at(20, 0), 0.0f);
        EXPECT_EQ(s.at(0, -20), 0.0f);
        EXPECT_EQ(s.at(15, 15), 0.0f); // 21.2 cells out
        if (falloff > 0) {
            EXPECT_GT(s.at(10, 0), 0.0f);
            EXPECT_LT(s.at(10, 0), 1.0f);
            EXPECT_NEAR(s.at(10, 0), std::pow(1.0f - 0.25f, falloff), 1e-6f);
            EXPECT_LT(s.at(19, 0), 0.1f); // smoothly down to zero
        } else {
            EXPECT_EQ(s.at(19, 0), 1.0f);
        }
    }
}

struct ToolFixture : ::testing::Test {
    std::unique_ptr<Canvas> canvas = test::smallCanvas(512, 384, 1.0f);
    BufferStack& stack = canvas->activeStack();
    ToolSettings tool;
    void dab(glm::vec2 at, glm::vec2 dir = {0, 0}, glm::vec2 delta = {0, 0}) {
        applyDab(stack, tool, {at, dir, delta}, canvas->stencils());
    }
};

TEST_F(ToolFixture, ColourDabReachesWeightAtCentreAndNothingPastRadius) {
    tool.tool = ToolKind::Colour;
    tool.colour = {1, 0, 0};
    tool.strength = 0.6f;
    tool.radius = 40;
    tool.falloff = 2;
    dab({200.5f, 150.5f}); // the centre of cell (200, 150)
    EXPECT_NEAR(stack.colour.at(200, 150).x, 0.6f, 1e-6f);
    EXPECT_EQ(stack.colour.at(240, 150).x, 0.0f);
    EXPECT_EQ(stack.colour.at(200, 190).x, 0.0f);
    EXPECT_GT(stack.colour.at(220, 150).x, 0.0f);
    EXPECT_LT(stack.colour.at(220, 150).x, 0.6f);
    // Mixing again moves 60% of the remaining way: 0.6 + 0.6 * 0.4.
    dab({200.5f, 150.5f});
    EXPECT_NEAR(stack.colour.at(200, 150).x, 0.84f, 1e-6f);
    EXPECT_EQ(stack.colour.at(200, 150).y, 0.0f);
}

TEST_F(ToolFixture, ColourMixesInRyb) {
    tool.tool = ToolKind::Colour;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.colour = {0, 1, 0}; // yellow
    dab({100.5f, 100.5f});
    tool.strength = 0.5f;
    tool.colour = {0, 0, 1}; // half blue over yellow
    dab({100.5f, 100.5f});
    const glm::vec3 ryb = stack.colour.at(100, 100);
    EXPECT_NEAR(ryb.y, 0.5f, 1e-6f);
    EXPECT_NEAR(ryb.z, 0.5f, 1e-6f);
    const glm::vec3 rgb = rybToRgb(ryb); // paint-like green, not RGB grey
    EXPECT_GT(rgb.y, rgb.x);
    EXPECT_GT(rgb.y, rgb.z);
}

TEST_F(ToolFixture, RadialAndCircularOrientation) {
    tool.tool = ToolKind::Orientation;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.radius = 40;
    tool.orientationMode = OrientationMode::Radial;
    dab({100.5f, 100.5f});
    EXPECT_NEAR(stack.orientation.at(110, 100).x, 1.0f, 1e-6f);
    EXPECT_NEAR(stack.orientation.at(110, 100).y, 0.0f, 1e-6f);
    EXPECT_NEAR(stack.orientation.at(100, 90).y, -1.0f, 1e-6f);
    tool.orientationMode = OrientationMode::Circular;
    dab({100.5f, 100.5f});
    // Documented handedness: radial (x, y) turned to (-y, x).
    EXPECT_NEAR(stack.orientation.at(110, 100).x, 0.0f, 1e-6f);
    EXPECT_NEAR(stack.orientation.at(110, 100).y, 1.0f, 1e-6f);
    // Sampled at canvas coordinates through the bilinear path too.
    const glm::vec2 o = stack.orientation.sample(110.5f, 100.5f);
    EXPECT_NEAR(o.y, 1.0f, 1e-6f);
}

TEST_F(ToolFixture, FixedAndFollowOrientation) {
    tool.tool = ToolKind::Orientation;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.orientationMode = OrientationMode::Fixed;
    tool.angle = 3.14159265f / 2;
    dab({300.5f, 200.5f});
    EXPECT_NEAR(stack.orientation.at(310, 205).y, 1.0f, 1e-6f);
    tool.orientationMode = OrientationMode::Follow;
    dab({300.5f, 200.5f}, {0, 0}); // not moving: leaves the buffer alone
    EXPECT_NEAR(stack.orientation.at(310, 205).y, 1.0f, 1e-6f);
    dab({300.5f, 200.5f}, glm::normalize(glm::vec2(-1, 0)));
    EXPECT_NEAR(stack.orientation.at(310, 205).x, -1.0f, 1e-6f);
}

TEST_F(ToolFixture, SizeGrowsShrinksAndSets) {
    tool.tool = ToolKind::Size;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.sizeAmount = 4;
    const float before = stack.size.at(50, 50);
    tool.sizeMode = SizeMode::Grow;
    dab({50.5f, 50.5f});
    EXPECT_FLOAT_EQ(stack.size.at(50, 50), before + 4);
    tool.sizeMode = SizeMode::Shrink;
    dab({50.5f, 50.5f});
    dab({50.5f, 50.5f});
    EXPECT_FLOAT_EQ(stack.size.at(50, 50), before - 4);
    tool.sizeMode = SizeMode::Set;
    tool.sizeAmount = 30;
    dab({50.5f, 50.5f});
    EXPECT_FLOAT_EQ(stack.size.at(50, 50), 30);
}

TEST_F(ToolFixture, DabsMarkOnlyTheirTiles) {
    tool.tool = ToolKind::Shape;
    tool.radius = 10;
    dab({200.5f, 200.5f});
    const auto& g = stack.geometry();
    int dirty = 0;
    for (int t = 0; t < g.tileCount(); ++t)
        dirty += stack.shape.tileDirty(t);
    EXPECT_GT(dirty, 0);
    EXPECT_LE(dirty, 9); // cells 189..211 (disc plus one-cell margin) span tiles 11..13 each way
    EXPECT_TRUE(stack.shape.tileDirty(g.tileAt(200, 200)));
    EXPECT_FALSE(stack.colour.tileDirty(g.tileAt(200, 200)));
}

} // namespace
} // namespace npr
