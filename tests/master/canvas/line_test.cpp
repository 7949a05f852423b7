// Lines on the canvas: the tool's control points, the buffers read along the line, motion that
// bends it, the eraser taking it whole, undo and redo, documents old and new.
#include "canvas/document.h"
#include "color/ryb.h"
#include "core/error.h"
#include "primitives/line_table.h"
#include "test_util.h"
#include "tools/contact_tools.h"
#include "tools/dab.h"

#include <glm/glm.hpp>

#include <cmath>
#include <fstream>

namespace npr {
namespace {

struct LineFixture : ::testing::Test {
    std::unique_ptr<Canvas> canvas = test::smallCanvas(512, 384, 0.5f);
    ContactTools contacts{*canvas};

    void useLineTool() {
        ToolSettings& t = canvas->parameters().users[0];
        t.tool = ToolKind::Line;
        t.createTexture = 1;
    }
    /// A horizontal line drawn by the tool from (x0, y) to (x1, y) in one move a frame.
    uint32_t drawLine(float x0, float x1, float y, uint32_t contact = 1) {
        useLineTool();
        contacts.down(contact, {x0, y});
        for (float x = x0 + 20; x <= x1; x += 20) {
            contacts.move(contact, {x, y});
            canvas->step();
        }
        contacts.up(contact);
        canvas->step();
        return canvas->activeLayer().lines.lines().back().id;
    }
    const Line& line(uint32_t id) { return *canvas->activeLayer().lines.find(id); }
    /// A hard brush of one RYB colour over a rectangle of the buffers.
    void paint(glm::vec3 ryb, float x0, float x1, float y0, float y1) {
        ToolSettings t;
        t.tool = ToolKind::Colour;
        t.colour = ryb;
        t.radius = 20;
        t.strength = 1;
        t.falloff = 0;
        for (float y = y0; y <= y1; y += 10)
            for (float x = x0; x <= x1; x += 10)
                for (int k = 0; k < 4; ++k)
                    applyDab(canvas->activeStack(), t, {{x, y}, {0, 0}, {0, 0}},
                             canvas->stencils());
    }
};

TEST_F(LineFixture, LineToolPutsEvenlySpacedPointsAlongThePath) {
    const uint32_t id = drawLine(50, 290, 100);
    const Line& l = line(id);
    const float spacing = canvas->config().lineSpacing;
    ASSERT_EQ(l.count, 1 + int(240 / spacing));
    for (int i = 0; i < l.count; ++i) {
        EXPECT_NEAR(l.points[size_t(i)].x, 50 + spacing * float(i), 1e-3f) << i;
        EXPECT_EQ(l.points[size_t(i)].y, 100);
        EXPECT_GT(l.points[size_t(i)].size, 0);
    }
    EXPECT_EQ(canvas->activeLayer().lines.size(), 1u);
}

TEST_F(LineFixture, LineLongerThanSixtyFourPointsContinuesJoined) {
    canvas->parameters().users[0].tool = ToolKind::Line;
    contacts.down(1, {5, 50});
    contacts.move(1, {505, 50}); // 500 px at 12 px: 41 points, then up and back
    contacts.move(1, {505, 150});
    contacts.move(1, {5, 150});
    canvas->step();
    const auto lines = canvas->activeLayer().lines.lines();
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].count, kLineMaxPoints);
    const LinePoint& end = lines[0].points[kLineMaxPoints - 1];
    EXPECT_EQ(lines[1].points[0].x, end.x); // joined
    EXPECT_EQ(lines[1].points[0].y, end.y);
    EXPECT_GT(lines[1].count, 1);
    EXPECT_GT(lines[1].id, lines[0].id);
}

TEST_F(LineFixture, LineReadsTheColourUnderEachPoint) {
    paint({1, 0, 0}, 40, 150, 80, 120);  // red on the left
    paint({0, 0, 1}, 170, 300, 80, 120); // blue on the right
    canvas->step();
    const Line& l = line(drawLine(50, 290, 100));
    const auto rgb = [](uint32_t c) { return glm::ivec3(c & 255, c >> 8 & 255, c >> 16 & 255); };
    const glm::ivec3 first = rgb(l.points[0].rgba), last = rgb(l.points[l.count - 1].rgba);
    EXPECT_GT(first.r, first.b + 100) << "red under the start";
    EXPECT_GT(last.b, last.r + 50) << "blue under the end";
}

TEST_F(LineFixture, LineLaidEarlierTakesOnPaintAddedLater) {
    const uint32_t id = drawLine(50, 290, 100);
    const uint32_t before = line(id).points[3].rgba;
    paint({0, 1, 0}, 40, 120, 80, 120);
    const ChangeSet& c = canvas->step();
    ASSERT_EQ(c.updatedLines.size(), 1u);
    EXPECT_EQ(c.updatedLines[0].state.id, id);
    EXPECT_TRUE(c.updatedLines[0].points & (1ull << 3));
    EXPECT_FALSE(c.updatedLines[0].points & (1ull << 19)) << "the far end is not under the paint";
    EXPECT_TRUE(c.updatedLines[0].masks[3] & kFieldColour);
    EXPECT_NE(line(id).points[3].rgba, before);
}

TEST_F(LineFixture, LineBentByTheMotionTool) {
    const uint32_t id = drawLine(50, 290, 100);
    ToolSettings t;
    t.tool = ToolKind::Motion;
    t.motionMode = MotionMode::Attract;
    t.motionStep = 4;
    t.radius = 40;
    t.strength = 1;
    t.falloff = 0;
    applyDab(canvas->activeStack(), t, {{170, 130}, {0, 0}, {0, 0}}, canvas->stencils());
    const ChangeSet& c = canvas->step();
    ASSERT_EQ(c.updatedLines.size(), 1u);
    const Line& l = line(id);
    // The points near the attractor moved toward it (down); the ends stayed.
    EXPECT_GT(l.points[10].y, 100.5f);
    EXPECT_EQ(l.points[0].y, 100);
    EXPECT_EQ(l.points[l.count - 1].y, 100);
    EXPECT_TRUE(c.updatedLines[0].masks[10] & kFieldPosition);
    EXPECT_FALSE(c.updatedLines[0].points & 1ull) << "the first point did not move";
}

TEST_F(LineFixture, LineErasedWholeByTheEraserOverPartOfIt) {
    const uint32_t keep = drawLine(50, 290, 300, 2);
    const uint32_t id = drawLine(50, 290, 100);
    ToolSettings t;
    t.tool = ToolKind::Eraser;
    t.radius = 15;
    t.strength = 1;
    t.falloff = 0;
    t.eraseProbability = 1;
    applyDab(canvas->activeStack(), t, {{60, 100}, {0, 0}, {0, 0}}, canvas->stencils());
    const ChangeSet& c = canvas->step();
    ASSERT_EQ(c.removedLines.size(), 1u);
    EXPECT_EQ(c.removedLines[0], id);
    EXPECT_EQ(canvas->activeLayer().lines.find(id), nullptr);
    EXPECT_NE(canvas->activeLayer().lines.find(keep), nullptr);
}

TEST_F(LineFixture, LineUndoAndRedo) {
    canvas->enableUndo();
    const uint64_t empty = canvas->contentHash();
    const uint32_t id = drawLine(50, 290, 100);
    const uint64_t drawn = canvas->contentHash();
    ASSERT_TRUE(canvas->undo());
    const ChangeSet& undone = canvas->step();
    EXPECT_EQ(canvas->contentHash(), empty);
    ASSERT_EQ(undone.removedLines.size(), 1u);
    EXPECT_EQ(undone.removedLines[0], id);
    ASSERT_TRUE(canvas->redo());
    const ChangeSet& redone = canvas->step();
    EXPECT_EQ(canvas->contentHash(), drawn);
    ASSERT_EQ(redone.createdLines.size(), 1u);
    EXPECT_EQ(redone.createdLines[0].id, id);
    EXPECT_EQ(redone.createdLines[0].count, line(id).count);
}

TEST_F(LineFixture, LineUndoOfABendGivesTheStraightLineBack) {
    const uint32_t id = drawLine(50, 290, 100);
    canvas->enableUndo();
    const Line straight = line(id);
    ToolSettings t;
    t.tool = ToolKind::Motion;
    t.motionMode = MotionMode::Attract;
    t.motionStep = 4;
    t.radius = 40;
    t.strength = 1;
    canvas->parameters().users[0] = t;
    contacts.down(9, {170, 130}); // a gesture: one record for the bend
    canvas->step();
    contacts.up(9);
    canvas->step();
    ASSERT_NE(line(id).points[10].y, straight.points[10].y);
    ASSERT_TRUE(canvas->undo());
    const ChangeSet& c = canvas->step();
    EXPECT_EQ(line(id).points[10].y, straight.points[10].y);
    ASSERT_EQ(c.updatedLines.size(), 1u);
    EXPECT_EQ(c.updatedLines[0].state.points[10].y, straight.points[10].y);
}

TEST(LineDocument, LinesSurviveSaveAndLoad) {
    test::TempDir dir;
    auto c = test::smallCanvas(400, 300, 0.5f, 7);
    ContactTools contacts(*c);
    c->parameters().users[0].tool = ToolKind::Line;
    c->parameters().users[0].createTexture = 2;
    contacts.down(1, {20, 20});
    contacts.move(1, {380, 280});
    c->step();
    saveDocument(*c, dir / "doc");
    auto back = loadDocument(dir / "doc");
    EXPECT_EQ(back->stateHash(), c->stateHash());
    ASSERT_EQ(back->activeLayer().lines.size(), 1u);
    EXPECT_EQ(back->activeLayer().lines.lines()[0], c->activeLayer().lines.lines()[0]);
    EXPECT_EQ(back->activeLayer().lines.lines()[0].texture, 2);
}

TEST(LineDocument, VersionOneDocumentStillOpens) {
    // Saved by the build before lines (tests/data/document_v1: tiny_session.json's end).
    auto c = loadDocument(test::sourceDir() / "tests/data/document_v1");
    ASSERT_EQ(c->layers().size(), 1u);
    EXPECT_EQ(c->activeLayer().primitives.liveCount(), 228u);
    EXPECT_TRUE(c->activeLayer().lines.empty());
    EXPECT_EQ(c->config().lineSpacing, CanvasConfig{}.lineSpacing);
    c->step();
}

TEST(LineDocument, CorruptLineTableIsNamed) {
    test::TempDir dir;
    auto c = test::smallCanvas(400, 300, 0.5f, 7);
    c->beginLine(0, {10, 10});
    c->extendLine(c->activeLayer().lines.lines()[0].id, 0, {30, 10});
    saveDocument(*c, dir / "doc");
    const auto file = dir / "doc" / "layer-1.lines";
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x7f');
    f.close();
    try {
        loadDocument(dir / "doc");
        FAIL() << "a corrupt line table loaded";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("layer-1.lines"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
}

TEST(LineTable, RejectsBadCountsAndOrder) {
    Line a;
    a.id = 5;
    a.count = 2;
    Line b = a;
    b.id = 4;
    std::vector<Line> out;
    std::string why;
    const Line order[] = {a, b};
    EXPECT_FALSE(decodeLineTable(encodeLineTable(order), out, why));
    EXPECT_NE(why.find("increasing id"), std::string::npos) << why;
    a.points[1].x = std::nanf("");
    const Line nan[] = {a};
    EXPECT_FALSE(decodeLineTable(encodeLineTable(nan), out, why));
    EXPECT_NE(why.find("non-finite"), std::string::npos) << why;
    EXPECT_TRUE(out.empty());
    a.points[1].x = 3;
    const Line good[] = {a};
    EXPECT_TRUE(decodeLineTable(encodeLineTable(good), out, why)) << why;
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].points[1].x, 3);
}

} // namespace
} // namespace npr
