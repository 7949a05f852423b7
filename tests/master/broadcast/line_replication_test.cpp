// Lines over the wire, in one process: every tile's replica stays on the master's hash while
// lines are drawn across the seams, bent, erased, undone and redone; a tile holds the lines
// that touch it, whole; a late tile gets its lines from a snapshot.
#include "canvas/canvas.h"
#include "protocol/delta.h"
#include "protocol/line_wire.h"
#include "tools/contact_tools.h"
#include "tools/dab.h"
#include "wall_sim.h"

#include <gtest/gtest.h>

namespace npr {
namespace {

using test::SimNode;
using test::WallSim;

struct LineWall : ::testing::Test {
    CanvasConfig config() {
        CanvasConfig c;
        c.width = 640, c.height = 480, c.bufferScale = 0.5f, c.seed = 9;
        return c;
    }
    Canvas canvas{config()};
    ContactTools contacts{canvas};
    std::unique_ptr<WallSim> wall;
    void SetUp() override {
        canvas.addLayer("base");
        canvas.enableUndo();
        wall = std::make_unique<WallSim>(canvas, test::twoByTwo(640, 480, 40), 64);
    }
    void step(bool check = true) {
        const ChangeSet& c = canvas.step();
        ASSERT_NO_FATAL_FAILURE(wall->frame(canvas, c, check));
    }
    size_t linesHeld(const SimNode& n) {
        size_t count = 0;
        for (const ReplicaLayer& l : n.replica.layers())
            count += l.lines.size();
        return count;
    }
    /// The tool draws a line from a to b, a point a frame.
    void draw(uint32_t contact, glm::vec2 a, glm::vec2 b) {
        canvas.parameters().users[0].tool = ToolKind::Line;
        contacts.down(contact, a);
        for (int i = 1; i <= 40; ++i) {
            contacts.move(contact, a + (b - a) * (float(i) / 40.0f));
            ASSERT_NO_FATAL_FAILURE(step(i % 7 == 0));
        }
        contacts.up(contact);
        ASSERT_NO_FATAL_FAILURE(step());
    }
};

TEST_F(LineWall, LineAcrossFourTilesReachesEveryTileWhole) {
    // Corner to corner and across: the line crosses both seams.
    ASSERT_NO_FATAL_FAILURE(draw(1, {30, 30}, {610, 450}));
    ASSERT_NO_FATAL_FAILURE(draw(2, {600, 40}, {40, 440}));
    const auto& master = canvas.activeLayer().lines.lines();
    ASSERT_GE(master.size(), 2u);
    for (size_t t = 0; t < 4; ++t) {
        const SimNode& n = wall->nodes()[t];
        EXPECT_GE(linesHeld(n), 2u) << "tile " << t;
        for (const ReplicaLayer& l : n.replica.layers())
            for (const Line& line : l.lines) {
                const Line* m = canvas.activeLayer().lines.find(line.id);
                ASSERT_NE(m, nullptr);
                EXPECT_EQ(line, quantizeLine(*m)) << "tile " << t << " line " << line.id;
            }
    }
    EXPECT_EQ(wall->whole().replica.stateHash(), replicatedHash(canvas));
}

TEST_F(LineWall, LineInOneCornerStaysOffTheFarTile) {
    ASSERT_NO_FATAL_FAILURE(draw(1, {30, 30}, {120, 60}));
    EXPECT_EQ(linesHeld(wall->nodes()[0]), 1u);
    EXPECT_EQ(linesHeld(wall->nodes()[3]), 0u) << "the bottom-right tile does not get it";
}

TEST_F(LineWall, LineBentErasedUndoneAndRedoneStaysInStep) {
    ASSERT_NO_FATAL_FAILURE(draw(1, {40, 240}, {600, 240}));
    // An attractor below the middle drags the line's middle across the horizontal seam.
    ToolSettings t;
    t.tool = ToolKind::Motion;
    t.motionMode = MotionMode::Attract;
    t.motionStep = 6;
    t.radius = 120;
    t.strength = 1;
    t.falloff = 0;
    canvas.parameters().users[0] = t;
    contacts.down(5, {320, 330});
    for (int i = 0; i < 12; ++i) {
        ASSERT_NO_FATAL_FAILURE(step(i % 3 == 0));
        contacts.move(5, {320.0f + 30.0f * float(i % 2), 330});
    }
    contacts.up(5);
    ASSERT_NO_FATAL_FAILURE(step());
    const Line& bent = canvas.activeLayer().lines.lines()[0];
    float lowest = 0;
    for (int i = 0; i < bent.count; ++i)
        lowest = std::max(lowest, bent.points[size_t(i)].y);
    EXPECT_GT(lowest, 250.0f) << "the middle moved down";
    ASSERT_TRUE(canvas.undo());
    ASSERT_NO_FATAL_FAILURE(step());
    ASSERT_TRUE(canvas.redo());
    ASSERT_NO_FATAL_FAILURE(step());
    // The eraser over one end takes the whole line from every tile.
    ToolSettings e;
    e.tool = ToolKind::Eraser;
    e.radius = 30;
    e.strength = 1;
    e.falloff = 0;
    canvas.parameters().users[0] = e;
    contacts.down(6, {40, 240});
    ASSERT_NO_FATAL_FAILURE(step());
    contacts.up(6);
    ASSERT_NO_FATAL_FAILURE(step());
    EXPECT_TRUE(canvas.activeLayer().lines.empty());
    for (const SimNode& n : wall->nodes())
        EXPECT_EQ(linesHeld(n), 0u);
    ASSERT_TRUE(canvas.undo()); // and back it comes
    ASSERT_NO_FATAL_FAILURE(step());
    EXPECT_EQ(linesHeld(wall->whole()), 1u);
    EXPECT_EQ(wall->whole().replica.stateHash(), replicatedHash(canvas));
}

TEST_F(LineWall, LateTileGetsItsLinesFromASnapshot) {
    ASSERT_NO_FATAL_FAILURE(draw(1, {30, 200}, {610, 280}));
    ASSERT_NO_FATAL_FAILURE(wall->join(wall->nodes()[2], canvas));
    EXPECT_EQ(linesHeld(wall->nodes()[2]), canvas.activeLayer().lines.size());
    ASSERT_NO_FATAL_FAILURE(draw(2, {50, 300}, {300, 420}));
}

TEST(LineWire, DeltaRoundTripKeepsTheLinesAndOnlyTheChangedPoints) {
    Line a;
    a.id = 70;
    a.texture = 3;
    a.count = 5;
    for (int i = 0; i < 5; ++i)
        a.points[size_t(i)] = {100.0f + 12.3f * float(i),
                               50.0f - 7.1f * float(i),
                               20,
                               0.5f,
                               0.3f,
                               packRgba(0.1f * float(i), 0.2f, 0.3f, 1)};
    LineUpdate u;
    u.layer = 2;
    u.state = a;
    u.state.count = 6;
    u.state.points[5] = {170, 10, 22, 0.1f, 0.2f, 0xff00ff00u};
    u.state.points[1].rgba = 0xff0000ffu;
    u.points = (1ull << 1) | (1ull << 5);
    u.masks[1] = kFieldColour;
    u.masks[5] = kFieldAll;
    const Line created[] = {a};
    const uint32_t layers[] = {2};
    const LineUpdate updated[] = {u};
    const uint32_t removed[] = {40, 41};
    DeltaView d;
    d.frame = 9;
    d.layer = 2;
    d.createdLines = created;
    d.createdLineLayer = layers;
    d.updatedLines = updated;
    d.removedLines = removed;
    std::vector<uint8_t> bytes;
    encodeDelta(d, bytes);
    DeltaFrame f;
    std::string why;
    ASSERT_TRUE(decodeDelta(bytes, f, why)) << why;
    ASSERT_EQ(f.createdLines.size(), 1u);
    EXPECT_EQ(f.createdLines[0], quantizeLine(a));
    EXPECT_EQ(f.createdLineLayer[0], 2u);
    ASSERT_EQ(f.updatedLines.size(), 1u);
    EXPECT_EQ(f.updatedLines[0].points, u.points);
    Line replica = quantizeLine(a);
    ASSERT_TRUE(applyLineUpdate(replica, f.updatedLines[0]));
    EXPECT_EQ(replica, quantizeLine(u.state));
    EXPECT_EQ(f.removedLines, std::vector<uint32_t>(std::begin(removed), std::end(removed)));
    // Two points cost less than the whole line: the update sends only what changed.
    const LineUpdate alone[] = {u};
    DeltaView just;
    just.frame = 9;
    just.updatedLines = alone;
    encodeDelta(just, bytes);
    EXPECT_LT(bytes.size(), 50u);
    // A point added without all of its fields is refused by the replica.
    LineUpdate partial = f.updatedLines[0];
    partial.masks[5] = kFieldColour;
    Line other = quantizeLine(a);
    EXPECT_FALSE(applyLineUpdate(other, partial));
}

} // namespace
} // namespace npr
