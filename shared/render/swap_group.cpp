// Swap groups through GLX (epoxy's entry points); X11's headers stay inside this file.
#include "render/swap_group.h"

#include "render/glfw_window.h"
#include "render/headless_egl.h"

#include <epoxy/glx.h>

namespace npr {
namespace {

struct GlxWindow {
    Display* display = nullptr;
    GLXDrawable drawable = 0;
    int screen = 0;
};

/// The window's GLX display and drawable, read from its context once it is current (GLFW
/// makes GLX contexts on X11; on Wayland or with EGL there is no current GLX display).
GlxWindow glxOf(GlfwWindow& window) {
    window.makeCurrent();
    GlxWindow g;
    g.display = glXGetCurrentDisplay();
    if (!g.display)
        return g;
    g.drawable = glXGetCurrentDrawable();
    g.screen = DefaultScreen(g.display);
    return g;
}

} // namespace

SwapGroupSupport querySwapGroup(GlfwWindow& window) {
    SwapGroupSupport s;
    const GlxWindow g = glxOf(window);
    if (!g.display || !g.drawable) {
        s.why =
            "the window is not an X11 window with a GLX context (swap groups are a GLX extension)";
        return s;
    }
    if (!epoxy_has_glx_extension(g.display, g.screen, "GLX_NV_swap_group")) {
        const char* vendor = glXQueryServerString(g.display, g.screen, GLX_VENDOR);
        s.why = "the OpenGL driver does not offer GLX_NV_swap_group (" +
                std::string(vendor ? vendor : "this") + " GLX has no swap groups)";
        return s;
    }
    GLuint groups = 0, barriers = 0;
    if (!glXQueryMaxSwapGroupsNV(g.display, g.screen, &groups, &barriers) || groups == 0) {
        s.why = "GLX_NV_swap_group is listed but the driver offers no swap group";
        return s;
    }
    s.available = true;
    s.maxGroups = groups;
    s.maxBarriers = barriers;
    return s;
}

void joinSwapGroup(GlfwWindow& window, unsigned group, unsigned barrier) {
    const GlxWindow g = glxOf(window);
    if (!g.display || !glXJoinSwapGroupNV(g.display, g.drawable, group))
        throw GlError("glXJoinSwapGroupNV refused group " + std::to_string(group));
    if (barrier && !glXBindSwapBarrierNV(g.display, group, barrier))
        throw GlError("glXBindSwapBarrierNV refused barrier " + std::to_string(barrier));
}

} // namespace npr
