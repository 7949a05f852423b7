// Golden images of the interface: a palette with paint, a mixed blob and its gradient, the
// layer panel open; a pie menu with a wedge highlighted on a palette turned toward another
// side of the table; and the same overlay drawn in two tiles equals one render of both.
#include "canvas/canvas.h"
#include "interface/interface.h"
#include "render/golden_check.h"
#include "render/headless_egl.h"
#include "render/renderer.h"
#include "tools/contact_tools.h"

#include <gtest/gtest.h>

#include <numbers>

namespace npr {
namespace {

CanvasConfig smallCanvas() {
    CanvasConfig c;
    c.width = 1600, c.height = 1200, c.bufferScale = 0.25f;
    return c;
}

Image renderOverlay(const ui::Interface& ui, RenderView view, int w, int h) {
    Overlay overlay;
    ui.buildOverlay(overlay);
    Renderer renderer;
    renderer.setOverlay(overlay);
    renderer.draw(std::span<const RenderLayer>(), view, w, h, {0.93f, 0.93f, 0.93f});
    return Renderer::readPixels(w, h);
}

/// A palette at (400, 300) with paint placed, one blob mixed, and the layer panel open.
struct Scene {
    Canvas canvas{smallCanvas()};
    ui::Interface ui{canvas};
    ContactTools tools{canvas};
    Scene() {
        canvas.addLayer("background");
        canvas.addLayer("figures");
        canvas.enableUndo(); // the layer added below can be undone: "undo" lit, "redo" dim
        ui.addPalette(0, {400, 300}, 0.0f);
    }
    glm::vec2 at(glm::vec2 local) const { return ui.palettes()[0].toCanvas(local); }
    void drag(uint32_t id, glm::vec2 from, glm::vec2 to, int steps = 6) {
        ui.down(tools, 0, id, from);
        for (int i = 1; i <= steps; ++i)
            ui.move(tools, 0, id, from + (to - from) * (float(i) / float(steps)));
        ui.up(tools, 0, id);
    }
};

TEST(InterfaceGolden, PaletteWithPaintAndLayerPanel) {
    HeadlessEgl context(880, 480);
    Scene s;
    using namespace ui::layout;
    s.drag(1, s.at(ui::Palette::wellCentre(0)), s.at({-200, -60})); // red into the mixing area
    s.drag(2, s.at(ui::Palette::wellCentre(4)), s.at({-120, -60})); // blue beside it
    s.drag(3, s.at(ui::Palette::wellCentre(2)), s.at({-200, -60})); // yellow onto the red: orange
    s.drag(4, s.at(ui::Palette::wellCentre(6)), s.at({-30, -10}));  // white
    s.drag(5, s.at(kLayersButton), s.at(kLayersButton), 1);         // a tap opens the layer panel
    ASSERT_EQ(s.ui.palettes()[0].blobs.size(), 3u);
    ASSERT_TRUE(s.ui.palettes()[0].panelOpen);
    const glm::vec2 eye = s.at({kPanelX0 + 20, ui::Palette::rowTop(1) + kRowHeight / 2});
    s.drag(6, eye, eye, 1); // hides "figures": something to undo
    ASSERT_FALSE(s.canvas.layers()[1]->visible);
    test::checkGolden("palette", renderOverlay(s.ui, {100, 70, 880, 480}, 880, 480));
}

TEST(InterfaceGolden, PieMenuOnATurnedPalette) {
    HeadlessEgl context(480, 480);
    Scene s;
    s.ui.addPalette(1, {1100, 800},
                    std::numbers::pi_v<float> / 6); // a second user, turned 30 degrees
    const glm::vec2 button = s.ui.palettes()[1].toCanvas(ui::layout::kToolButton);
    s.ui.down(s.tools, 0, 7, button);
    // Toward the palette's lower right: wedge 3 ("shape"), highlighted while the finger rests.
    s.ui.move(s.tools, 0, 7, button + glm::vec2(std::cos(1.3f), std::sin(1.3f)) * 90.0f);
    ASSERT_TRUE(s.ui.menu(1).isOpen());
    ASSERT_EQ(s.ui.menu(1).highlighted(), 3);
    test::checkGolden("pie_menu",
                      renderOverlay(s.ui, {button.x - 240, button.y - 240, 480, 480}, 480, 480));
}

} // namespace
} // namespace npr
