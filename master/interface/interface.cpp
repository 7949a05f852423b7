// The interface: contacts to gestures on palettes and menus, or on to the tools.
#include "interface/interface.h"

#include "canvas/canvas.h"
#include "core/error.h"
#include "tools/contact_tools.h"

#include <glm/geometric.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

namespace npr::ui {

using namespace layout;

Interface::Interface(Canvas& canvas, InterfaceState state)
    : canvas_(&canvas), state_(std::move(state)),
      menuRoot_(toolMenu(state_.strokeTextures, state_.imageTextures)) {
    menus_.resize(state_.palettes.size());
    for (size_t i = 0; i < state_.palettes.size(); ++i)
        order_.push_back(i);
    textureVersion_ = canvas.textures().version();
}

void Interface::setCanvas(Canvas& canvas) {
    canvas_ = &canvas;
    grabs_.clear();
    for (PieMenu& m : menus_)
        m.close();
}

size_t Interface::addPalette(int user, glm::vec2 centre, float angle) {
    Palette p;
    p.user = std::clamp(user, 0, kMaxUsers - 1);
    p.centre = centre;
    p.angle = angle;
    state_.palettes.push_back(p);
    menus_.emplace_back();
    order_.push_back(state_.palettes.size() - 1);
    return state_.palettes.size() - 1;
}

void Interface::raise(size_t palette) {
    order_.erase(std::find(order_.begin(), order_.end(), palette));
    order_.push_back(palette);
}

int Interface::ownerOf(int source, glm::vec2 p, int fallback) const {
    if (state_.palettes.empty())
        return fallback;
    if (state_.ownership == Ownership::LastTouched) {
        if (const auto it = lastPalette_.find(source); it != lastPalette_.end())
            return state_.palettes[it->second].user;
    }
    size_t best = 0;
    float nearest = std::numeric_limits<float>::max();
    for (size_t i = 0; i < state_.palettes.size(); ++i) {
        const glm::vec2 d = p - state_.palettes[i].centre;
        if (const float d2 = glm::dot(d, d); d2 < nearest)
            nearest = d2, best = i;
    }
    return state_.palettes[best].user;
}

int Interface::layerRows() const {
    return std::min(int(canvas_->layers().size()), kPanelRows - 1);
}

uint32_t Interface::layerAtRow(int row) const {
    const auto& layers = canvas_->layers();
    const int index = int(layers.size()) - 1 - row; // the top layer first
    return index >= 0 && index < int(layers.size()) ? layers[size_t(index)]->id : 0;
}

int Interface::blobIndex(const Palette& p, uint32_t id) const {
    for (size_t i = 0; i < p.blobs.size(); ++i)
        if (p.blobs[i].id == id)
            return int(i);
    return -1;
}

void Interface::pick(size_t palette, glm::vec3 ryb) {
    ToolSettings& t = canvas_->parameters().users[size_t(state_.palettes[palette].user)];
    t.colour = glm::clamp(ryb, glm::vec3(0.0f), glm::vec3(1.0f));
    canvas_->markParametersChanged();
    ++actions_;
}

void Interface::setSlider(size_t palette, int slider, float t) {
    ToolSettings& s = canvas_->parameters().users[size_t(state_.palettes[palette].user)];
    const float v = sliderValue(Slider(slider), t);
    switch (Slider(slider)) {
    case Slider::Radius:
        s.radius = v;
        break;
    case Slider::Strength:
        s.strength = v;
        break;
    case Slider::Density:
        s.density = v;
        break;
    case Slider::Size:
        s.sizeAmount = v;
        break;
    }
    canvas_->markParametersChanged();
}

bool Interface::downOnInterface(uint64_t k, int source, glm::vec2 p) {
    // Open menus first (they lie above every palette), the top one first.
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
        PieMenu& menu = menus_[*it];
        if (menu.isOpen() && menu.down(p, k)) {
            Grab g;
            g.kind = Grab::Menu;
            g.palette = *it;
            g.start = g.last = p;
            if (menu.isOpen())
                grabs_[k] = g;
            else
                grabs_[k] = Grab{Grab::Body, *it, {}, 0, {}, p, p, false}; // the touch closed it
            return true;
        }
    }
    const int rows = layerRows();
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
        const size_t i = *it;
        Palette& palette = state_.palettes[i];
        const PaletteHit h = palette.hit(palette.toLocal(p), rows);
        if (h.part == PaletteHit::None)
            continue;
        Grab g;
        g.palette = i;
        g.hit = h;
        g.start = g.last = p;
        switch (h.part) {
        case PaletteHit::Rim:
            g.kind = Grab::Rim;
            break;
        case PaletteHit::Well:
            g.kind = Grab::Paint;
            g.colour = wellColours()[size_t(h.index)];
            pick(i, g.colour);
            break;
        case PaletteHit::Swatch:
            g.kind = Grab::Paint;
            g.colour = canvas_->parameters().users[size_t(palette.user)].colour;
            break;
        case PaletteHit::Blob:
            g.kind = Grab::Paint;
            g.blob = palette.blobs[size_t(h.index)].id;
            g.colour = palette.blobs[size_t(h.index)].colour;
            pick(i, g.colour);
            break;
        case PaletteHit::Gradient:
            g.kind = Grab::Gradient;
            g.blob = palette.blobs[size_t(h.index)].id;
            pick(i, Palette::gradientColour(palette.blobs[size_t(h.index)], h.t));
            break;
        case PaletteHit::Slider:
            g.kind = Grab::Slider;
            setSlider(i, h.index, h.t);
            break;
        case PaletteHit::ToolButton:
            g.kind = Grab::Menu;
            refreshMenu();
            menus_[i].open(menuRoot_, p, palette.angle, palette.scale, k);
            break;
        case PaletteHit::LayersButton:
        case PaletteHit::UndoButton:
        case PaletteHit::RedoButton:
        case PaletteHit::PanelAdd:
        case PaletteHit::PanelRemove:
        case PaletteHit::PanelDim:
        case PaletteHit::PanelEye:
        case PaletteHit::PanelRow:
            g.kind = Grab::Button;
            break;
        default:
            g.kind = Grab::Body;
            break;
        }
        grabs_[k] = g;
        lastPalette_[source] = i;
        raise(i);
        return true;
    }
    return false;
}

void Interface::refreshMenu() {
    const TextureLibrary& library = canvas_->textures();
    if (library.version() == textureVersion_ ||
        std::any_of(menus_.begin(), menus_.end(), [](const PieMenu& m) { return m.isOpen(); }))
        return; // nothing new, or a menu holds the tree
    textureVersion_ = library.version();
    // Textures added since (captures, dropped files, a session's addTexture) join the menus.
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        auto& names = kind == TextureKind::Stroke ? state_.strokeTextures : state_.imageTextures;
        const auto& all = library.list(kind);
        for (size_t k = names.size(); k < all.size(); ++k)
            names.push_back(all[k].name);
    }
    menuRoot_ = toolMenu(state_.strokeTextures, state_.imageTextures);
}

void Interface::down(ContactTools& tools, int source, uint32_t id, glm::vec2 p, int user) {
    const uint64_t k = key(source, id);
    if (grabs_.count(k))
        return; // a repeated down of a contact the interface holds
    if (downOnInterface(k, source, p))
        return;
    tools.down(id, p, ownerOf(source, p, user));
}

void Interface::move(ContactTools& tools, int source, uint32_t id, glm::vec2 p) {
    const auto it = grabs_.find(key(source, id));
    if (it == grabs_.end())
        return tools.move(id, p);
    Grab& g = it->second;
    Palette& palette = state_.palettes[g.palette];
    switch (g.kind) {
    case Grab::Rim:
        rotateAndTranslate(palette, g.last, p);
        break;
    case Grab::Paint:
        if (!g.dragging && glm::distance(p, g.start) > kDragThreshold)
            g.dragging = true;
        break;
    case Grab::Gradient:
        if (const int b = blobIndex(palette, g.blob); b >= 0) {
            const Blob& blob = palette.blobs[size_t(b)];
            const glm::vec2 l = palette.toLocal(p);
            const float t =
                (l.x - (blob.at.x + kGradientOffset.x - kGradientHalf.x)) / (2 * kGradientHalf.x);
            pick(g.palette, Palette::gradientColour(blob, t));
        }
        break;
    case Grab::Slider: {
        const glm::vec2 l = palette.toLocal(p);
        setSlider(g.palette, g.hit.index, (l.x - kSliderX0) / (kSliderX1 - kSliderX0));
        break;
    }
    case Grab::Menu:
        if (menus_[g.palette].key() == it->first)
            menus_[g.palette].move(p);
        break;
    case Grab::Button:
        if (g.hit.part == PaletteHit::PanelRow && !g.dragging &&
            std::fabs(palette.toLocal(p).y - palette.toLocal(g.start).y) > kDragThreshold)
            g.dragging = true;
        break;
    case Grab::Body:
        break;
    }
    g.last = p;
}

void Interface::up(ContactTools& tools, int source, uint32_t id) {
    const auto it = grabs_.find(key(source, id));
    if (it == grabs_.end())
        return tools.up(id);
    const uint64_t released = it->first;
    const Grab g = it->second;
    grabs_.erase(it);
    // What a lift does to the canvas (a layer, undo, redo) may fail: a spilled layer that cannot
    // be read back, an operation the canvas refuses. The canvas is left as it was, the artist
    // sees the reason in the log, and the wall goes on.
    try {
        release(released, g, g.last);
    } catch (const CanvasError& e) {
        spdlog::warn("interface: {}", e.what());
    } catch (const InputError& e) {
        spdlog::error("interface: {}", e.what());
    }
}

void Interface::drop(const Grab& g, glm::vec2 p) {
    Palette& palette = state_.palettes[g.palette];
    const glm::vec2 l = palette.toLocal(p);
    const int from = g.blob ? blobIndex(palette, g.blob) : -1;
    if (g.blob && from < 0)
        return; // the blob went meanwhile (another hand mixed it away)
    if (Palette::inMixingArea(l)) {
        if (const int onto = palette.blobAt(l, from); onto >= 0) {
            // Paint on paint: the colour tool's RYB mix at half weight, with a gradient bar
            // from the colour that was there to the mixture.
            Blob& target = palette.blobs[size_t(onto)];
            target.original = target.colour;
            target.colour = target.colour + 0.5f * (g.colour - target.colour);
            target.mixed = true;
            if (from >= 0)
                palette.blobs.erase(palette.blobs.begin() + from);
            pick(g.palette, target.colour);
            return;
        }
        const glm::vec2 at = glm::clamp(l, kMixCentre - kMixHalf + glm::vec2(kBlobRadius),
                                        kMixCentre + kMixHalf - glm::vec2(kBlobRadius));
        if (from >= 0) {
            palette.blobs[size_t(from)].at = at;
            return;
        }
        if (palette.blobs.size() >= kMaxBlobs)
            palette.blobs.erase(palette.blobs.begin()); // the oldest dries up
        uint32_t next = 1;
        for (const Blob& b : palette.blobs)
            next = std::max(next, b.id + 1);
        palette.blobs.push_back(Blob{next, at, g.colour, g.colour, false});
        ++actions_;
        return;
    }
    if (from >= 0 && !Palette::inBody(l)) {
        palette.blobs.erase(palette.blobs.begin() + from); // wiped off the palette
        ++actions_;
    }
}

void Interface::release(uint64_t k, const Grab& g, glm::vec2 p) {
    Palette& palette = state_.palettes[g.palette];
    switch (g.kind) {
    case Grab::Paint:
        if (g.dragging)
            drop(g, p);
        break;
    case Grab::Menu: {
        PieMenu& menu = menus_[g.palette];
        if (!menu.isOpen() || menu.key() != k)
            break;
        if (const MenuItem* item = menu.up(p))
            choose(g.palette, *item);
        break;
    }
    case Grab::Button: {
        // Buttons act when the touch lifts on them (slide off to change your mind).
        const PaletteHit h = palette.hit(palette.toLocal(p), layerRows());
        if (g.hit.part == PaletteHit::PanelRow && g.dragging) {
            if (h.part == PaletteHit::PanelRow || h.part == PaletteHit::PanelEye) {
                const uint32_t layer = layerAtRow(g.hit.index), target = layerAtRow(h.index);
                if (layer && target && layer != target) {
                    canvas_->moveLayer(layer, canvas_->layerIndex(target));
                    ++actions_;
                }
            }
            break;
        }
        if (h.part != g.hit.part || h.index != g.hit.index)
            break;
        ++actions_;
        switch (h.part) {
        case PaletteHit::LayersButton:
            palette.panelOpen = !palette.panelOpen;
            break;
        case PaletteHit::UndoButton:
            canvas_->undo();
            break;
        case PaletteHit::RedoButton:
            canvas_->redo();
            break;
        case PaletteHit::PanelAdd:
            layerAction(MenuAction::AddLayer);
            break;
        case PaletteHit::PanelRemove:
            layerAction(MenuAction::RemoveLayer);
            break;
        case PaletteHit::PanelDim:
            layerAction(MenuAction::ToggleDim);
            break;
        case PaletteHit::PanelEye:
            if (const uint32_t layer = layerAtRow(h.index))
                canvas_->setLayerVisible(layer, !canvas_->findLayer(layer)->visible);
            break;
        case PaletteHit::PanelRow:
            if (const uint32_t layer = layerAtRow(h.index))
                canvas_->activateLayer(layer);
            break;
        default:
            break;
        }
        break;
    }
    default:
        break;
    }
}

void Interface::choose(size_t palette, const MenuItem& item) {
    ToolSettings& t = canvas_->parameters().users[size_t(state_.palettes[palette].user)];
    ++actions_;
    switch (item.action) {
    case MenuAction::None:
        return;
    case MenuAction::Tool:
        t.tool = ToolKind(item.arg);
        break;
    case MenuAction::SizeMode:
        t.tool = ToolKind::Size, t.sizeMode = SizeMode(item.arg);
        break;
    case MenuAction::Orientation:
        t.tool = ToolKind::Orientation, t.orientationMode = OrientationMode(item.arg);
        break;
    case MenuAction::Motion:
        t.tool = ToolKind::Motion, t.motionMode = MotionMode(item.arg);
        break;
    case MenuAction::Create:
        t.tool = ToolKind::Create;
        t.createKind = PrimitiveKind(item.arg);
        t.createTexture = uint16_t(item.arg2);
        break;
    case MenuAction::Line:
        t.tool = ToolKind::Line;
        t.createTexture = uint16_t(item.arg2);
        break;
    case MenuAction::Process:
        t.tool = ToolKind(item.arg), t.buffer = ProcessBuffer(item.arg2);
        break;
    case MenuAction::ToggleDirect:
        t.direct = !t.direct;
        break;
    case MenuAction::ShowBuffer:
        canvas_->parameters().shownBuffer = uint8_t(item.arg);
        break;
    case MenuAction::LoadPicture:
        loadPicture(ImageTarget(item.arg));
        return;
    case MenuAction::LayerPanel:
        state_.palettes[palette].panelOpen = !state_.palettes[palette].panelOpen;
        return;
    default:
        layerAction(item.action);
        return;
    }
    canvas_->markParametersChanged();
}

void Interface::loadPicture(ImageTarget into) {
    if (state_.picture.empty() || !canvas_->hasActiveLayer()) {
        spdlog::warn("menu: no picture to load (the config's \"sourceImage\")");
        return;
    }
    SourceImageOptions o{state_.pictureBlur};
    o.into = into;
    try {
        loadSourceImage(state_.picture, canvas_->activeStack(), o);
    } catch (const InputError& e) { // a gesture never throws: the canvas stays as it was
        spdlog::error("{}", e.what());
    }
}

void Interface::layerAction(MenuAction action) {
    Canvas& c = *canvas_;
    if (!c.hasActiveLayer() && action != MenuAction::AddLayer)
        return;
    const uint32_t active = c.hasActiveLayer() ? c.activeLayer().id : 0;
    const int index = active ? c.layerIndex(active) : 0;
    const int count = int(c.layers().size());
    switch (action) {
    case MenuAction::AddLayer: {
        // Named after the next free number; the new layer becomes the one painted into.
        int n = count + 1;
        while (c.findLayer("layer " + std::to_string(n)))
            ++n;
        c.addLayer("layer " + std::to_string(n), {}, true);
        break;
    }
    case MenuAction::RemoveLayer:
        if (count > 1)
            c.removeLayer(active);
        break;
    case MenuAction::LayerUp:
        if (index + 1 < count)
            c.moveLayer(active, index + 1);
        break;
    case MenuAction::LayerDown:
        if (index > 0)
            c.moveLayer(active, index - 1);
        break;
    case MenuAction::NextLayer:
        c.activateLayer(c.layers()[size_t((index + 1) % count)]->id);
        break;
    case MenuAction::ToggleLayerVisible:
        c.setLayerVisible(active, !c.activeLayer().visible);
        break;
    case MenuAction::ToggleDim:
        c.parameters().dimInactiveLayers = !c.parameters().dimInactiveLayers;
        c.markParametersChanged();
        break;
    default:
        break;
    }
}

void routeDown(Interface* ui, ContactTools& tools, int source, uint32_t id, glm::vec2 p, int user) {
    if (ui)
        ui->down(tools, source, id, p, user);
    else
        tools.down(id, p, user);
}
void routeMove(Interface* ui, ContactTools& tools, int source, uint32_t id, glm::vec2 p) {
    if (ui)
        ui->move(tools, source, id, p);
    else
        tools.move(id, p);
}
void routeUp(Interface* ui, ContactTools& tools, int source, uint32_t id) {
    if (ui)
        ui->up(tools, source, id);
    else
        tools.up(id);
}

} // namespace npr::ui
