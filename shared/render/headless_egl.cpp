// HeadlessEgl: EGL_PLATFORM_SURFACELESS_MESA, a 4.5 core context, an RGBA8 framebuffer.
#include "render/headless_egl.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <string>

namespace npr {

namespace {
std::string eglErrorText() {
    char buf[32];
    std::snprintf(buf, sizeof buf, "EGL error 0x%04x", eglGetError());
    return buf;
}
} // namespace

namespace {
/// The surfaceless display, initialised once per process and never terminated: terminating
/// unloads Mesa's driver, which the next context would load again (and its allocations would
/// then belong to no module a leak checker can name).
EGLDisplay surfacelessDisplay() {
    static EGLDisplay display = [] {
        // The EXT entry point: before a display exists the EGL version is unknown, but client
        // extensions are (EGL_EXT_platform_base, EGL_MESA_platform_surfaceless).
        if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
            throw GlError(
                "EGL lacks EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
        EGLDisplay d =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d == EGL_NO_DISPLAY)
            throw GlError("no EGL surfaceless display");
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor))
            throw GlError("eglInitialize failed: " + eglErrorText());
        spdlog::debug("EGL {}.{} surfaceless", major, minor);
        return d;
    }();
    return display;
}
} // namespace

HeadlessEgl::HeadlessEgl(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
        throw GlError("headless target size " + std::to_string(width) + "x" +
                      std::to_string(height) + " is outside 1..16384");
    EGLDisplay display = surfacelessDisplay();
    display_ = display;
    if (!eglBindAPI(EGL_OPENGL_API))
        throw GlError("EGL cannot bind desktop OpenGL: " + eglErrorText());
    // Surfaceless has no window configs; EGL matches EGL_WINDOW_BIT unless told otherwise.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint count = 0;
    if (!eglChooseConfig(display, configAttribs, &config, 1, &count) || count == 0)
        throw GlError("no EGL config for desktop OpenGL: " + eglErrorText());
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT)
        throw GlError("no OpenGL 4.5 core context: " + eglErrorText());
    context_ = context;
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        throw GlError("eglMakeCurrent without a surface failed: " + eglErrorText());

    glCreateTextures(GL_TEXTURE_2D, 1, &colour_);
    glTextureStorage2D(colour_, 1, GL_RGBA8, width, height);
    glCreateFramebuffers(1, &framebuffer_);
    glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, colour_, 0);
    if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw GlError("offscreen framebuffer incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    spdlog::debug("headless OpenGL: {} ({}x{})",
                  reinterpret_cast<const char*>(glGetString(GL_RENDERER)), width, height);
}

HeadlessEgl::~HeadlessEgl() {
    if (context_) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
        if (framebuffer_)
            glDeleteFramebuffers(1, &framebuffer_);
        if (colour_)
            glDeleteTextures(1, &colour_);
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
    }
}

void HeadlessEgl::makeCurrent() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
}

} // namespace npr
