// GlfwWindow over GLFW 3.3.
#include "render/glfw_window.h"

#include "render/headless_egl.h"

// epoxy before GLFW, whose header would bring in GL/gl.h otherwise.
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

namespace npr {
namespace {

GlfwWindow* self(GLFWwindow* w) {
    return static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w));
}

bool initGlfw() {
    static bool ok = [] {
        glfwSetErrorCallback(
            [](int code, const char* text) { spdlog::warn("GLFW error {}: {}", code, text); });
        return glfwInit() == GLFW_TRUE;
    }();
    return ok;
}

} // namespace

bool GlfwWindow::displayAvailable() {
    const char* x = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!x || !*x) && (!wayland || !*wayland))
        return false;
    return initGlfw();
}

GlfwWindow::GlfwWindow(const WindowOptions& o) {
    if (!initGlfw())
        throw GlError("GLFW cannot start: no display");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWmonitor* monitor = nullptr;
    int width = o.width, height = o.height;
    if (o.fullscreen) {
        int count = 0;
        GLFWmonitor** monitors = glfwGetMonitors(&count);
        if (o.monitor < 0 || o.monitor >= count)
            throw GlError("fullscreen on monitor " + std::to_string(o.monitor) + ": there are " +
                          std::to_string(count));
        monitor = monitors[o.monitor];
        const GLFWvidmode* mode = glfwGetVideoMode(monitor);
        width = mode->width;
        height = mode->height;
    }
    window_ = glfwCreateWindow(width, height, o.title.c_str(), monitor, nullptr);
    if (!window_)
        throw GlError("no OpenGL 4.5 core window (" + std::to_string(width) + "x" +
                      std::to_string(height) + ")");
    glfwSetWindowUserPointer(window_, this);
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(o.vsync ? 1 : 0);
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
        if (self(w)->onMouseButton)
            self(w)->onMouseButton(button, action == GLFW_PRESS);
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) {
        if (!self(w)->onCursor)
            return;
        int ww, wh, fw, fh;
        glfwGetWindowSize(w, &ww, &wh);
        glfwGetFramebufferSize(w, &fw, &fh);
        self(w)->onCursor(x * fw / std::max(ww, 1), y * fh / std::max(wh, 1));
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
        if (self(w)->onScroll)
            self(w)->onScroll(dy);
    });
    glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
        if (self(w)->onDrop)
            self(w)->onDrop(std::vector<std::string>(paths, paths + count));
    });
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
        if (self(w)->onKey && action != GLFW_REPEAT)
            self(w)->onKey(key, action == GLFW_PRESS);
    });
    spdlog::info("window {}x{}: {}", width, height,
                 reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
}

GlfwWindow::~GlfwWindow() {
    if (window_)
        glfwDestroyWindow(window_);
}

void GlfwWindow::makeCurrent() {
    glfwMakeContextCurrent(window_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

int GlfwWindow::width() const {
    int w, h;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
}

int GlfwWindow::height() const {
    int w, h;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
}

void GlfwWindow::present() {
    glfwSwapBuffers(window_);
}
bool GlfwWindow::shouldClose() const {
    return glfwWindowShouldClose(window_);
}
void GlfwWindow::requestClose() {
    glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void GlfwWindow::pollEvents() {
    glfwPollEvents();
}
void GlfwWindow::setTitle(const std::string& title) {
    glfwSetWindowTitle(window_, title.c_str());
}

void GlfwWindow::cursor(double& x, double& y) const {
    glfwGetCursorPos(window_, &x, &y);
    int ww, wh, fw, fh;
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fw, &fh);
    x *= double(fw) / std::max(ww, 1);
    y *= double(fh) / std::max(wh, 1);
}

} // namespace npr
