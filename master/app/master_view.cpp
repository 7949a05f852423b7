// MasterView: the master's window.
#include "app/master_view.h"

#include "app/render_canvas.h"

#include "input/touch_frame.h"
#include "interface/interface.h"
#include "journal/input_recorder.h"

namespace npr {
namespace {

WindowOptions windowOptions(const DesktopConfig& c) {
    WindowOptions w = c.window;
    w.vsync = false; // the wall's rate paces the master
    return w;
}

} // namespace

MasterView::MasterView(const DesktopConfig& config, Canvas& canvas, const SceneFiles& scene,
                       bool mouse)
    : window_(windowOptions(config)), canvas_(canvas), contacts_(canvas) {
    loadScene(renderer_, scene, canvas.config().width, canvas.config().height);
    mirror_.reset(canvas);
    if (!mouse)
        return; // input.windows: false, the window only shows
    pointer_ = std::make_unique<WindowPointer>(
        window_, wholeCanvasMap(canvas.config().width, canvas.config().height),
        [this](uint32_t c, WindowPointer::State s, glm::vec2 p) { this->mouse(c, s, p); });
}

void MasterView::mouse(uint32_t contact, WindowPointer::State state, glm::vec2 p) {
    const bool up = state == WindowPointer::State::Up;
    if (frozen_ && !(up && down_.count(contact)))
        return;
    if (up)
        down_.erase(contact);
    else
        down_.insert(contact);
    if (!inputMicros_)
        inputMicros_ = input::monotonicMicros();
    switch (state) {
    case WindowPointer::State::Down:
        ui::routeDown(ui_, contacts_, kMouseSource, contact, p, 0);
        if (recorder_)
            recorder_->contactDown(kMouseSource, contact, p, 0);
        return;
    case WindowPointer::State::Move:
        ui::routeMove(ui_, contacts_, kMouseSource, contact, p);
        if (recorder_)
            recorder_->contactMove(kMouseSource, contact, p);
        return;
    case WindowPointer::State::Up:
        ui::routeUp(ui_, contacts_, kMouseSource, contact);
        if (recorder_)
            recorder_->contactUp(kMouseSource, contact);
        return;
    }
}

void MasterView::setOverlay(const Overlay& overlay) {
    window_.makeCurrent();
    renderer_.setOverlay(overlay);
}

void MasterView::show(const ChangeSet& changes, size_t nodes) {
    mirror_.apply(canvas_, changes);
    window_.makeCurrent();
    syncTextures(renderer_, canvas_.textures()); // a capture shows at once
    const auto layers = mirror_.refs(canvas_);
    renderer_.draw(layers, {0, 0, float(canvas_.config().width), float(canvas_.config().height)},
                   window_.width(), window_.height(), canvas_.parameters().background);
    window_.present();
    if (canvas_.frame() % 15 == 0)
        window_.setTitle("NPR wall master: frame " + std::to_string(canvas_.frame()) + ", " +
                         std::to_string(nodes) + " tile(s) live");
}

} // namespace npr
