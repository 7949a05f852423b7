// The interface driven by scripted gestures, as a hand would: paint dragged from the wells,
// dropped on other paint, picked from a gradient; pie menus marked in one stroke and chosen
// in two touches; sliders; the rim; the layer panel; two palettes and who owns a contact.
// Each asserts the parameter buffer, the layers or the canvas afterwards.
#include "canvas/buffer_view.h"
#include "canvas/canvas.h"
#include "core/error.h"
#include "image/image_io.h"
#include "interface/interface.h"
#include "test_util.h"
#include "tools/contact_tools.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace npr {
namespace {

using namespace ui::layout;
constexpr float kPi = std::numbers::pi_v<float>;

CanvasConfig smallCanvas() {
    CanvasConfig c;
    c.width = 1600, c.height = 1200, c.bufferScale = 0.25f;
    return c;
}

struct Table {
    Canvas canvas{smallCanvas()};
    ui::Interface ui{canvas};
    ContactTools tools{canvas};
    uint32_t next = 1;
    Table() { canvas.addLayer("paint"); }

    glm::vec2 at(size_t palette, glm::vec2 local) const {
        return ui.palettes()[palette].toCanvas(local);
    }
    const ToolSettings& user(int u) const { return canvas.parameters().users[size_t(u)]; }
    /// Touch down at `from`, move in steps to `to`, lift.
    void drag(glm::vec2 from, glm::vec2 to, int steps = 8, int source = 0) {
        const uint32_t id = next++;
        ui.down(tools, source, id, from);
        for (int i = 1; i <= steps; ++i)
            ui.move(tools, source, id, from + (to - from) * (float(i) / float(steps)));
        ui.up(tools, source, id);
    }
    void tap(glm::vec2 p) { drag(p, p, 1); }
    /// A stroke through the given points, lifted at the last.
    void stroke(std::initializer_list<glm::vec2> points) {
        const uint32_t id = next++;
        auto it = points.begin();
        ui.down(tools, 0, id, *it);
        for (++it; it != points.end(); ++it)
            ui.move(tools, 0, id, *it);
        ui.up(tools, 0, id);
    }
};

/// The point at distance r from c in a menu turned by `angle`, wedge i of n.
glm::vec2 wedgePoint(glm::vec2 c, float angle, int i, int n, float r) {
    const float a = angle - kPi / 2 + float(i) * 2 * kPi / float(n);
    return c + r * glm::vec2(std::cos(a), std::sin(a));
}

void expectNear(glm::vec3 a, glm::vec3 b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Interface, DragPaintFromAWellIntoTheMixingArea) {
    Table t;
    t.ui.addPalette(0, {500, 400}, 0.0f);
    t.drag(t.at(0, ui::Palette::wellCentre(4)), t.at(0, {-150, -50})); // blue
    ASSERT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
    const ui::Blob& b = t.ui.palettes()[0].blobs[0];
    expectNear(b.colour, ui::wellColours()[4]);
    EXPECT_NEAR(b.at.x, -150, 1e-3);
    EXPECT_NEAR(b.at.y, -50, 1e-3);
    EXPECT_FALSE(b.mixed);
    expectNear(t.user(0).colour, ui::wellColours()[4]); // touching paint picks it
    EXPECT_EQ(t.tools.dabCount(), 0u) << "a gesture on the palette must not paint";

    // A touch that does not travel past the threshold only picks: nothing is placed.
    t.drag(t.at(0, ui::Palette::wellCentre(0)),
           t.at(0, ui::Palette::wellCentre(0)) + glm::vec2(3, 0));
    EXPECT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
    expectNear(t.user(0).colour, ui::wellColours()[0]);
    // Paint dropped outside the mixing area (on the sliders) is not placed.
    t.drag(t.at(0, ui::Palette::wellCentre(1)), t.at(0, {0, ui::Palette::sliderY(2)}));
    EXPECT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
}

TEST(Interface, DropOnPaintMixesInRybAndPicksFromTheGradient) {
    Table t;
    t.ui.addPalette(0, {500, 400}, 0.0f);
    t.drag(t.at(0, ui::Palette::wellCentre(0)), t.at(0, {-150, -50})); // red
    t.drag(t.at(0, ui::Palette::wellCentre(4)), t.at(0, {-145, -48})); // blue onto it
    ASSERT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
    const ui::Blob b = t.ui.palettes()[0].blobs[0];
    const glm::vec3 red = ui::wellColours()[0], blue = ui::wellColours()[4];
    const glm::vec3 mix = red + 0.5f * (blue - red); // the colour tool's blend at weight 0.5
    expectNear(b.colour, mix);
    expectNear(b.original, red);
    EXPECT_TRUE(b.mixed);
    expectNear(t.user(0).colour, mix);

    // Pick a quarter of the way along the gradient, then scrub to its right end.
    const glm::vec2 left = b.at + kGradientOffset - glm::vec2(kGradientHalf.x, 0);
    const uint32_t id = 99;
    t.ui.down(t.tools, 0, id, t.at(0, left + glm::vec2(0.25f * 2 * kGradientHalf.x, 0)));
    expectNear(t.user(0).colour, red + 0.25f * (mix - red), 1e-4f);
    t.ui.move(t.tools, 0, id, t.at(0, left + glm::vec2(2 * kGradientHalf.x + 30, 0)));
    expectNear(t.user(0).colour, mix, 1e-4f);
    t.ui.up(t.tools, 0, id);

    // Moving placed paint onto other placed paint mixes the two and leaves one.
    t.drag(t.at(0, ui::Palette::wellCentre(2)), t.at(0, {0, -50})); // yellow, elsewhere
    ASSERT_EQ(t.ui.palettes()[0].blobs.size(), 2u);
    t.drag(t.at(0, {0, -50}), t.at(0, b.at));
    ASSERT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
    expectNear(t.ui.palettes()[0].blobs[0].colour, mix + 0.5f * (ui::wellColours()[2] - mix));
    expectNear(t.ui.palettes()[0].blobs[0].original, mix);
    // Paint dragged off the palette is wiped away.
    t.drag(t.at(0, t.ui.palettes()[0].blobs[0].at), t.at(0, {0, 400}));
    EXPECT_TRUE(t.ui.palettes()[0].blobs.empty());
}

TEST(Interface, PickedColourPaintsTheCanvas) {
    Table t;
    t.ui.addPalette(0, {400, 300}, 0.0f);
    t.drag(t.at(0, ui::Palette::wellCentre(0)), t.at(0, {-150, -50}));
    t.drag(t.at(0, ui::Palette::wellCentre(2)), t.at(0, {-150, -50})); // orange
    const glm::vec3 picked = t.user(0).colour;
    // Strength all the way up, so the dab's centre takes the colour exactly.
    const float y = ui::Palette::sliderY(int(ui::Slider::Strength));
    t.drag(t.at(0, {kSliderX0 + 10, y}), t.at(0, {kSliderX1 + 40, y}));
    EXPECT_FLOAT_EQ(t.user(0).strength, 1.0f);
    const glm::vec2 spot{1200, 900};
    t.tap(spot); // far from the palette: paints
    EXPECT_GT(t.tools.dabCount(), 0u);
    expectNear(t.canvas.activeStack().colour.sample(spot.x, spot.y), picked, 0.02f);
}

TEST(Interface, SlidersSetRadiusStrengthDensityAndSize) {
    Table t;
    t.ui.addPalette(0, {500, 400}, 0.4f); // turned: the slider follows the palette's frame
    const auto slide = [&](ui::Slider s, float f) {
        const float y = ui::Palette::sliderY(int(s));
        t.drag(t.at(0, {kSliderX0 + 5, y}), t.at(0, {kSliderX0 + f * (kSliderX1 - kSliderX0), y}));
    };
    slide(ui::Slider::Radius, 1.0f);
    EXPECT_NEAR(t.user(0).radius, 256.0f, 1e-3);
    slide(ui::Slider::Radius, 0.5f);
    EXPECT_NEAR(t.user(0).radius, 32.0f, 1e-2); // log scale: the middle of 4..256
    slide(ui::Slider::Strength, 0.5f);
    EXPECT_NEAR(t.user(0).strength, 0.51f, 1e-3);
    slide(ui::Slider::Density, 0.0f);
    EXPECT_NEAR(t.user(0).density, 1.0f, 1e-3);
    slide(ui::Slider::Size, 1.0f);
    EXPECT_NEAR(t.user(0).sizeAmount, 64.0f, 1e-3);
    EXPECT_NEAR(ui::sliderPosition(ui::Slider::Radius, ui::sliderValue(ui::Slider::Radius, 0.3f)),
                0.3f, 1e-5);
}

TEST(Interface, MarkingAheadChoosesInASubmenuInOneStroke) {
    Table t;
    const float angle = kPi; // a palette turned to someone at the top edge
    t.ui.addPalette(0, {800, 500}, angle);
    const glm::vec2 button = t.at(0, kToolButton);
    // "orient" is wedge 2 of 8 (to the palette's right); leaving through its edge opens the
    // submenu there; "radial" is wedge 2 of its 4.
    const glm::vec2 edge = wedgePoint(button, angle, 2, 8, ui::PieMenu::kOuter + 10);
    t.stroke(
        {button, wedgePoint(button, angle, 2, 8, 80), edge, wedgePoint(edge, angle, 2, 4, 60)});
    EXPECT_EQ(t.user(0).tool, ToolKind::Orientation);
    EXPECT_EQ(t.user(0).orientationMode, OrientationMode::Radial);
    EXPECT_FALSE(t.ui.menu(0).isOpen());
    // Three levels in one stroke: create > strokes > bristle-3.
    const glm::vec2 e1 = wedgePoint(button, angle, 6, 8, ui::PieMenu::kOuter + 5);
    const glm::vec2 e2 = wedgePoint(e1, angle, 0, 4, ui::PieMenu::kOuter + 5);
    t.stroke({button, e1, e2, wedgePoint(e2, angle, 2, 4, 70)});
    EXPECT_EQ(t.user(0).tool, ToolKind::Create);
    EXPECT_EQ(t.user(0).createKind, PrimitiveKind::Stroke);
    EXPECT_EQ(t.user(0).createTexture, 2);
    EXPECT_EQ(t.tools.dabCount(), 0u);
}

TEST(Interface, PieMenuOpensWithATapAndChoosesWithATouch) {
    Table t;
    t.ui.addPalette(0, {800, 500}, 0.0f);
    const glm::vec2 button = t.at(0, kToolButton);
    t.tap(button); // lifted in the dead zone: the menu stays open
    ASSERT_TRUE(t.ui.menu(0).isOpen());
    // The whole wedge is selectable: far out near its edge, off its centre line; lifted on
    // "process >" it opens around the lift point, and the eraser is its top wedge of 7.
    t.tap(wedgePoint(button, 0.0f, 5, 8, ui::PieMenu::kOuter - 5) + glm::vec2(0, 12));
    ASSERT_TRUE(t.ui.menu(0).isOpen());
    const glm::vec2 pc = t.ui.menu(0).centre();
    t.drag(pc, wedgePoint(pc, 0.0f, 0, 7, 70));
    EXPECT_EQ(t.user(0).tool, ToolKind::Eraser);
    EXPECT_FALSE(t.ui.menu(0).isOpen());
    // Lifting on a submenu wedge opens it around the lift point; a touch there chooses.
    t.drag(button, wedgePoint(button, 0.0f, 4, 8, 90)); // motion >
    ASSERT_TRUE(t.ui.menu(0).isOpen());
    const glm::vec2 c = t.ui.menu(0).centre();
    t.drag(c, wedgePoint(c, 0.0f, 2, 3, 70)); // repel
    EXPECT_EQ(t.user(0).tool, ToolKind::Motion);
    EXPECT_EQ(t.user(0).motionMode, MotionMode::Repel);
    // A touch far away closes an open menu and does nothing else.
    t.tap(button);
    ASSERT_TRUE(t.ui.menu(0).isOpen());
    t.tap(button + glm::vec2(600, 0));
    EXPECT_FALSE(t.ui.menu(0).isOpen());
    EXPECT_EQ(t.tools.dabCount(), 0u);
}

TEST(Interface, TheProcessWedgeChoosesABuffersToolDirectModeTheViewAndThePicture) {
    test::TempDir dir;
    // Stripes at 45 degrees: a picture with one clear orientation.
    Image stripes;
    stripes.width = 64, stripes.height = 48, stripes.channels = 3;
    stripes.pixels.resize(64 * 48 * 3);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                stripes.pixels[size_t((y * 64 + x) * 3 + c)] = ((x + y) / 4) % 2 ? 1.0f : 0.0f;
    writeImage(dir / "stripes.png", stripes);
    Table t;
    ui::InterfaceState state;
    state.picture = (dir / "stripes.png").string();
    ui::Interface ui(t.canvas, state);
    ui.addPalette(0, {800, 500}, 0.0f);
    const glm::vec2 button = ui.palettes()[0].toCanvas(kToolButton);
    // One stroke each: process (wedge 5 of 8) > item (of 7) > choice (of n).
    const auto choose = [&](int item, int choice, int n) {
        const glm::vec2 e1 = wedgePoint(button, 0.0f, 5, 8, ui::PieMenu::kOuter + 5);
        const glm::vec2 e2 = wedgePoint(e1, 0.0f, item, 7, ui::PieMenu::kOuter + 5);
        const uint32_t id = t.next++;
        ui.down(t.tools, 0, id, button);
        for (const glm::vec2 p :
             {wedgePoint(button, 0.0f, 5, 8, 80), e1, wedgePoint(e1, 0.0f, item, 7, 80), e2,
              wedgePoint(e2, 0.0f, choice, n, 70)})
            ui.move(t.tools, 0, id, p);
        ui.up(t.tools, 0, id);
    };
    choose(3, 2, 5); // smear > orient
    EXPECT_EQ(t.user(0).tool, ToolKind::Smear);
    EXPECT_EQ(t.user(0).buffer, ProcessBuffer::Orientation);
    choose(1, 4, 5); // blur > all
    EXPECT_EQ(t.user(0).tool, ToolKind::Blur);
    EXPECT_EQ(t.user(0).buffer, ProcessBuffer::All);
    choose(5, 3, 6); // view > orient
    EXPECT_EQ(t.canvas.parameters().shownBuffer, 1 + int(BufferView::Orientation));
    const uint64_t before = t.canvas.activeStack().contentHash();
    const glm::vec2 o0 = t.canvas.activeStack().orientation.at(40, 30);
    choose(4, 1, 4); // picture > orient
    EXPECT_NE(t.canvas.activeStack().contentHash(), before);
    const glm::vec2 o1 = t.canvas.activeStack().orientation.at(40, 30);
    EXPECT_NE(o1, o0) << "the picture's orientation is in the buffer";
    EXPECT_NEAR(std::abs(o1.x), std::abs(o1.y), 0.2f * glm::length(o1)) << "along the stripes";
    // Direct mode: a leaf of the process menu itself (wedge 6 of 7), on and off.
    const glm::vec2 e1 = wedgePoint(button, 0.0f, 5, 8, ui::PieMenu::kOuter + 5);
    const auto direct = [&] {
        const uint32_t id = t.next++;
        ui.down(t.tools, 0, id, button);
        for (const glm::vec2 p :
             {wedgePoint(button, 0.0f, 5, 8, 80), e1, wedgePoint(e1, 0.0f, 6, 7, 70)})
            ui.move(t.tools, 0, id, p);
        ui.up(t.tools, 0, id);
    };
    direct();
    EXPECT_TRUE(t.user(0).direct);
    direct();
    EXPECT_FALSE(t.user(0).direct);
}

TEST(Interface, AScaledPaletteWorksTheSame) {
    Table t;
    t.ui.addPalette(0, {500, 400}, 0.3f);
    ui::InterfaceState state = t.ui.state();
    state.palettes[0].scale = 0.5f; // a small canvas: half size, menus too
    ui::Interface small(t.canvas, state);
    const ui::Palette& p = small.palettes()[0];
    EXPECT_NEAR(glm::distance(p.toCanvas({100, 0}), p.centre), 50.0f, 1e-3);
    EXPECT_NEAR(glm::distance(p.toLocal(p.toCanvas({-70, 33})), glm::vec2(-70, 33)), 0.0f, 1e-3);
    const auto drag = [&](glm::vec2 a, glm::vec2 b) {
        small.down(t.tools, 0, 1, a);
        for (int i = 1; i <= 8; ++i)
            small.move(t.tools, 0, 1, a + (b - a) * (float(i) / 8.0f));
        small.up(t.tools, 0, 1);
    };
    drag(p.toCanvas(ui::Palette::wellCentre(5)), p.toCanvas({-100, -40}));
    ASSERT_EQ(small.palettes()[0].blobs.size(), 1u);
    const float y = ui::Palette::sliderY(1);
    drag(p.toCanvas({kSliderX0, y}), p.toCanvas({kSliderX1, y}));
    EXPECT_FLOAT_EQ(t.user(0).strength, 1.0f);
    // The menu is half as big: 40 canvas pixels out is past its dead zone and inside its edge.
    const glm::vec2 button = p.toCanvas(kToolButton);
    drag(button, wedgePoint(button, p.angle, 5, 8, 40)); // process >
    const glm::vec2 pc = small.menu(0).centre();
    drag(pc, wedgePoint(pc, p.angle, 0, 7, 40));
    EXPECT_EQ(t.user(0).tool, ToolKind::Eraser);
    Overlay a, b;
    t.ui.buildOverlay(a);
    small.buildOverlay(b);
    EXPECT_NEAR(b.shapes[0].a, a.shapes[0].a * 0.5f, 1e-4) << "the body is drawn at half size";
}

TEST(Interface, TheRimMovesAndTurnsThePalette) {
    Table t;
    t.ui.addPalette(0, {800, 600}, 0.0f);
    const glm::vec2 grab = t.at(0, {0, -kHalf.y + 10}); // the top rim
    // Pulled straight away from the centre: moves, does not turn.
    t.drag(grab, grab + glm::vec2(0, -100));
    EXPECT_NEAR(t.ui.palettes()[0].centre.y, 500, 1e-3);
    EXPECT_NEAR(t.ui.palettes()[0].angle, 0, 1e-5);
    // Dragged around: the grabbed point stays under the finger, and the palette turns.
    const glm::vec2 side = t.at(0, {kHalf.x - 10, 0});
    const glm::vec2 to = side + glm::vec2(0, 150);
    t.drag(side, to, 20);
    const ui::Palette& p = t.ui.palettes()[0];
    EXPECT_GT(p.angle, 0.2f);
    const glm::vec2 back = p.toCanvas({kHalf.x - 10, 0});
    EXPECT_NEAR(back.x, to.x, 0.05f);
    EXPECT_NEAR(back.y, to.y, 0.05f);
}

TEST(Interface, LayerPanelAddsRemovesReordersActivatesAndHides) {
    Table t;
    t.ui.addPalette(0, {500, 500}, 0.0f);
    t.tap(t.at(0, kLayersButton));
    ASSERT_TRUE(t.ui.palettes()[0].panelOpen);
    const auto cell = [&](int row, float x) {
        return t.at(0, {kPanelX0 + x, ui::Palette::rowTop(row) + kRowHeight / 2});
    };
    t.tap(cell(0, 20)); // add
    ASSERT_EQ(t.canvas.layers().size(), 2u);
    EXPECT_EQ(t.canvas.activeLayer().name, "layer 2");
    const uint32_t top = t.canvas.layers()[1]->id, bottom = t.canvas.layers()[0]->id;
    t.tap(cell(2, 120)); // row 2 is the bottom layer: activate it
    EXPECT_EQ(t.canvas.activeLayer().id, bottom);
    t.tap(cell(1, 15)); // the top layer's eye
    EXPECT_FALSE(t.canvas.findLayer(top)->visible);
    t.drag(cell(2, 120), cell(1, 120)); // drag the bottom row above the top one
    EXPECT_EQ(t.canvas.layers()[1]->id, bottom);
    // A press that slides off a button before lifting does nothing.
    t.drag(cell(0, 20), cell(0, 20) + glm::vec2(0, 300));
    EXPECT_EQ(t.canvas.layers().size(), 2u);
    t.tap(cell(0, 270.0f / 2)); // remove the active one
    ASSERT_EQ(t.canvas.layers().size(), 1u);
    t.tap(cell(0, 270.0f / 2)); // the last layer stays
    EXPECT_EQ(t.canvas.layers().size(), 1u);
    t.tap(cell(0, 250)); // dim
    EXPECT_TRUE(t.canvas.parameters().dimInactiveLayers);
}

TEST(Interface, AGestureTheCanvasCannotCarryOutLeavesItAsItWas) {
    Table t;
    t.canvas.enableUndo();
    t.ui.addPalette(0, {500, 500}, 0.0f);
    t.canvas.addLayer("top"); // inactive: spilled to disk
    const uint32_t paint = t.canvas.activeLayer().id;
    std::filesystem::remove(t.canvas.layers()[1]->spillFile); // the disk lost it
    t.tap(t.at(0, kLayersButton));
    const auto row = [&](int r) {
        return t.at(0, {kPanelX0 + 120, ui::Palette::rowTop(r) + kRowHeight / 2});
    };
    EXPECT_NO_THROW(t.tap(row(1)))
        << "activating the unreadable layer is refused, not thrown through the wall";
    EXPECT_EQ(t.canvas.activeLayer().id, paint);
    const uint64_t before = t.canvas.contentHash();
    // Undoing its addition is fine (nothing needs reading); the palette goes on working.
    t.tap(t.at(0, kUndoButton));
    EXPECT_EQ(t.canvas.layers().size(), 1u);
    EXPECT_NE(t.canvas.contentHash(), before);
    t.drag(t.at(0, ui::Palette::wellCentre(3)),
           t.at(0, ui::Palette::wellCentre(3)) + glm::vec2(2, 0));
    expectNear(t.user(0).colour, ui::wellColours()[3]);
}

TEST(Interface, SeveralPalettesEachWithItsOwnToolAndOwner) {
    Table t;
    t.ui.addPalette(0, {350, 900}, 0.0f); // a user at the bottom edge
    t.ui.addPalette(1, {1250, 300}, kPi); // one at the top edge, facing them
    t.drag(t.at(0, ui::Palette::wellCentre(0)),
           t.at(0, ui::Palette::wellCentre(0)) + glm::vec2(1, 0));
    t.drag(t.at(1, ui::Palette::wellCentre(4)),
           t.at(1, ui::Palette::wellCentre(4)) + glm::vec2(1, 0));
    expectNear(t.user(0).colour, ui::wellColours()[0]);
    expectNear(t.user(1).colour, ui::wellColours()[4]);
    // Nearest: a contact near each palette paints with that palette's user.
    t.ui.down(t.tools, 0, 500, {200, 400});
    t.ui.down(t.tools, 0, 501, {700, 700});
    EXPECT_EQ(t.tools.contacts().at(500).user, 0);
    EXPECT_EQ(t.tools.contacts().at(501).user, 0) << "(700, 700) is nearer the bottom palette";
    t.ui.down(t.tools, 0, 502, {1300, 600});
    EXPECT_EQ(t.tools.contacts().at(502).user, 1);
    for (uint32_t id : {500u, 501u, 502u})
        t.ui.up(t.tools, 0, id);

    // Last touched: a source keeps the palette it last used, wherever it paints.
    ui::InterfaceState state = t.ui.state();
    state.ownership = ui::Ownership::LastTouched;
    ui::Interface last(t.canvas, state);
    last.down(t.tools, 3, 1, {200, 400}); // nothing touched yet by source 3: nearest
    EXPECT_EQ(t.tools.contacts().at(1).user, 0);
    last.up(t.tools, 3, 1);
    const glm::vec2 well = last.palettes()[1].toCanvas(ui::Palette::wellCentre(2));
    last.down(t.tools, 3, 2, well);
    last.up(t.tools, 3, 2);
    last.down(t.tools, 3, 3, {200, 400});
    EXPECT_EQ(t.tools.contacts().at(3).user, 1);
    last.down(t.tools, 4, 3, {200, 400}); // another source is not affected
    last.up(t.tools, 3, 3);
}

TEST(Interface, UndoAndRedoButtons) {
    Table t;
    t.canvas.enableUndo();
    t.ui.addPalette(0, {400, 900}, 0.0f);
    t.canvas.parameters().users[0].tool = ToolKind::Create;
    const uint64_t start = t.canvas.contentHash();
    const auto paint = [&](glm::vec2 a, glm::vec2 b) {
        const uint32_t id = t.next++;
        t.ui.down(t.tools, 0, id, a);
        t.canvas.step();
        for (int i = 1; i <= 5; ++i) {
            t.ui.move(t.tools, 0, id, a + (b - a) * (float(i) / 5.0f));
            t.canvas.step();
        }
        t.ui.up(t.tools, 0, id);
        t.canvas.step();
    };
    paint({900, 200}, {1400, 300});
    const uint64_t painted = t.canvas.contentHash();
    ASSERT_NE(painted, start);
    ASSERT_GT(t.canvas.activeLayer().primitives.liveCount(), 0u);
    t.tap(t.at(0, kUndoButton));
    t.canvas.step();
    EXPECT_EQ(t.canvas.contentHash(), start);
    EXPECT_EQ(t.canvas.activeLayer().primitives.liveCount(), 0u);
    t.tap(t.at(0, kRedoButton));
    t.canvas.step();
    EXPECT_EQ(t.canvas.contentHash(), painted);
    // A layer added from the panel is undone like a stroke.
    t.tap(t.at(0, kLayersButton));
    t.tap(t.at(0, {kPanelX0 + 20, ui::Palette::rowTop(0) + kRowHeight / 2}));
    ASSERT_EQ(t.canvas.layers().size(), 2u);
    t.tap(t.at(0, kUndoButton)); // the layer, and its activation with it
    EXPECT_EQ(t.canvas.layers().size(), 1u);
    t.canvas.step();
    EXPECT_EQ(t.canvas.contentHash(), painted);
}

TEST(Interface, TwoHandsOnOnePaletteAtOnce) {
    Table t;
    t.ui.addPalette(0, {600, 500}, 0.0f);
    // One hand holds a slider while the other drags paint.
    const float y = ui::Palette::sliderY(0);
    t.ui.down(t.tools, 0, 1, t.at(0, {kSliderX0, y}));
    t.ui.down(t.tools, 0, 2, t.at(0, ui::Palette::wellCentre(3)));
    t.ui.move(t.tools, 0, 1, t.at(0, {kSliderX1, y}));
    t.ui.move(t.tools, 0, 2, t.at(0, {-100, -40}));
    EXPECT_TRUE(t.ui.captured(0, 1));
    EXPECT_TRUE(t.ui.captured(0, 2));
    t.ui.up(t.tools, 0, 2);
    t.ui.up(t.tools, 0, 1);
    EXPECT_NEAR(t.user(0).radius, 256.0f, 1e-3);
    EXPECT_EQ(t.ui.palettes()[0].blobs.size(), 1u);
    EXPECT_FALSE(t.ui.captured(0, 1));
}

TEST(Interface, StateRoundTripsThroughJsonAndBadConfigsListEveryProblem) {
    Table t;
    ui::InterfaceState state;
    state.picture = "/srv/pictures/cat.png", state.pictureBlur = 12;
    ui::Interface ui(t.canvas, state);
    ui.addPalette(2, {500, 400}, 1.234567f);
    const auto drag = [&](glm::vec2 from, glm::vec2 to) {
        const uint32_t id = t.next++;
        ui.down(t.tools, 0, id, from);
        for (int i = 1; i <= 8; ++i)
            ui.move(t.tools, 0, id, from + (to - from) * (float(i) / 8.0f));
        ui.up(t.tools, 0, id);
    };
    const ui::Palette& p = ui.palettes()[0];
    drag(p.toCanvas(ui::Palette::wellCentre(0)), p.toCanvas({-150, -50}));
    drag(p.toCanvas(ui::Palette::wellCentre(4)), p.toCanvas({-150, -50}));
    ui::InterfaceState back;
    std::vector<std::string> errors;
    fromJson(nlohmann::json::parse(toJson(ui.state()).dump()), back, errors, "interface");
    EXPECT_TRUE(errors.empty()) << errors.front();
    EXPECT_EQ(back, ui.state());
    EXPECT_EQ(back.picture, "/srv/pictures/cat.png") << "a replay of the menu loads the same";

    const auto bad = nlohmann::json::parse(R"({"ownership": "loudest", "palettes": [
        {"user": 9, "at": [100, 200]}, {"angle": "north"}, {"at": [1, 2], "blobs": [{"at": [900, 0], "colour": [2, 0, 0]}]}],
        "colour": 1, "picture": {"path": "cat.png", "blur": -3}})");
    errors.clear();
    fromJson(bad, back, errors, "cfg.json: interface");
    EXPECT_EQ(errors.size(), 8u);
    for (const char* needle :
         {"ownership", "\"user\"", "\"at\" (the palette", "\"angle\"", "outside the mixing area",
          "\"colour\"", "unknown key", "\"picture\""}) {
        bool found = false;
        for (const auto& e : errors)
            found = found || e.find(needle) != std::string::npos;
        EXPECT_TRUE(found) << needle;
    }
}

TEST(Interface, OverlayFollowsThePalettesAndRoundTripsTheWire) {
    Table t;
    t.ui.addPalette(0, {500, 400}, 0.0f);
    Overlay a, b;
    t.ui.buildOverlay(a);
    ASSERT_GT(a.shapes.size(), 30u);
    EXPECT_GT(a.labels.size(), 5u);
    std::vector<uint8_t> bytes;
    encodeOverlay(a, bytes);
    std::string error;
    ASSERT_TRUE(decodeOverlay(bytes, b, error)) << error;
    EXPECT_EQ(a, b);
    // A pie menu adds its wedges; a move of the palette moves every shape.
    t.ui.down(t.tools, 0, 1, t.at(0, kToolButton));
    t.ui.buildOverlay(b);
    EXPECT_EQ(b.shapes.size(), a.shapes.size() + 8 * 2 + 1);
    t.ui.up(t.tools, 0, 1);
    t.tap(t.at(0, kToolButton) + glm::vec2(800, 0)); // closes it
    t.drag(t.at(0, {0, -kHalf.y + 5}), t.at(0, {0, -kHalf.y + 5}) + glm::vec2(30, 0), 1);
    t.ui.buildOverlay(b);
    ASSERT_EQ(b.shapes.size(), a.shapes.size());
    EXPECT_NE(a.shapes[0].centre, b.shapes[0].centre);

    // Malformed overlays are refused with the reason.
    for (size_t cut : {size_t(0), size_t(1), bytes.size() / 2, bytes.size() - 1}) {
        EXPECT_FALSE(decodeOverlay(std::span(bytes.data(), cut), b, error)) << cut;
        EXPECT_FALSE(error.empty());
    }
    std::vector<uint8_t> extra = bytes;
    extra.push_back(0);
    EXPECT_FALSE(decodeOverlay(extra, b, error));
    EXPECT_NE(error.find("after the last shape"), std::string::npos) << error;
}

} // namespace
} // namespace npr
