// The interface drawn: palettes, layer panels, pie menus and paint being dragged, as overlay
// shapes.
#include "interface/interface.h"

#include "canvas/canvas.h"
#include "color/ryb.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace npr::ui {

using namespace layout;

namespace {

const glm::vec3 kBody{0.86f, 0.76f, 0.60f}, kRimColour{0.52f, 0.38f, 0.25f},
    kWell{0.96f, 0.94f, 0.90f};
const glm::vec3 kInk{0.16f, 0.12f, 0.09f}, kEdge{0.30f, 0.22f, 0.15f}, kAccent{0.93f, 0.58f, 0.24f};
const glm::vec3 kUserColours[kMaxUsers] = {
    {0.85f, 0.25f, 0.20f}, {0.20f, 0.45f, 0.85f}, {0.20f, 0.65f, 0.30f}, {0.75f, 0.55f, 0.10f},
    {0.60f, 0.30f, 0.70f}, {0.10f, 0.60f, 0.65f}, {0.80f, 0.35f, 0.55f}, {0.40f, 0.40f, 0.40f}};

/// Draws in one palette's frame.
struct Painter {
    Overlay& out;
    const Palette& p;

    OverlayShape& add(OverlayKind kind, glm::vec2 local, float angle = 0.0f) {
        OverlayShape& s = out.shapes.emplace_back();
        s.kind = kind;
        s.centre = p.toCanvas(local);
        s.angle = p.angle + angle;
        return s;
    }
    void box(glm::vec2 at, glm::vec2 half, float corner, glm::vec3 fill, float outline = 2.0f,
             glm::vec3 line = kEdge, float alpha = 1.0f) {
        OverlayShape& s = add(OverlayKind::Box, at);
        s.a = half.x * p.scale, s.b = half.y * p.scale, s.c = corner * p.scale,
        s.outline = outline * p.scale;
        s.fill = packRgba(fill, alpha), s.line = packRgba(line);
    }
    void disc(glm::vec2 at, float r, glm::vec3 fill, float outline = 2.0f, glm::vec3 line = kEdge) {
        OverlayShape& s = add(OverlayKind::Disc, at);
        s.a = r * p.scale, s.outline = outline * p.scale;
        s.fill = packRgba(fill), s.line = packRgba(line);
    }
    void gradient(glm::vec2 at, glm::vec2 half, glm::vec3 from, glm::vec3 to) {
        OverlayShape& s = add(OverlayKind::Gradient, at);
        s.a = half.x * p.scale, s.b = half.y * p.scale, s.c = 3.0f * p.scale,
        s.outline = 1.5f * p.scale;
        s.line = packRgba(kEdge), s.fill = packRgba(glm::vec3(1.0f));
        s.from = from, s.to = to;
    }
    void text(glm::vec2 at, float height, const std::string& label, glm::vec3 colour = kInk) {
        OverlayShape& s = add(OverlayKind::Label, at);
        s.b = height * p.scale;
        s.fill = packRgba(colour);
        s.label = out.label(label);
    }
};

std::string toolLabel(const ToolSettings& t) {
    switch (t.tool) {
    case ToolKind::Size:
        return std::string("size: ") + toString(t.sizeMode);
    case ToolKind::Orientation:
        return std::string("orient: ") + toString(t.orientationMode);
    case ToolKind::Motion:
        return std::string("motion: ") + toString(t.motionMode);
    case ToolKind::Create: {
        const char* kinds[] = {"strokes", "dots", "tiles", "images"};
        return std::string("create: ") + kinds[std::min(size_t(t.createKind), size_t(3))];
    }
    case ToolKind::Line:
        return "line #" + std::to_string(t.createTexture);
    case ToolKind::Capture:
        return "capture a texture";
    default:
        return toString(t.tool);
    }
}

} // namespace

void Interface::drawPalette(Overlay& out, size_t i) const {
    const ParameterBuffer& parameters = canvas_->parameters();
    const Palette& palette = state_.palettes[i];
    const ToolSettings& tool = parameters.users[size_t(palette.user)];
    Painter d{out, palette};
    // The body, its rim a wide outline; the user's name on the rim.
    d.box({0, 0}, kHalf, kCorner, kBody, kRim, kRimColour, 0.97f);
    d.disc({-kHalf.x + kRim / 2 + 30, -kHalf.y + kRim / 2}, 8.0f, kUserColours[palette.user], 1.5f,
           kWell);
    d.text({0, -kHalf.y + kRim / 2}, 18.0f, "user " + std::to_string(palette.user + 1), kWell);
    for (int w = 0; w < kWells; ++w)
        d.disc(Palette::wellCentre(w), kWellRadius, rybToRgb(wellColours()[size_t(w)]));
    d.box(kMixCentre, kMixHalf, 14.0f, kWell);
    for (const Blob& b : palette.blobs) {
        if (b.mixed)
            d.gradient(b.at + kGradientOffset, kGradientHalf, b.original, b.colour);
        d.disc(b.at, kBlobRadius, rybToRgb(b.colour));
    }
    d.box(kSwatch, kButtonHalf, 10.0f, rybToRgb(tool.colour));
    const bool menuOpen = menus_[i].isOpen();
    d.box(kToolButton, kButtonHalf, 10.0f, menuOpen ? kAccent : kWell);
    d.text(kToolButton, 17.0f, toolLabel(tool));
    d.box(kLayersButton, kButtonHalf, 10.0f, palette.panelOpen ? kAccent : kWell);
    d.text(kLayersButton, 20.0f, "layers");
    const UndoHistory* history = canvas_->history();
    const glm::vec3 kDim{0.80f, 0.76f, 0.70f};
    d.box(kUndoButton, kSmallButtonHalf, 10.0f, history && history->undoable() ? kWell : kDim);
    d.text(kUndoButton, 17.0f, "undo", history && history->undoable() ? kInk : kEdge);
    d.box(kRedoButton, kSmallButtonHalf, 10.0f, history && history->redoable() ? kWell : kDim);
    d.text(kRedoButton, 17.0f, "redo", history && history->redoable() ? kInk : kEdge);
    const float values[kSliders] = {tool.radius, tool.strength, tool.density, tool.sizeAmount};
    for (int s = 0; s < kSliders; ++s) {
        const float y = Palette::sliderY(s), t = sliderPosition(Slider(s), values[s]);
        const float x = kSliderX0 + t * (kSliderX1 - kSliderX0);
        d.text({(kSliderX0 - kHalf.x + kRim) / 2 - 4, y}, 19.0f, sliderName(Slider(s)));
        d.box({(kSliderX0 + kSliderX1) / 2, y}, {(kSliderX1 - kSliderX0) / 2, 4.0f}, 4.0f,
              kRimColour, 0.0f);
        d.box({(kSliderX0 + x) / 2, y}, {(x - kSliderX0) / 2 + 0.01f, 4.0f}, 4.0f, kAccent, 0.0f);
        d.disc({x, y}, 11.0f, kWell);
    }
    if (palette.panelOpen)
        drawLayerPanel(out, palette);
}

void Interface::drawLayerPanel(Overlay& out, const Palette& palette) const {
    const ParameterBuffer& parameters = canvas_->parameters();
    Painter d{out, palette};
    const float x0 = kPanelX0, w = kPanelWidth, third = w / 3;
    const auto cell = [&](float left, float width, int row) {
        return glm::vec2(left + width / 2, Palette::rowTop(row) + kRowHeight / 2);
    };
    const glm::vec2 half3{third / 2 - 3, kRowHeight / 2 - 3};
    d.box(cell(x0, third, 0), half3, 8.0f, kWell);
    d.text(cell(x0, third, 0), 19.0f, "add");
    d.box(cell(x0 + third, third, 0), half3, 8.0f, kWell);
    d.text(cell(x0 + third, third, 0), 19.0f, "remove");
    d.box(cell(x0 + 2 * third, third, 0), half3, 8.0f,
          parameters.dimInactiveLayers ? kAccent : kWell);
    d.text(cell(x0 + 2 * third, third, 0), 19.0f, "dim");
    const int rows = layerRows();
    const uint32_t active = canvas_->hasActiveLayer() ? canvas_->activeLayer().id : 0;
    for (int r = 0; r < rows; ++r) {
        const Layer* layer = canvas_->findLayer(layerAtRow(r));
        d.box(cell(x0, w, r + 1), {w / 2 - 3, kRowHeight / 2 - 3}, 8.0f,
              layer->id == active ? kAccent : kWell);
        d.box(cell(x0, 40, r + 1), {14, 12}, 4.0f, layer->visible ? kInk : kWell);
        d.text(cell(x0 + 40, w - 40, r + 1), 20.0f, layer->name);
    }
}

void Interface::drawMenu(Overlay& out, const PieMenu& menu) const {
    const MenuItem& level = menu.level();
    Palette frame;
    frame.centre = menu.centre();
    frame.angle = menu.angle();
    frame.scale = menu.scale();
    Painter d{out, frame};
    for (int w = 0; w < int(level.children.size()); ++w) {
        float start, sweep;
        menu.wedgeSpan(w, start, sweep);
        OverlayShape& s = out.shapes.emplace_back();
        s.kind = OverlayKind::Sector;
        s.centre = menu.centre();
        s.angle = start + 0.015f;
        s.c = sweep - 0.03f;
        s.a = menu.inner();
        s.b = menu.outer();
        s.outline = 2.0f * menu.scale();
        s.fill = packRgba(w == menu.highlighted() ? kAccent : kWell);
        s.line = packRgba(kEdge);
        const MenuItem& item = level.children[size_t(w)];
        OverlayShape& t = out.shapes.emplace_back();
        t.kind = OverlayKind::Label;
        t.centre = menu.labelAt(w);
        t.angle = menu.angle();
        t.b = 18.0f * menu.scale();
        t.fill = packRgba(kInk);
        t.label = out.label(item.children.empty() ? item.label : item.label + " >");
    }
    d.disc({0, 0}, PieMenu::kInner - 1, kBody, 2.0f);
}

void Interface::drawCarriedPaint(Overlay& out) const {
    for (const auto& [k, g] : grabs_) {
        if (g.kind != Grab::Paint || !g.dragging)
            continue;
        OverlayShape& s = out.shapes.emplace_back();
        s.kind = OverlayKind::Disc;
        s.centre = g.last;
        s.a = kBlobRadius * state_.palettes[g.palette].scale;
        s.outline = 2.0f * state_.palettes[g.palette].scale;
        s.fill = packRgba(rybToRgb(g.colour));
        s.line = packRgba(kEdge);
    }
}

void Interface::buildOverlay(Overlay& out) const {
    out.clear();
    for (size_t i : order_)
        drawPalette(out, i);
    for (size_t i : order_) // menus above every palette
        if (menus_[i].isOpen())
            drawMenu(out, menus_[i]);
    drawCarriedPaint(out); // paint being carried
}

} // namespace npr::ui
