// What every window that shows the canvas does alike (desktop mode, the wall master's own
// window, a render node's tile window): its renderer gets the scene's textures and background
// picture the same way, and its mouse becomes contacts on the canvas by one convention.
#pragma once

#include <glm/vec2.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace npr {

class GlfwWindow;
class Renderer;

using NamedFiles = std::vector<std::pair<std::string, std::filesystem::path>>;

/// The user textures (after the built-in ones, in this order) and the background picture.
struct SceneFiles {
    NamedFiles strokes, images;
    std::filesystem::path background;
};

/// The scene as the master sends it to the nodes: JSON with absolute paths.
std::string sceneToJson(const SceneFiles& scene);
/// Back from the master's JSON; entries of the wrong shape are skipped, a text that is not a
/// JSON object is logged and gives no user textures.
SceneFiles sceneFromJson(const std::string& text);

/// Registers the scene's textures in its order, so texture indices mean the same in every
/// window and node, and the background picture over the canvas; a file that cannot be read
/// is named in the log (its primitives draw as plain squares) and the rest still loads.
void loadScene(Renderer& renderer, const SceneFiles& scene, int canvasWidth, int canvasHeight);

/// A window's left mouse button as contacts: each press starts a new contact (ids 1, 2, ...
/// per window, like fingers on a touch frame), moves are sent only while it is down, and the
/// release where it last was on the canvas.
class WindowPointer {
  public:
    enum class State { Down, Move, Up };
    /// From a point of the window (0..1 across its framebuffer, y down) to canvas pixels;
    /// nothing where the window does not show the canvas.
    using MapFn = std::function<std::optional<glm::vec2>(double fx, double fy)>;
    using SendFn = std::function<void(uint32_t contact, State state, glm::vec2 canvas)>;

    /// Binds the window's mouse callbacks; the window must outlive this.
    WindowPointer(GlfwWindow& window, MapFn map, SendFn send);
    WindowPointer(const WindowPointer&) = delete; // the window's callbacks hold `this`
    WindowPointer& operator=(const WindowPointer&) = delete;
    bool down() const { return down_; }

  private:
    bool send(State state, double x, double y);

    GlfwWindow& window_;
    MapFn map_;
    SendFn send_;
    bool down_ = false;
    uint32_t contact_ = 0;
    glm::vec2 last_{0, 0};
};

/// The plain mapping of a window that shows the whole canvas.
WindowPointer::MapFn wholeCanvasMap(int canvasWidth, int canvasHeight);

} // namespace npr
