// Layers: operations, spill to OpenEXR and bit-exact restore, inactive layers left alone.
#include "canvas/canvas.h"
#include "canvas/layer_spill.h"
#include "core/error.h"
#include "test_util.h"
#include "tools/dab.h"

#include <cstring>

namespace npr {
namespace {

void scribble(Canvas& c, float seed) {
    ToolSettings t;
    t.radius = 60;
    t.falloff = 1.7f;
    for (int i = 0; i < 12; ++i) {
        const glm::vec2 at{40.0f + 37.0f * float(i) + seed, 60.0f + 23.0f * float(i % 5)};
        t.tool = ToolKind(i % 4); // colour, size, orientation, shape
        t.colour = {0.1f * float(i % 7), 0.3f, 0.9f - 0.05f * float(i)};
        t.orientationMode = OrientationMode::Radial;
        t.strength = 0.37f + 0.01f * float(i);
        applyDab(c.activeStack(), t, {at, {0.6f, 0.8f}, {0, 0}}, c.stencils());
    }
}

TEST(Layer, SpillAndRestoreAreBitExact) {
    auto c = test::smallCanvas(500, 300, 1.0f);
    scribble(*c, 0.3f);
    std::vector<float> before;
    c->activeStack().toInterleaved(before);
    const uint64_t hash = c->stateHash();
    const uint32_t first = c->activeLayer().id;
    const uint32_t second = c->addLayer("second");
    c->activateLayer(second);
    EXPECT_EQ(c->findLayer(first)->stack, nullptr); // only the active stack is in memory
    EXPECT_TRUE(std::filesystem::exists(c->findLayer(first)->spillFile));
    c->activateLayer(first);
    std::vector<float> after;
    c->activeStack().toInterleaved(after);
    ASSERT_EQ(before.size(), after.size());
    EXPECT_EQ(std::memcmp(before.data(), after.data(), before.size() * sizeof(float)), 0);
    // The hash differs only by the added layer; removing it again gives the first hash.
    c->removeLayer(second);
    EXPECT_EQ(c->stateHash(), hash);
}

TEST(Layer, SpillFileKeepsChannelsByName) {
    test::TempDir dir;
    auto c = test::smallCanvas(64, 48, 1.0f);
    scribble(*c, 0);
    writeBufferStack(dir / "s.exr", c->activeStack());
    auto back = readBufferStack(dir / "s.exr", c->geometry());
    EXPECT_EQ(back->contentHash(), c->activeStack().contentHash());
    EXPECT_THROW(readBufferStack(dir / "s.exr", BufferGeometry::make(128, 48, 1.0f)), InputError);
}

TEST(Layer, OperationsAndErrors) {
    auto c = test::smallCanvas();
    const uint32_t base = c->activeLayer().id;
    const uint32_t a = c->addLayer("a");
    const uint32_t b = c->addLayer("b");
    EXPECT_EQ(c->activeLayer().id, base); // adding does not activate
    c->moveLayer(b, 0);
    EXPECT_EQ(c->layers()[0]->id, b);
    EXPECT_EQ(c->layers()[1]->id, base);
    c->moveLayer(b, 99); // clamped to the top
    EXPECT_EQ(c->layers().back()->id, b);
    c->setLayerVisible(a, false);
    EXPECT_FALSE(c->findLayer(a)->visible);
    c->activateLayer(a);
    EXPECT_EQ(c->parameters().activeLayer, a);
    c->removeLayer(a); // removing the active layer activates a neighbour
    EXPECT_TRUE(c->hasActiveLayer());
    EXPECT_NE(c->activeLayer().id, a);
    EXPECT_THROW(c->activateLayer(a), CanvasError);
    c->removeLayer(b);
    EXPECT_THROW(c->removeLayer(base), CanvasError); // the last layer stays
}

TEST(Layer, InactiveLayersKeepTheirPrimitives) {
    auto c = test::smallCanvas(256, 256, 1.0f);
    for (int i = 0; i < 20; ++i)
        c->createPrimitive(PrimitiveKind::Stroke, 0, 10.0f * float(i) + 5, 100);
    c->step();
    const auto before = c->layers()[0]->primitives.liveRecords();
    const uint32_t top = c->addLayer("top");
    c->activateLayer(top);
    ToolSettings t;
    t.tool = ToolKind::Colour;
    t.radius = 200;
    t.strength = 1;
    applyDab(c->activeStack(), t, {{100, 100}, {0, 0}, {0, 0}}, c->stencils());
    c->step();
    const auto after = c->layers()[0]->primitives.liveRecords();
    ASSERT_EQ(before.size(), after.size());
    for (size_t i = 0; i < before.size(); ++i)
        EXPECT_EQ(std::memcmp(&before[i], &after[i], sizeof(Primitive)), 0);
}

TEST(Layer, UnreadableSpillKeepsTheCurrentLayerActive) {
    auto c = test::smallCanvas(64, 64, 1.0f);
    const uint32_t base = c->activeLayer().id;
    const uint32_t other = c->addLayer("other");
    std::filesystem::resize_file(c->findLayer(other)->spillFile, 100);
    EXPECT_THROW(c->activateLayer(other), InputError);
    EXPECT_EQ(c->activeLayer().id, base);
    EXPECT_NE(c->findLayer(base)->stack, nullptr);
}

} // namespace
} // namespace npr
