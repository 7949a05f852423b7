// Undo and redo: every tool and layer operation taken back to the very start gives the start's
// content hash, and redone gives the final one, while a replica fed the deltas follows; the
// history keeps its levels and its memory; a typical painting's 50 levels fit in 512 MiB.
#include "canvas/canvas.h"
#include "master/broadcast/wall_sim.h"
#include "tools/contact_tools.h"

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

namespace npr {
namespace {

CanvasConfig config(int w, int h) {
    CanvasConfig c;
    c.width = w, c.height = h, c.bufferScale = 0.5f, c.seed = 9;
    return c;
}

/// A canvas with its wall: every step's parts go through the codec into the replicas of four
/// tiles and of the whole canvas (master/broadcast/wall_sim.h).
struct Painted {
    Canvas canvas;
    ContactTools hands{canvas};
    std::unique_ptr<test::WallSim> wall;
    uint32_t next = 1;

    explicit Painted(CanvasConfig c) : canvas(c) {
        LayerDefaults d;
        d.size = 24;
        canvas.addLayer("paper", d);
        canvas.enableUndo();
        step();
        wall = std::make_unique<test::WallSim>(
            canvas, test::twoByTwo(float(c.width), float(c.height), 40), 64);
    }
    uint64_t wallHash() { return wall->whole().replica.stateHash(); }
    ToolSettings& tool() { return canvas.parameters().users[0]; }
    void step() {
        const ChangeSet& changes = canvas.step();
        if (wall) {
            ASSERT_NO_FATAL_FAILURE(wall->frame(canvas, changes));
        }
    }
    /// One stroke along a line, a frame per segment; the record closes at the step after it lifts.
    void stroke(glm::vec2 a, glm::vec2 b, int frames = 10) {
        canvas.markParametersChanged(); // the tool was set by hand
        const uint32_t id = next++;
        hands.down(id, a, 0);
        step();
        for (int i = 1; i <= frames; ++i) {
            hands.move(id, a + (b - a) * (float(i) / float(frames)));
            step();
        }
        hands.up(id);
        step();
    }
};

TEST(Undo, BackToTheStartAndForwardToTheEndWhileTheWallFollows) {
    Painted p(config(1200, 900));
    std::vector<uint64_t> hashes{p.canvas.contentHash()};
    const auto mark = [&] { hashes.push_back(p.canvas.contentHash()); };
    ToolSettings& t = p.tool();
    t.tool = ToolKind::Create, t.createKind = PrimitiveKind::Stroke, t.radius = 80, t.density = 30;
    p.stroke({100, 100}, {1100, 200});
    mark();
    t.tool = ToolKind::Colour, t.colour = {0, 0, 1}, t.strength = 0.8f, t.radius = 120;
    p.stroke({150, 120}, {900, 160});
    mark();
    t.tool = ToolKind::Orientation, t.orientationMode = OrientationMode::Radial, t.radius = 200;
    p.stroke({600, 150}, {610, 160}, 2);
    mark();
    t.tool = ToolKind::Motion, t.motionMode = MotionMode::Repel, t.radius = 100, t.motionStep = 6;
    p.stroke({400, 150}, {700, 170});
    mark();
    t.tool = ToolKind::Eraser, t.radius = 60, t.eraseProbability = 0.7f;
    p.stroke({800, 120}, {1000, 220});
    mark();
    const uint32_t top = p.canvas.addLayer("top");
    p.step();
    mark();
    p.canvas.activateLayer(top);
    p.step();
    mark();
    t.tool = ToolKind::Create, t.createKind = PrimitiveKind::Dot, t.radius = 90, t.density = 40;
    p.stroke({200, 600}, {1000, 700});
    mark();
    p.canvas.setLayerVisible(top, false);
    p.step();
    mark();
    p.canvas.moveLayer(top, 0);
    p.step();
    mark();
    p.canvas.removeLayer(p.canvas.layers()[1]->id); // the paper, with everything on it
    p.step();
    mark();
    ASSERT_EQ(p.canvas.history()->undoable(), hashes.size() - 1);
    const uint64_t end = p.canvas.contentHash();
    for (size_t i = hashes.size() - 1; i-- > 0;) {
        ASSERT_TRUE(p.canvas.undo());
        p.step();
        ASSERT_EQ(p.canvas.contentHash(), hashes[i]) << "after undoing back to record " << i;
        ASSERT_EQ(p.wallHash(), replicatedHash(p.canvas)) << "the wall, record " << i;
    }
    EXPECT_FALSE(p.canvas.undo());
    EXPECT_EQ(p.canvas.layers().size(), 1u);
    EXPECT_EQ(p.canvas.layers()[0]->primitives.liveCount(), 0u);
    for (size_t i = 1; i < hashes.size(); ++i) {
        ASSERT_TRUE(p.canvas.redo());
        p.step();
        ASSERT_EQ(p.canvas.contentHash(), hashes[i]) << "after redoing record " << i;
        ASSERT_EQ(p.wallHash(), replicatedHash(p.canvas)) << "the wall, record " << i;
    }
    EXPECT_FALSE(p.canvas.redo());
    EXPECT_EQ(p.canvas.contentHash(), end);
    // Painting after an undo drops what could have been redone.
    ASSERT_TRUE(p.canvas.undo());
    p.stroke({100, 800}, {300, 800});
    EXPECT_EQ(p.canvas.history()->redoable(), 0u);
}

/// How many of `ids` a replica holds (alive).
size_t holding(const Replica& r, const std::vector<uint32_t>& ids) {
    size_t n = 0;
    for (uint32_t id : ids)
        for (const ReplicaLayer& l : r.layers())
            n += l.find(id) != nullptr;
    return n;
}

// A cluster of strokes dragged by the motion tool through all four tiles and back, then the
// drags undone: every frame each tile holds the master's state of its regions (WallSim checks
// the hashes), the strokes leave the tiles they go away from and arrive in the ones they come
// to, and the undo brings them back where they were.
TEST(Undo, StrokesDraggedAcrossFourTilesAndUndoneStayRightOnEveryTile) {
    Painted p(config(1200, 900));
    ToolSettings& t = p.tool();
    t.tool = ToolKind::Create, t.createKind = PrimitiveKind::Stroke, t.radius = 50, t.density = 30;
    p.stroke({260, 200}, {320, 240}, 4);
    std::vector<uint32_t> ids;
    p.canvas.activeLayer().primitives.forEach([&](const Primitive& q) { ids.push_back(q.id); });
    ASSERT_GT(ids.size(), 5u);
    auto& nodes = p.wall->nodes(); // tiles 0 1 / 2 3, then the whole canvas
    EXPECT_EQ(holding(nodes[0].replica, ids), ids.size());
    EXPECT_EQ(holding(nodes[3].replica, ids), 0u);
    // The whole disc moves with the hand, which moves a dab's spacing (radius / 4) a frame.
    t.tool = ToolKind::Motion, t.motionMode = MotionMode::Follow, t.radius = 200, t.strength = 1,
    t.falloff = 0;
    const std::vector<glm::vec2> route{{290, 220}, {910, 220}, {910, 680}, {290, 680}};
    for (size_t i = 0; i + 1 < route.size(); ++i)
        p.stroke(route[i], route[i + 1], int(glm::length(route[i + 1] - route[i]) / 50.0f));
    // Dragged into tile 2's corner of the canvas: gone from tile 1's regions, and the whole
    // canvas still has every one.
    const size_t moved = holding(nodes[2].replica, ids);
    EXPECT_GT(moved, ids.size() / 2) << "the strokes did not come along";
    EXPECT_LT(holding(nodes[1].replica, ids), moved) << "tile 1 kept strokes that left it";
    EXPECT_EQ(holding(nodes.back().replica, ids), ids.size());
    for (size_t i = 0; i + 1 < route.size(); ++i) {
        ASSERT_TRUE(p.canvas.undo());
        p.step();
    }
    EXPECT_EQ(holding(nodes[0].replica, ids), ids.size()) << "the undo did not bring them back";
    EXPECT_EQ(holding(nodes[3].replica, ids), 0u);
    EXPECT_EQ(p.wallHash(), replicatedHash(p.canvas));
}

TEST(Undo, AnUndoWhilePaintingTakesBackWhatWasPaintedSoFar) {
    Painted p(config(800, 600));
    const uint64_t start = p.canvas.contentHash();
    ToolSettings& t = p.tool();
    t.tool = ToolKind::Create, t.radius = 60, t.density = 40;
    p.canvas.markParametersChanged();
    p.hands.down(1, {100, 100}, 0);
    for (int i = 1; i <= 6; ++i) {
        p.hands.move(1, {100.0f + 60.0f * float(i), 100});
        p.step();
    }
    ASSERT_GT(p.canvas.activeLayer().primitives.liveCount(), 0u);
    ASSERT_TRUE(p.canvas.undo());
    p.step();
    EXPECT_EQ(p.canvas.contentHash(), start);
    // The hand is still down: it goes on painting into a new record.
    p.hands.move(1, {600, 300});
    p.step();
    p.hands.up(1);
    p.step();
    EXPECT_GT(p.canvas.activeLayer().primitives.liveCount(), 0u);
    EXPECT_EQ(p.canvas.history()->undoable(), 1u);
    EXPECT_EQ(p.canvas.history()->redoable(), 0u);
    EXPECT_EQ(p.wallHash(), replicatedHash(p.canvas));
}

TEST(Undo, ARedoneDabTheStepHadNotSeenResamplesTheFieldItWrote) {
    Painted p(config(800, 600));
    ToolSettings& t = p.tool();
    t.tool = ToolKind::Create, t.radius = 80, t.density = 4; // a few records a tile
    p.stroke({200, 300}, {600, 300});
    ASSERT_GT(p.canvas.activeLayer().primitives.liveCount(), 0u);
    // A size dab, and a layer operation that closes its record before the step shows it: its
    // tiles are pending in the record.
    t.tool = ToolKind::Size, t.radius = 120, t.strength = 1, t.sizeAmount = 20;
    p.canvas.markParametersChanged();
    p.hands.down(7, {400, 300}, 0);
    p.hands.up(7);
    p.canvas.addLayer("second", LayerDefaults{}, false);
    p.step();
    const uint64_t painted = p.canvas.contentHash();
    while (p.canvas.undo())
        p.step();
    while (p.canvas.redo())
        p.step();
    p.step();
    EXPECT_EQ(p.canvas.contentHash(), painted) << "the redone dab's records keep their old size";
    EXPECT_EQ(p.wallHash(), replicatedHash(p.canvas));
}

TEST(Undo, KeepsItsLevelsAndTwoHandsMakeOneRecord) {
    Canvas canvas(config(400, 300));
    canvas.addLayer("a");
    UndoOptions o;
    o.levels = 50;
    canvas.enableUndo(o);
    ContactTools hands(canvas);
    canvas.parameters().users[0].tool = ToolKind::Colour;
    for (int i = 0; i < 60; ++i) {
        hands.down(1, {float(10 + 5 * i), 50}, 0);
        canvas.step();
        hands.up(1);
        canvas.step();
    }
    EXPECT_EQ(canvas.history()->undoable(), 50u);
    EXPECT_EQ(canvas.history()->dropped(), 10u);
    // Two hands overlapping in time are one gesture group.
    hands.down(1, {50, 200}, 0);
    canvas.step();
    hands.down(2, {300, 200}, 0);
    canvas.step();
    hands.up(1);
    canvas.step();
    hands.up(2);
    canvas.step();
    EXPECT_EQ(canvas.history()->undoable(), 50u);
    EXPECT_EQ(canvas.history()->dropped(), 11u);
    // A touch that changes nothing (the colour tool at strength 0) leaves no record.
    canvas.parameters().users[0].strength = 0.0f;
    const uint64_t before = canvas.history()->dropped();
    hands.down(3, {200, 100}, 0);
    canvas.step();
    hands.up(3);
    canvas.step();
    EXPECT_EQ(canvas.history()->dropped(), before + 1)
        << "a colour dab at strength 0 still writes its tiles";
}

// The memory promise: 50 levels of typical painting on the table's 2800x2100 canvas. Typical
// here: strokes of a hand across a fifth of the canvas with a 100 px brush, alternating the
// tools an artist uses most (create, colour, orientation, eraser).
TEST(Undo, FiftyLevelsOfTypicalPaintingFitIn512MiB) {
    Canvas canvas(config(2800, 2100));
    canvas.addLayer("paper");
    canvas.enableUndo();
    ContactTools hands(canvas);
    ToolSettings& t = canvas.parameters().users[0];
    t.radius = 100, t.density = 25;
    const ToolKind kinds[] = {ToolKind::Create, ToolKind::Colour, ToolKind::Orientation,
                              ToolKind::Create, ToolKind::Eraser};
    for (int s = 0; s < 50; ++s) {
        t.tool = kinds[s % 5];
        const float y = 150.0f + float((s * 137) % 1800), x = 100.0f + float((s * 311) % 2000);
        hands.down(1, {x, y}, 0);
        for (int i = 1; i <= 12; ++i) {
            hands.move(1, {x + 50.0f * float(i), y + 10.0f * std::sin(float(i))});
            canvas.step();
        }
        hands.up(1);
        canvas.step();
    }
    ASSERT_EQ(canvas.history()->undoable(), 50u);
    const double mib = double(canvas.history()->bytes()) / double(1 << 20);
    std::printf("50 levels of typical painting: %.1f MiB of history\n", mib);
    EXPECT_LT(mib, 512.0);
}

} // namespace
} // namespace npr
