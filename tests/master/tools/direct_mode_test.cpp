// Direct mode: the property tools change the primitives under the dab through instantaneous
// buffers only; a primitive set directly keeps the property (moved, its tile revisited, saved
// and opened) until an indirect tool of the same property paints over it.
#include "canvas/document.h"
#include "test_util.h"
#include "tools/dab.h"

#include <gtest/gtest.h>

#include <cmath>

namespace npr {
namespace {

struct DirectFixture : ::testing::Test {
    std::unique_ptr<Canvas> canvas = test::smallCanvas(512, 384, 1.0f);
    uint32_t place(float x, float y) {
        const uint32_t id = canvas->createPrimitive(PrimitiveKind::Stroke, 0, x, y);
        canvas->step();
        return id;
    }
    const Primitive& get(uint32_t id) { return *canvas->activeLayer().primitives.find(id); }
    void dab(const ToolSettings& t, glm::vec2 at, glm::vec2 dir = {0, 0},
             glm::vec2 delta = {0, 0}) {
        applyDab(canvas->activeStack(), t, {at, dir, delta}, canvas->stencils());
        canvas->step();
    }
    static ToolSettings tool(ToolKind kind, bool direct) {
        ToolSettings t;
        t.tool = kind;
        t.direct = direct;
        t.radius = 40;
        t.strength = 1.0f;
        t.falloff = 0;
        return t;
    }
};

TEST_F(DirectFixture, ThePrimitivesChangeAndThePersistentBuffersDoNot) {
    const uint32_t a = place(100, 100), far = place(400, 300);
    const Primitive before = get(a), farBefore = get(far);
    const uint64_t buffers = canvas->activeStack().contentHash();
    ToolSettings colour = tool(ToolKind::Colour, true);
    colour.colour = {0, 0, 1}; // blue
    dab(colour, {100, 100});
    ToolSettings size = tool(ToolKind::Size, true);
    size.sizeMode = SizeMode::Set, size.sizeAmount = 50;
    dab(size, {100, 100});
    ToolSettings orient = tool(ToolKind::Orientation, true);
    orient.orientationMode = OrientationMode::Fixed, orient.angle = 1.0f;
    dab(orient, {100, 100});
    ToolSettings shape = tool(ToolKind::Shape, true);
    shape.shapeTarget = 0.9f;
    dab(shape, {100, 100});
    EXPECT_EQ(canvas->activeStack().contentHash(), buffers) << "no persistent buffer changed";
    const Primitive& p = get(a);
    EXPECT_NE(p.rgba, before.rgba);
    EXPECT_GT(p.rgba >> 16 & 255, p.rgba & 255) << "blue now";
    EXPECT_FLOAT_EQ(p.size, 50.0f);
    EXPECT_NEAR(p.angle, 1.0f, 1e-4f);
    EXPECT_NEAR(p.shape, 0.9f, 1e-5f);
    EXPECT_EQ(p.flags & kPrimitiveDirect, kPrimitiveDirect);
    EXPECT_EQ(get(far).rgba, farBefore.rgba) << "outside the dab nothing changes";
    EXPECT_EQ(get(far).flags & kPrimitiveDirect, 0);
}

TEST_F(DirectFixture, APrimitiveSetDirectlyKeepsItUntilAnIndirectToolPaintsOverIt) {
    const uint32_t a = place(100, 100), b = place(110, 100);
    ToolSettings size = tool(ToolKind::Size, true);
    size.sizeMode = SizeMode::Set, size.sizeAmount = 60;
    size.radius = 8; // a only
    dab(size, {100, 100});
    ASSERT_FLOAT_EQ(get(a).size, 60.0f);
    const float bSize = get(b).size;
    // Moved (its new place is revisited and sampled), the direct size stays.
    ToolSettings motion = tool(ToolKind::Motion, false);
    motion.radius = 8;
    dab(motion, {100, 100}, {1, 0}, {30, 0});
    ASSERT_NE(get(a).x, 100.0f) << "it moved";
    EXPECT_FLOAT_EQ(get(a).size, 60.0f);
    // An indirect size dab nearby (its tile revisited, a not under it) leaves it too; b,
    // under it, follows the buffer as ever.
    ToolSettings indirect = tool(ToolKind::Size, false);
    indirect.sizeMode = SizeMode::Set, indirect.sizeAmount = 10, indirect.radius = 6;
    dab(indirect, {110, 100});
    EXPECT_FLOAT_EQ(get(a).size, 60.0f);
    EXPECT_NE(get(b).size, bSize);
    // An indirect tool of another property over it: its size still stays.
    ToolSettings shape = tool(ToolKind::Shape, false);
    dab(shape, {get(a).x, get(a).y});
    EXPECT_FLOAT_EQ(get(a).size, 60.0f);
    EXPECT_EQ(get(a).flags & kPrimitiveDirectSize, kPrimitiveDirectSize);
    // A finger at rest paints nothing, so it hands nothing back: a smear of the size buffer
    // that does not move, an orientation following a contact that does not move.
    ToolSettings still = tool(ToolKind::Smear, false);
    still.buffer = ProcessBuffer::Size;
    dab(still, {get(a).x, get(a).y});
    EXPECT_EQ(get(a).flags & kPrimitiveDirectSize, kPrimitiveDirectSize);
    ToolSettings directAngle = tool(ToolKind::Orientation, true);
    directAngle.orientationMode = OrientationMode::Fixed, directAngle.angle = 0.7f;
    dab(directAngle, {get(a).x, get(a).y});
    ASSERT_EQ(get(a).flags & kPrimitiveDirectAngle, kPrimitiveDirectAngle);
    dab(tool(ToolKind::Orientation, false), {get(a).x, get(a).y}); // follow, at rest
    EXPECT_EQ(get(a).flags & kPrimitiveDirectAngle, kPrimitiveDirectAngle);
    EXPECT_NEAR(get(a).angle, 0.7f, 1e-4f);
    // Saved and opened, it still keeps it.
    test::TempDir dir;
    saveDocument(*canvas, dir.path() / "doc");
    canvas = loadDocument(dir.path() / "doc");
    canvas->activeStack().markAllDirty();
    canvas->step();
    EXPECT_FLOAT_EQ(get(a).size, 60.0f);
    // An indirect size dab over it: it follows the size buffer again.
    indirect.sizeAmount = 20, indirect.radius = 10;
    dab(indirect, {get(a).x, get(a).y});
    EXPECT_EQ(get(a).flags & kPrimitiveDirectSize, 0);
    EXPECT_NEAR(get(a).size, 20.0f, 0.5f);
}

TEST_F(DirectFixture, GrowAddsAndDabsOfOneStepCompose) {
    const uint32_t a = place(200, 200);
    const float start = get(a).size;
    ToolSettings grow = tool(ToolKind::Size, true);
    grow.sizeMode = SizeMode::Grow, grow.sizeAmount = 5;
    applyDab(canvas->activeStack(), grow, {{200, 200}, {0, 0}, {0, 0}}, canvas->stencils());
    applyDab(canvas->activeStack(), grow, {{200, 200}, {0, 0}, {0, 0}}, canvas->stencils());
    canvas->step();
    EXPECT_FLOAT_EQ(get(a).size, start + 10.0f);
    ToolSettings shape = tool(ToolKind::Shape, true);
    shape.strength = 0.5f, shape.shapeTarget = 1.0f;
    const float s0 = get(a).shape;
    applyDab(canvas->activeStack(), shape, {{200, 200}, {0, 0}, {0, 0}}, canvas->stencils());
    applyDab(canvas->activeStack(), shape, {{200, 200}, {0, 0}, {0, 0}}, canvas->stencils());
    canvas->step();
    // Two half-way blends toward 1 in one step, as two steps of one would give.
    EXPECT_NEAR(get(a).shape, 1.0f - 0.25f * (1.0f - s0), 1e-5f);
}

} // namespace
} // namespace npr
