// The step: motion, erase dice, resampling only dirty tiles, create density, determinism.
#include "canvas/batch_sampler.h"
#include "canvas/canvas.h"
#include "canvas/primitive_sampler.h"
#include "color/ryb.h"
#include "test_util.h"
#include "tools/contact_tools.h"
#include "tools/create_tool.h"
#include "tools/dab.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace npr {
namespace {

const Primitive* findById(const Canvas& c, uint32_t id) {
    return c.activeLayer().primitives.find(id);
}

struct StepFixture : ::testing::Test {
    std::unique_ptr<Canvas> canvas = test::smallCanvas(512, 384, 1.0f);
    ToolSettings tool;
    uint32_t place(float x, float y) {
        return canvas->createPrimitive(PrimitiveKind::Dot, 0, x, y);
    }
    /// A record every `step` pixels from `from` up to (not at) `to`, row by row.
    void placeGrid(glm::vec2 from, glm::vec2 to, float step) {
        for (float y = from.y; y < to.y; y += step)
            for (float x = from.x; x < to.x; x += step)
                place(x, y);
    }
    void dab(glm::vec2 at, glm::vec2 dir = {0, 0}, glm::vec2 delta = {0, 0}) {
        applyDab(canvas->activeStack(), tool, {at, dir, delta}, canvas->stencils());
    }
    /// A motion tool of the given mode; hard-edged and at full strength unless told otherwise.
    void motion(MotionMode mode, float step, float radius, float strength = 1.0f,
                float falloff = 0.0f) {
        tool.tool = ToolKind::Motion;
        tool.motionMode = mode;
        tool.motionStep = step;
        tool.radius = radius;
        tool.strength = strength;
        tool.falloff = falloff;
    }
};

TEST_F(StepFixture, AttractionMovesTowardTheToolByTheStep) {
    const uint32_t a = place(230.5f, 200.5f); // 30 px right of the tool
    const uint32_t b = place(200.5f, 180.5f); // 20 px above
    canvas->step();
    motion(MotionMode::Attract, 3.0f, 60);
    dab({200.5f, 200.5f});
    canvas->step();
    EXPECT_NEAR(findById(*canvas, a)->x, 227.5f, 1e-3f);
    EXPECT_NEAR(findById(*canvas, a)->y, 200.5f, 1e-3f);
    EXPECT_NEAR(findById(*canvas, b)->x, 200.5f, 1e-3f);
    EXPECT_NEAR(findById(*canvas, b)->y, 183.5f, 1e-3f);
}

TEST_F(StepFixture, AttractionScalesWithTheAttenuatedWeight) {
    const uint32_t a = place(220.5f, 200.5f);
    canvas->step();
    motion(MotionMode::Attract, 4.0f, 40, 0.5f, 1.0f); // w(20/40) = 0.5 * (1 - 0.25)
    dab({200.5f, 200.5f});
    canvas->step();
    EXPECT_NEAR(findById(*canvas, a)->x, 220.5f - 4.0f * 0.5f * 0.75f, 1e-3f);
}

TEST_F(StepFixture, RepulsionMovesAway) {
    const uint32_t a = place(230.5f, 200.5f);
    canvas->step();
    motion(MotionMode::Repel, 5.0f, 60);
    dab({200.5f, 200.5f});
    const ChangeSet& c = canvas->step();
    EXPECT_NEAR(findById(*canvas, a)->x, 235.5f, 1e-3f);
    ASSERT_EQ(c.updated.size(), 1u);
    EXPECT_TRUE(c.updated[0].mask & kFieldPosition);
}

TEST_F(StepFixture, MotionFollowsTheTool) {
    const uint32_t a = place(100.5f, 100.5f);
    canvas->step();
    motion(MotionMode::Follow, 0.0f, 30);
    dab({100.5f, 100.5f}, {1, 0}, {6, -2});
    canvas->step();
    EXPECT_NEAR(findById(*canvas, a)->x, 106.5f, 1e-3f);
    EXPECT_NEAR(findById(*canvas, a)->y, 98.5f, 1e-3f);
}

/// After a step: erase and motion zero everywhere, and no tile of any buffer dirty.
void expectInstantaneousZero(const BufferStack& s) {
    for (const HalfVec2 m : s.motion.cells())
        ASSERT_EQ(glm::vec2(m), glm::vec2(0));
    for (const Half e : s.erase.cells())
        ASSERT_EQ(float(e), 0.0f);
    for (int t = 0; t < s.geometry().tileCount(); ++t)
        ASSERT_FALSE(s.tileDirty(t) || s.erase.tileDirty(t) || s.motion.tileDirty(t)) << t;
}

TEST_F(StepFixture, InstantaneousBuffersAreZeroAfterAStep) {
    place(100, 100);
    tool.tool = ToolKind::Motion;
    tool.motionMode = MotionMode::Repel;
    tool.radius = 50;
    dab({100, 100});
    tool.tool = ToolKind::Eraser;
    tool.eraseProbability = 0.0001f;
    dab({300, 300});
    BufferStack& s = canvas->activeStack();
    ASSERT_GT(glm::length(glm::vec2(s.motion.at(120, 100))), 0.0f);
    canvas->step();
    expectInstantaneousZero(s);
}

/// Over dense tiles (each copied as a block, or with its neighbours as a band), a step
/// zeroes the instantaneous buffers where they hold values, and where they were only marked.
TEST(Step, InstantaneousBuffersAreZeroAfterAStepOverDenseTiles) {
    auto canvas = test::smallCanvas(320, 96, 1.0f); // 20 x 6 tiles
    for (int y = 0; y < 96; y += 3)
        for (int x = 0; x < 320; x += 3) // 36 records a tile: dense
            canvas->createPrimitive(PrimitiveKind::Dot, 0, float(x) + 0.5f, float(y) + 0.5f);
    canvas->step();
    BufferStack& s = canvas->activeStack();
    // First everything marked (whole tile rows: bands), then the dabs' few tiles (blocks).
    for (const bool everything : {true, false}) {
        SCOPED_TRACE(everything ? "bands" : "blocks");
        ToolSettings tool;
        tool.tool = ToolKind::Motion;
        tool.motionMode = MotionMode::Repel;
        tool.radius = 12;
        applyDab(s, tool, {{100, 40}, {0, 0}, {0, 0}}, canvas->stencils());
        tool.tool = ToolKind::Eraser;
        tool.eraseProbability = 0.0001f;
        applyDab(s, tool, {{250, 60}, {0, 0}, {0, 0}}, canvas->stencils());
        if (everything) { // every other tile's erase and motion marked, and zero
            s.markAllDirty();
            s.erase.markAllDirty();
            s.motion.markAllDirty();
        } else
            s.erase.markTileDirty(5); // marked, and zero
        ASSERT_GT(glm::length(glm::vec2(s.motion.at(108, 40))), 0.0f);
        ASSERT_GT(float(s.erase.at(250, 60)), 0.0f);
        canvas->step();
        expectInstantaneousZero(s);
    }
}

TEST_F(StepFixture, MovedPrimitivesChangeTile) {
    const uint32_t a = place(30.5f, 30.5f);
    canvas->step();
    motion(MotionMode::Follow, 0.0f, 20);
    dab({30.5f, 30.5f}, {1, 0}, {40, 0});
    canvas->step();
    const auto& store = canvas->activeLayer().primitives;
    const int tile = store.geometry().tileAt(70.5f, 30.5f);
    bool found = false;
    for (const Primitive& p : store.tile(tile))
        found |= p.id == a;
    EXPECT_TRUE(found);
    EXPECT_TRUE(store.tile(store.geometry().tileAt(30.5f, 30.5f)).empty());
}

TEST_F(StepFixture, EraserOfOneRemovesEverythingInsideAndNothingOutside) {
    // A grid of primitives every 4 px; the eraser's radius is 50 px around (256, 192).
    std::vector<std::pair<uint32_t, float>> placed;
    for (float y = 2; y < 384; y += 4)
        for (float x = 2; x < 512; x += 4)
            placed.push_back({place(x, y), std::hypot(x - 256.5f, y - 192.5f)});
    canvas->step();
    tool.tool = ToolKind::Eraser;
    tool.eraseProbability = 1.0f;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.radius = 50;
    dab({256.5f, 192.5f});
    const ChangeSet& c = canvas->step();
    size_t inside = 0;
    for (auto [id, d] : placed) {
        // Within 1.5 buffer cells of the rim a bilinear sample mixes inside and outside cells.
        if (d < 48.5f) {
            EXPECT_EQ(findById(*canvas, id), nullptr) << "inside at " << d;
            ++inside;
        } else if (d > 51.5f) {
            EXPECT_NE(findById(*canvas, id), nullptr) << "outside at " << d;
        }
    }
    EXPECT_GT(inside, 400u);
    EXPECT_GE(c.removed.size(), inside);
}

TEST_F(StepFixture, EraserOfOneHalfRemovesAboutHalf) {
    std::vector<uint32_t> ids;
    for (float y = 100; y < 280; y += 3)
        for (float x = 160; x < 350; x += 3)
            if (std::hypot(x - 256, y - 192) < 80)
                ids.push_back(place(x, y));
    canvas->step();
    tool.tool = ToolKind::Eraser;
    tool.eraseProbability = 0.5f;
    tool.strength = 1.0f;
    tool.falloff = 0;
    tool.radius = 90;
    dab({256, 192});
    const ChangeSet& c = canvas->step();
    const double n = double(ids.size()), removed = double(c.removed.size());
    // Binomial(n, 0.5): mean n/2, standard deviation sqrt(n)/2; allow 4 sigma.
    EXPECT_NEAR(removed, n / 2, 4 * std::sqrt(n) / 2) << n;
    EXPECT_GT(n, 1500);
}

TEST_F(StepFixture, StepRevisitsOnlyDirtyTiles) {
    placeGrid({5, 5}, {512, 384}, 10);
    canvas->step();
    const ChangeSet& idle = canvas->step();
    EXPECT_EQ(idle.visited, 0u);
    EXPECT_TRUE(idle.updated.empty());
    tool.tool = ToolKind::Colour;
    tool.radius = 20;
    tool.strength = 1;
    dab({100, 100});
    const ChangeSet& c = canvas->step();
    EXPECT_GT(c.visited, 0u);
    EXPECT_LT(c.visited, 200u); // a few tiles, not the 1971 primitives
    EXPECT_FALSE(c.updated.empty());
    for (const PrimitiveUpdate& u : c.updated) {
        const Primitive& p = u.state;
        EXPECT_LT(std::hypot(p.x - 100, p.y - 100), 22.0f);
        EXPECT_EQ(u.mask, kFieldColour);
    }
}

/// Marking everything dirty (as an opened document does) makes every primitive sample the
/// persistent buffers again, and marks no tile of erase or motion, which hold zeros between
/// steps: a step over a million primitives would read them only to find zeros. What a tool
/// wrote there before is still marked and still acts.
TEST_F(StepFixture, MarkingEverythingDirtyRevisitsEveryPrimitiveButNoZeroInstantaneousTile) {
    uint32_t count = 0;
    for (float y = 5; y < 384; y += 10)
        for (float x = 5; x < 512; x += 10)
            place(x, y), ++count;
    canvas->step();
    const uint32_t erased = place(300.5f, 200.5f);
    ++count;
    canvas->step();
    tool.tool = ToolKind::Eraser;
    tool.eraseProbability = 1;
    tool.radius = 3;
    dab({300.5f, 200.5f});
    BufferStack& s = canvas->activeStack();
    s.markAllDirty();
    const BufferGeometry& g = s.geometry();
    int eraseMarked = 0;
    for (int t = 0; t < g.tileCount(); ++t) {
        ASSERT_TRUE(s.colour.tileDirty(t) && s.size.tileDirty(t) && s.orientation.tileDirty(t) &&
                    s.shape.tileDirty(t))
            << t;
        ASSERT_FALSE(s.motion.tileDirty(t)) << t;
        eraseMarked += s.erase.tileDirty(t);
    }
    EXPECT_TRUE(s.erase.tileDirty(g.tileAt(300.5f, 200.5f)));
    EXPECT_LE(eraseMarked, 4); // the dab's tile and its neighbours within a cell of it
    const ChangeSet& c = canvas->step();
    EXPECT_EQ(c.visited, count);
    EXPECT_EQ(c.removed, std::vector<uint32_t>{erased});
    expectInstantaneousZero(s);
}

TEST_F(StepFixture, CreatedPrimitivesTakeTheirPropertiesFromTheBuffers) {
    BufferStack& s = canvas->activeStack();
    tool.tool = ToolKind::Size;
    tool.sizeMode = SizeMode::Set;
    tool.sizeAmount = 40;
    tool.strength = 1;
    tool.falloff = 0;
    tool.radius = 30;
    dab({200, 200});
    tool.tool = ToolKind::Colour;
    tool.colour = {0, 0, 1};
    dab({200, 200});
    canvas->step();
    const uint32_t id = place(200, 200);
    const Primitive& p = *findById(*canvas, id);
    EXPECT_FLOAT_EQ(p.size, 40);
    const glm::vec3 blue = rybToRgb({0, 0, 1});
    EXPECT_EQ(p.rgba, packRgba(blue.x, blue.y, blue.z, 1.0f));
    EXPECT_NE(s.size.at(10, 10), 40.0f);
    const ChangeSet& c = canvas->step();
    ASSERT_EQ(c.created.size(), 1u);
    EXPECT_TRUE(c.updated.empty());
}

TEST_F(StepFixture, CreateReachesTheRequestedDensity) {
    auto big = test::smallCanvas(1200, 900, 0.5f);
    ToolSettings create;
    create.tool = ToolKind::Create;
    create.createKind = PrimitiveKind::Stroke;
    create.radius = 60;
    create.density = 25; // per 100x100
    big->parameters().users[0] = create;
    ContactTools contacts(*big);
    // Sweep back and forth over the middle of the canvas, rows 40 px apart.
    contacts.down(1, {100, 100});
    for (int row = 0; row <= 17; ++row) {
        const float y = 100 + 40.0f * float(row);
        contacts.move(1, {row % 2 ? 100.0f : 1100.0f, y});
        contacts.move(1, {row % 2 ? 100.0f : 1100.0f, y + 40});
    }
    contacts.up(1);
    big->step();
    // Count in the interior, away from the sweep's edges.
    size_t n = 0;
    for (const Primitive& p : big->activeLayer().primitives.liveRecords())
        n += p.x >= 250 && p.x < 950 && p.y >= 250 && p.y < 700;
    const double density = double(n) / (700.0 * 450.0 / 10000.0);
    EXPECT_NEAR(density, 25.0, 2.5);
}

TEST_F(StepFixture, SpacingKeepsPrimitivesApart) {
    tool.tool = ToolKind::Create;
    tool.radius = 80;
    tool.density = 200;
    tool.spacing = 12;
    applyCreate(*canvas, tool, {256, 192});
    applyCreate(*canvas, tool, {256, 192});
    auto live = canvas->activeLayer().primitives.liveRecords();
    ASSERT_GT(live.size(), 20u);
    for (size_t i = 0; i < live.size(); ++i)
        for (size_t j = i + 1; j < live.size(); ++j)
            ASSERT_GE(std::hypot(live[i].x - live[j].x, live[i].y - live[j].y), 12.0f);
}

/// A scripted little painting: create, colour, orientation, motion and erase, two contacts.
uint64_t paint(uint64_t seed) {
    auto c = test::smallCanvas(640, 480, 0.5f, seed);
    ContactTools contacts(*c);
    ToolSettings create;
    create.tool = ToolKind::Create;
    create.radius = 50;
    create.density = 30;
    ToolSettings colour;
    colour.tool = ToolKind::Colour;
    colour.colour = {0.2f, 0.7f, 0.1f};
    colour.radius = 70;
    ToolSettings swirl;
    swirl.tool = ToolKind::Orientation;
    swirl.orientationMode = OrientationMode::Circular;
    swirl.radius = 120;
    ToolSettings erase;
    erase.tool = ToolKind::Eraser;
    erase.eraseProbability = 0.3f;
    erase.radius = 60;
    ToolSettings push;
    push.tool = ToolKind::Motion;
    push.motionMode = MotionMode::Repel;
    push.radius = 80;
    c->parameters().users[0] = create;
    c->parameters().users[1] = colour;
    contacts.down(1, {50, 50}, 0);
    contacts.down(2, {600, 400}, 1);
    for (int f = 0; f < 60; ++f) {
        contacts.move(1, {50 + 9.0f * float(f), 50 + 6.0f * float(f)});
        contacts.move(2, {600 - 8.0f * float(f), 400 - 3.0f * float(f)});
        if (f == 30)
            c->parameters().users[1] = swirl;
        if (f == 40)
            c->parameters().users[0] = erase;
        if (f == 50)
            c->parameters().users[0] = push;
        c->step();
    }
    return c->stateHash();
}

/// A canvas painted by the first four tools (every persistent buffer varies), for the
/// batch sampler's tests.
std::unique_ptr<Canvas> paintedByFourTools() {
    auto c = test::smallCanvas(640, 480, 0.5f);
    ToolSettings t;
    t.radius = 200;
    for (int i = 0; i < 4; ++i) {
        t.tool = ToolKind(i);
        t.orientationMode = OrientationMode::Circular;
        t.colour = {0.3f, 0.8f, 0.1f};
        applyDab(c->activeStack(), t, {{320.0f + 40.0f * float(i), 240}, {1, 0}, {0, 0}},
                 c->stencils());
    }
    return c;
}

/// 333 records on a diagonal across that canvas, with their own ids.
std::vector<Primitive> diagonalRecords() {
    std::vector<Primitive> ps(333);
    for (size_t i = 0; i < ps.size(); ++i) {
        ps[i].id = uint32_t(i * 7 + 1);
        ps[i].x = 17.3f + 1.91f * float(i);
        ps[i].y = 9.1f + 1.37f * float(i);
    }
    return ps;
}

LayerDefaults jittered() {
    LayerDefaults d;
    d.angleJitter = 0.2f;
    d.sizeJitter = 0.3f;
    return d;
}

TEST(StepFields, EachToolLeavesEveryPrimitiveAsAFreshSampleWouldSetIt) {
    // Sparse primitives (a few a tile, the tap-by-tap path) under dabs of one buffer's tool
    // at a time: the step reads only the fields of the buffers written, and must still leave
    // every record as sampling all of them would, and change only what the tool writes.
    for (const LayerDefaults& d : {LayerDefaults{}, jittered()}) {
        CanvasConfig config;
        config.width = 640, config.height = 480;
        Canvas c(config);
        c.addLayer("layer", d, true);
        for (float y = 3; y < 480; y += 11)
            for (float x = 7; x < 640; x += 13)
                c.createPrimitive(PrimitiveKind::Stroke, 0, x, y);
        c.step();
        const uint8_t writes[] = {kFieldColour, kFieldSize, kFieldAngle, kFieldShape};
        for (int round = 0; round < 8; ++round) {
            ToolSettings t;
            t.tool = ToolKind(round % 4);
            t.radius = 60;
            t.orientationMode = OrientationMode::Circular;
            t.sizeMode = SizeMode::Set;
            t.sizeAmount = 10.0f + float(round);
            t.shapeTarget = 0.1f * float(round);
            t.colour = {0.1f * float(round), 0.7f, 0.2f};
            applyDab(c.activeStack(), t, {{90.0f + 70.0f * float(round), 200}, {1, 0}, {0, 0}},
                     c.stencils());
            const ChangeSet& changes = c.step();
            SCOPED_TRACE(testing::Message() << "round " << round << ", tool " << round % 4);
            ASSERT_FALSE(changes.updated.empty());
            for (const PrimitiveUpdate& u : changes.updated)
                ASSERT_EQ(u.mask, writes[round % 4]) << "primitive " << u.state.id;
            c.activeLayer().primitives.forEach([&](const Primitive& p) {
                Primitive fresh = p;
                ASSERT_EQ(samplePrimitive(c.activeStack(), d, fresh), 0)
                    << "primitive " << p.id << " at " << p.x << ", " << p.y;
            });
        }
    }
}

/// 1 for each cell of the stack within a cell of one whose persistent channels differ from
/// `before` (BufferStack::toInterleaved's layout), else 0.
std::vector<int> cellsNearWrites(const BufferStack& s, const std::vector<float>& before) {
    std::vector<float> now;
    s.toInterleaved(now);
    const BufferGeometry& g = s.geometry();
    constexpr size_t k = BufferStack::kChannelCount;
    std::vector<int> near(g.cellCount(), 0);
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            const size_t i = (size_t(y) * size_t(g.width) + size_t(x)) * k;
            if (std::equal(now.begin() + long(i), now.begin() + long(i + k),
                           before.begin() + long(i)))
                continue;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (x + dx >= 0 && x + dx < g.width && y + dy >= 0 && y + dy < g.height)
                        near[size_t(y + dy) * size_t(g.width) + size_t(x + dx)] = 1;
        }
    return near;
}

TEST_F(StepFixture, ADabRevisitsTheRecordsWithinACellOfItsCellsNotItsWholeTiles) {
    // Records a few cells apart in the tiles around a tile corner; a small dab on the corner
    // writes a few cells of four tiles. At 3.5 px apart a tile holds fewer records than a
    // block needs (kTileBlockMinimum); at 2.5 px, about 41, which one buffer's dab still
    // leaves to the sparse batch (kFewFieldsDenseMinimum). Each of the four tools that write
    // one buffer.
    for (const float spacing : {3.5f, 2.5f})
        for (const ToolKind kind :
             {ToolKind::Colour, ToolKind::Size, ToolKind::Orientation, ToolKind::Shape}) {
            SCOPED_TRACE(testing::Message() << toString(kind) << ", " << spacing << " px apart");
            canvas = test::smallCanvas(512, 384, 1.0f);
            placeGrid({40.375f, 40.125f}, {88, 88}, spacing);
            canvas->step();
            const BufferStack& s = canvas->activeStack();
            std::vector<float> before;
            s.toInterleaved(before);
            tool = ToolSettings{};
            tool.tool = kind;
            tool.radius = 3;
            tool.strength = 1;
            tool.sizeMode = SizeMode::Set;
            tool.sizeAmount = 30;
            tool.shapeTarget = 0.8f;
            tool.orientationMode = OrientationMode::Circular;
            tool.colour = {0.1f, 0.9f, 0.4f};
            dab({64, 64});
            // The records within a cell of a written cell (their bilinear taps reach it), and
            // those anywhere in a tile the dab marked.
            const std::vector<int> near = cellsNearWrites(s, before);
            const BufferGeometry& g = s.geometry();
            uint32_t nearWritten = 0, inMarkedTiles = 0;
            canvas->activeLayer().primitives.forEach([&](const Primitive& p) {
                nearWritten += uint32_t(near[g.cellAt(p.x, p.y)]);
                inMarkedTiles += uint32_t(s.tileDirty(g.tileAt(p.x, p.y)));
            });
            ASSERT_GT(nearWritten, 0u);
            const ChangeSet& c = canvas->step();
            EXPECT_GE(c.visited, nearWritten);
            EXPECT_LT(c.visited, inMarkedTiles / 2) << "the marked tiles hold " << inMarkedTiles;
            EXPECT_FALSE(c.updated.empty());
            canvas->activeLayer().primitives.forEach([&](const Primitive& p) {
                Primitive fresh = p;
                ASSERT_EQ(samplePrimitive(s, canvas->activeLayer().defaults, fresh), 0)
                    << "primitive " << p.id << " at " << p.x << ", " << p.y;
            });
        }
}

TEST(StepFields, SmallDabsOfEveryToolAtTileCornersLeaveEveryRecordFresh) {
    // The step revisits only the records within a cell of the cells a dab marked: small dabs
    // of every tool that writes the persistent buffers, at tile corners and edges and on the
    // canvas's edge, must still leave every record as a fresh sample of the buffers sets it.
    auto c = test::smallCanvas(256, 160, 0.5f);
    for (float y = 0.3f; y < 160; y += 3.7f)
        for (float x = 0.6f; x < 256; x += 3.1f)
            c->createPrimitive(PrimitiveKind::Dot, 0, x, y);
    c->step();
    const ToolKind tools[] = {ToolKind::Colour, ToolKind::Size, ToolKind::Orientation,
                              ToolKind::Shape,  ToolKind::Blur, ToolKind::Sharpen,
                              ToolKind::Smear};
    const glm::vec2 places[] = {{64, 64}, {63, 33}, {96.5f, 31}, {0.5f, 80}, {255, 159}, {130, 1}};
    int round = 0;
    for (const ToolKind kind : tools)
        for (const glm::vec2 at : places)
            for (const float radius : {1.5f, 3.0f, 7.0f}) {
                ToolSettings t;
                t.tool = kind;
                t.radius = radius;
                t.strength = 1;
                t.falloff = 0;
                t.buffer = ProcessBuffer::All;
                t.orientationMode = OrientationMode::Circular;
                t.sizeMode = SizeMode::Set;
                t.sizeAmount = 4.0f + float(round % 9);
                t.shapeTarget = 0.1f * float(round % 10);
                t.colour = {0.1f * float(round % 10), 0.6f, 0.3f};
                const glm::vec2 drag{3, 2};
                applyDab(c->activeStack(), t, {at, {1, 0}, drag}, c->stencils());
                c->step();
                ++round;
                SCOPED_TRACE(testing::Message() << toString(kind) << " at " << at.x << ", " << at.y
                                                << ", radius " << radius);
                c->activeLayer().primitives.forEach([&](const Primitive& p) {
                    Primitive fresh = p;
                    ASSERT_EQ(samplePrimitive(c->activeStack(), c->activeLayer().defaults, fresh),
                              0)
                        << "primitive " << p.id << " at " << p.x << ", " << p.y;
                });
            }
}

TEST(BatchSampler, SomeFieldsAreTheSameBitsAsAllAndTheRestIsKept) {
    auto c = paintedByFourTools();
    const LayerDefaults d = jittered();
    std::vector<Primitive> ps = diagonalRecords();
    for (Primitive& p : ps) // fields no sampler gives, so a kept field is told from a sampled one
        p.size = -1, p.angle = -2, p.shape = -3, p.rgba = 0x01020304;
    const auto n = uint32_t(ps.size());
    std::vector<float> size(n), angle(n), shape(n), someSize(n), someAngle(n), someShape(n);
    std::vector<uint32_t> rgba(n), someRgba(n);
    for (const LayerDefaults& defaults : {LayerDefaults{}, d}) {
        sampleBatch(c->activeStack(), defaults, ps.data(), n,
                    {size.data(), angle.data(), shape.data(), rgba.data()});
        for (uint8_t fields = 1; fields < 16; ++fields) {
            const uint8_t mask = uint8_t(fields << 1); // kFieldSize .. kFieldColour
            sampleSome(c->activeStack(), defaults, ps.data(), n,
                       {someSize.data(), someAngle.data(), someShape.data(), someRgba.data()},
                       mask);
            for (uint32_t i = 0; i < n; ++i) {
                const Primitive& p = ps[i];
                const float wantSize = mask & kFieldSize ? size[i] : p.size;
                const float wantAngle = mask & kFieldAngle ? angle[i] : p.angle;
                const float wantShape = mask & kFieldShape ? shape[i] : p.shape;
                ASSERT_EQ(std::memcmp(&wantSize, &someSize[i], 4), 0) << int(mask) << " " << i;
                ASSERT_EQ(std::memcmp(&wantAngle, &someAngle[i], 4), 0) << int(mask) << " " << i;
                ASSERT_EQ(std::memcmp(&wantShape, &someShape[i], 4), 0) << int(mask) << " " << i;
                ASSERT_EQ(someRgba[i], mask & kFieldColour ? rgba[i] : p.rgba)
                    << int(mask) << " " << i;
            }
        }
    }
}

TEST(Determinism, SameSessionSameHash) {
    const uint64_t a = paint(7), b = paint(7), other = paint(8);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, other); // the seed matters (erase dice and create placement)
}

TEST(BatchSampler, WithAndWithoutTheInstantaneousBuffersTheSameBits) {
    // sampleBatch with and without erase and motion: records everywhere, the buffer's edges
    // and its last cell among them, in batches of every length (the vector body and the
    // remainder): the same bits.
    auto c = paintedByFourTools();
    const BufferStack& s = c->activeStack();
    std::vector<Primitive> ps = diagonalRecords();
    for (float y : {0.0f, 1.3f, 240.0f, 478.9f, 479.99f, 480.0f})
        for (float x : {0.0f, 0.7f, 320.0f, 638.6f, 639.99f, 640.0f}) {
            ps.push_back({});
            ps.back().x = x, ps.back().y = y, ps.back().id = uint32_t(ps.size() * 3);
        }
    const auto n = uint32_t(ps.size());
    std::vector<float> size(n), angle(n), shape(n), wantSize(n), wantAngle(n), wantShape(n);
    std::vector<float> erase(n), mx(n), my(n);
    std::vector<uint32_t> rgba(n), wantRgba(n);
    for (const LayerDefaults& d : {LayerDefaults{}, jittered()}) {
        sampleBatch(s, d, ps.data(), n,
                    {wantSize.data(), wantAngle.data(), wantShape.data(), wantRgba.data()},
                    {erase.data(), mx.data(), my.data()});
        for (const uint32_t from : {0u, 5u, 200u, n - 1}) { // the last one alone, at the end
            const uint32_t m = n - from;
            sampleBatch(
                s, d, ps.data() + from, m,
                {size.data() + from, angle.data() + from, shape.data() + from, rgba.data() + from});
            for (uint32_t i = from; i < n; ++i) {
                ASSERT_EQ(std::memcmp(&size[i], &wantSize[i], 4), 0) << i;
                ASSERT_EQ(std::memcmp(&angle[i], &wantAngle[i], 4), 0) << i;
                ASSERT_EQ(std::memcmp(&shape[i], &wantShape[i], 4), 0) << i;
                ASSERT_EQ(rgba[i], wantRgba[i]) << i;
            }
        }
    }
}

TEST(BatchSampler, ReadsWhatTheBuffersSampleReadsToTheLastCell) {
    // Each field from the bilinear sample Buffer::sample takes at the record (jittered as the
    // layer says), at the buffer's
    // edges and its last cells too (there the sampler loads a cell's colour on its own rather
    // than with the next cell's first channel), with cells of their own values.
    auto c = paintedByFourTools();
    BufferStack& s = c->activeStack();
    const size_t last = s.geometry().cellCount() - 1;
    s.colour.cells()[last] = {0.9f, 0.1f, 0.4f};
    s.colour.cells()[last - 1] = {0.2f, 0.7f, 0.6f};
    s.size.cells()[last] = 37.0f;
    s.orientation.cells()[last] = {-0.3f, 0.8f};
    s.shape.cells()[last - 1] = 0.85f;
    std::vector<Primitive> ps = diagonalRecords();
    for (float y : {0.0f, 240.0f, 479.0f, 479.99f, 480.0f})
        for (float x : {0.0f, 320.0f, 638.6f, 639.0f, 639.99f, 640.0f}) {
            ps.push_back({});
            ps.back().x = x, ps.back().y = y, ps.back().id = uint32_t(ps.size());
        }
    const auto n = uint32_t(ps.size());
    std::vector<float> size(n), angle(n), shape(n);
    std::vector<uint32_t> rgba(n);
    const LayerDefaults d = jittered();
    sampleBatch(s, d, ps.data(), n, {size.data(), angle.data(), shape.data(), rgba.data()});
    int atLastCell = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const float x = ps[i].x, y = ps[i].y;
        const BilinearTaps t = BilinearTaps::at(s.geometry(), x, y);
        atLastCell += t.i00 == last; // clamped: every tap there
        const float wantSize = s.size.sample(t) * (1.0f + d.sizeJitter * idJitter(ps[i].id, 1));
        ASSERT_EQ(std::memcmp(&size[i], &wantSize, 4), 0) << x << ", " << y;
        const float wantShape = std::clamp(s.shape.sample(t), 0.0f, 1.0f);
        ASSERT_EQ(std::memcmp(&shape[i], &wantShape, 4), 0) << x << ", " << y;
        const glm::vec2 o = s.orientation.sample(t);
        if (glm::dot(o, o) > 1e-12f) {
            const float wantAngle = fastAtan2(o.y, o.x) + d.angleJitter * idJitter(ps[i].id, 2);
            ASSERT_EQ(std::memcmp(&angle[i], &wantAngle, 4), 0) << x << ", " << y;
        }
        const glm::vec3 rgb = rybToRgb(glm::clamp(s.colour.sample(t), 0.0f, 1.0f));
        for (int k = 0; k < 3; ++k) {
            const int want = int(std::clamp(rgb[k], 0.0f, 1.0f) * 255.0f + 0.5f);
            EXPECT_NEAR(int(rgba[i] >> (8 * k) & 0xffu), want, 1) << x << ", " << y << " " << k;
        }
    }
    EXPECT_GT(atLastCell, 0);
    // Colour alone (sampleSome: the colour load's fourth lane is not overwritten by size
    // there), to the last cell: the bits of the whole sample, the other fields kept.
    std::vector<float> someSize(n), someAngle(n), someShape(n);
    std::vector<uint32_t> someRgba(n);
    sampleSome(s, d, ps.data(), n,
               {someSize.data(), someAngle.data(), someShape.data(), someRgba.data()},
               kFieldColour);
    for (uint32_t i = 0; i < n; ++i) {
        ASSERT_EQ(someRgba[i], rgba[i]) << ps[i].x << ", " << ps[i].y;
        ASSERT_EQ(std::memcmp(&someSize[i], &ps[i].size, 4), 0) << i;
        ASSERT_EQ(std::memcmp(&someAngle[i], &ps[i].angle, 4), 0) << i;
        ASSERT_EQ(std::memcmp(&someShape[i], &ps[i].shape, 4), 0) << i;
    }
}

TEST(BatchSampler, VectorLanesMatchSingleLanes) {
    // A long batch runs through the vector body; one at a time runs the scalar path. Both
    // must give the same bits, or a replay would depend on the batch a primitive fell in.
    auto c = paintedByFourTools();
    const LayerDefaults d = jittered();
    const std::vector<Primitive> ps = diagonalRecords();
    std::vector<float> size(ps.size()), angle(ps.size()), shape(ps.size());
    std::vector<uint32_t> rgba(ps.size());
    sampleBatch(c->activeStack(), d, ps.data(), uint32_t(ps.size()),
                {size.data(), angle.data(), shape.data(), rgba.data()});
    for (size_t i = 0; i < ps.size(); ++i) {
        float s1, a1, h1;
        uint32_t c1;
        sampleBatch(c->activeStack(), d, &ps[i], 1, {&s1, &a1, &h1, &c1});
        ASSERT_EQ(std::memcmp(&s1, &size[i], 4), 0) << i;
        ASSERT_EQ(std::memcmp(&a1, &angle[i], 4), 0) << i;
        ASSERT_EQ(std::memcmp(&h1, &shape[i], 4), 0) << i;
        ASSERT_EQ(c1, rgba[i]) << i;
    }
    // In pieces of every length up to two chunks and a half of the vector lanes' groups: the
    // last group of each piece moved back over the one before gives the same bits.
    for (uint32_t piece = 2; piece <= 160; piece += piece < 40 ? 1 : 13) {
        std::vector<float> s2(ps.size()), a2(ps.size()), h2(ps.size());
        std::vector<uint32_t> c2(ps.size());
        for (size_t a = 0; a < ps.size(); a += piece) {
            const auto m = uint32_t(std::min<size_t>(piece, ps.size() - a));
            sampleBatch(c->activeStack(), d, &ps[a], m, {&s2[a], &a2[a], &h2[a], &c2[a]});
        }
        ASSERT_EQ(std::memcmp(s2.data(), size.data(), 4 * ps.size()), 0) << piece;
        ASSERT_EQ(std::memcmp(a2.data(), angle.data(), 4 * ps.size()), 0) << piece;
        ASSERT_EQ(std::memcmp(h2.data(), shape.data(), 4 * ps.size()), 0) << piece;
        ASSERT_EQ(c2, rgba) << piece;
    }
}

TEST(FastAtan2, MatchesStd) {
    for (float a = -3.14f; a < 3.14f; a += 0.01f)
        for (float r : {0.01f, 1.0f, 300.0f}) {
            const float y = r * std::sin(a), x = r * std::cos(a);
            EXPECT_NEAR(fastAtan2(y, x), std::atan2(y, x), 2e-5f);
        }
}

} // namespace
} // namespace npr
