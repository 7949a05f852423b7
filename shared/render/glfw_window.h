// GlfwWindow: an OpenGL 4.5 core window through GLFW (windowed, or fullscreen on monitor N),
// with mouse, scroll and key events handed to callbacks.
#pragma once

#include "render/gl_context.h"

#include <functional>
#include <string>
#include <vector>

struct GLFWwindow;

namespace npr {

struct WindowOptions {
    std::string title = "npr";
    int width = 1400, height = 1050;
    bool fullscreen = false;
    int monitor = 0; ///< for fullscreen: which monitor (0 is the primary)
    bool vsync = true;
};

class GlfwWindow final : public GlContext {
  public:
    /// Throws GlError when there is no display or no OpenGL 4.5 core context.
    explicit GlfwWindow(const WindowOptions& options);
    ~GlfwWindow() override;
    GlfwWindow(const GlfwWindow&) = delete;
    GlfwWindow& operator=(const GlfwWindow&) = delete;

    /// Whether a window system is reachable (DISPLAY or WAYLAND_DISPLAY set and GLFW starts).
    static bool displayAvailable();

    void makeCurrent() override;
    int width() const override;
    int height() const override;
    void present() override;

    bool shouldClose() const;
    void requestClose();
    void pollEvents();
    void setTitle(const std::string& title);
    /// Cursor position in window coordinates, scaled to framebuffer pixels.
    void cursor(double& x, double& y) const;

    std::function<void(int button, bool pressed)> onMouseButton;
    std::function<void(double x, double y)> onCursor; ///< framebuffer pixels
    std::function<void(double dy)> onScroll;
    /// Files dropped on the window (GLFW's drop callback), as the paths it gives.
    std::function<void(const std::vector<std::string>& paths)> onDrop;
    std::function<void(int key, bool pressed)> onKey; ///< GLFW key codes

  private:
    GLFWwindow* window_ = nullptr;
};

} // namespace npr
