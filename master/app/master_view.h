// MasterView: the wall master's own window. It shows the whole canvas as the wall does, and
// its mouse paints through the interface like a touch (journaled as source 1).
#pragma once

#include "app/canvas_mirror.h"
#include "app/desktop_config.h"
#include "render/canvas_window.h"
#include "render/glfw_window.h"
#include "render/renderer.h"
#include "tools/contact_tools.h"

#include <memory>
#include <set>

namespace npr {

class InputRecorder;
struct Overlay;
namespace ui {
class Interface;
}

class MasterView {
  public:
    static constexpr int kMouseSource = 1;

    /// Throws GlError when no window can be opened. `mouse` false (input.windows: false):
    /// the window only shows.
    MasterView(const DesktopConfig& config, Canvas& canvas, const SceneFiles& scene, bool mouse);

    ContactTools& contacts() { return contacts_; }
    /// When the oldest mouse event since the last call was read (0: none).
    uint64_t takeInputMicros() { return std::exchange(inputMicros_, 0); }
    void setRecorder(InputRecorder* recorder) { recorder_ = recorder; }
    void setInterface(ui::Interface* ui) { ui_ = ui; }
    /// The interface drawn over the canvas in this window too.
    void setOverlay(const Overlay& overlay);
    bool closed() const { return window_.shouldClose(); }
    void pollEvents() { window_.pollEvents(); }
    /// While the status page pauses the canvas: new presses and moves are ignored, lifts
    /// still end the gestures that were going on.
    void setFrozen(bool frozen) { frozen_ = frozen; }
    /// The frame's changes mirrored and drawn; the title says how many tiles are live.
    void show(const ChangeSet& changes, size_t nodes);

  private:
    void mouse(uint32_t contact, WindowPointer::State state, glm::vec2 p);

    GlfwWindow window_;
    Renderer renderer_;
    Canvas& canvas_;
    CanvasMirror mirror_;
    ContactTools contacts_;
    std::unique_ptr<WindowPointer> pointer_;
    InputRecorder* recorder_ = nullptr;
    ui::Interface* ui_ = nullptr;
    uint64_t inputMicros_ = 0;
    bool frozen_ = false;
    std::set<uint32_t> down_; ///< the mouse's contacts down
};

} // namespace npr
