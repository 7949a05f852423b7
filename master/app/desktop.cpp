// Desktop mode: the window, the mouse as contact 0 of user 0, keys for tools, modes, layers.
#include "app/desktop.h"

#include "app/canvas_mirror.h"
#include "app/desktop_config.h"
#include "app/master_config.h"
#include "app/render_canvas.h"
#include "app/touch_input.h"
#include "canvas/buffer_view.h"
#include "canvas/document.h"
#include "canvas/texture_folder.h"
#include "core/error.h"
#include "render/canvas_window.h"
#include "render/glfw_window.h"
#include "render/headless_egl.h"
#include "tools/contact_tools.h"
#include "tools/source_image.h"

#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace npr {

const char* const kDesktopKeys =
    "Desktop keys: 1 colour, 2 size, 3 orientation, 4 shape, 5 motion, 6 eraser, 7 create, 8 line; "
    "M next mode (orientation, motion, size); K next primitive kind; T next texture; C next paint "
    "colour; "
    "[ ] or the scroll wheel radius; - = strength; N new layer; L next layer; H hide/show layer; "
    "D dim inactive layers; I load the source image into the layer's colour buffer, or the one U "
    "picks (orientation, size, shape, colour in turn); B show the layer's buffers in turn; 9 blur, "
    "sharpen, smear in "
    "turn; P the buffer they process (colour, size, orientation, shape, all); G direct mode on or "
    "off; Z undo; "
    "Y redo; S save; O "
    "open; Esc quit. "
    "The palette on the canvas does all of this with the mouse alone.";

namespace {

constexpr glm::vec3 kPaints[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},          {1, 1, 0},
                                 {0, 1, 1}, {1, 0, 1}, {0.3f, 0.3f, 0.3f}, {0, 0, 0}};

class Desktop {
  public:
    Desktop(const DesktopConfig& config, const input::InputConfig& input, GlContext& context,
            GlfwWindow* window)
        : config_(config), input_(input), context_(context), window_(window),
          canvas_(std::make_unique<Canvas>(config.canvas)),
          contacts_(std::make_unique<ContactTools>(*canvas_)),
          touch_(std::make_unique<TouchInput>(*canvas_, input)),
          ui_(std::make_unique<ui::Interface>(*canvas_, config.interface)) {
        touch_->setInterface(ui_.get());
        // The config's textures are the canvas's (documents carry them); the renderer follows
        // the canvas's library every frame, so a capture shows at once.
        for (const auto& [name, file] : config.strokeTextures)
            addTextureFile(canvas_->textures(), name, file, TextureKind::Stroke);
        textureDir_ = watchTextureDir(config.textureDir, canvas_->textures());
        loadScene(renderer_, {{}, {}, config.backgroundImage}, config.canvas.width,
                  config.canvas.height);
        LayerDefaults defaults;
        defaults.size = 28;
        defaults.angleJitter = 0.15f;
        defaults.sizeJitter = 0.2f;
        canvas_->addLayer("layer 1", defaults);
        if (config.undo)
            canvas_->enableUndo(config.undoOptions);
        if (!config.sourceImage.empty())
            loadSource();
        ToolSettings& t = tool();
        t.tool = ToolKind::Create;
        t.radius = 40;
        t.density = 25;
        canvas_->step();
        mirror_.reset(*canvas_);
        if (window_)
            bindInput();
    }

    void frame(const std::filesystem::path& dump) {
        touch_->apply(); // touch screens and TUIO, each contact its own tool
        if (textureDir_)
            textureDir_->poll(canvas_->textures()); // a picture dropped there joins the menus
        ui_->buildOverlay(overlay_);
        mirror_.apply(*canvas_, canvas_->step());
        context_.makeCurrent();
        syncTextures(renderer_, canvas_->textures());
        if (overlay_ != shownOverlay_) {
            renderer_.setOverlay(overlay_);
            shownOverlay_ = overlay_;
        }
        auto layers = mirror_.refs(*canvas_);
        if (showBuffer())
            layers.clear(); // the buffer's picture alone, the palette over it
        renderer_.draw(layers,
                       {0, 0, float(canvas_->config().width), float(canvas_->config().height)},
                       context_.width(), context_.height(), canvas_->parameters().background);
        if (!dump.empty()) {
            char name[32];
            std::snprintf(name, sizeof name, "frame-%06llu.png",
                          static_cast<unsigned long long>(canvas_->frame()));
            writeImage(dump / name, renderer_.readPixels(context_.width(), context_.height()));
        }
        context_.present();
        ++frames_;
        const auto now = std::chrono::steady_clock::now();
        if (window_ && now - lastTitle_ > std::chrono::milliseconds(500)) {
            const double fps = double(frames_ - titleFrames_) /
                               std::chrono::duration<double>(now - lastTitle_).count();
            lastTitle_ = now;
            titleFrames_ = frames_;
            window_->setTitle(status(fps));
        }
    }

    uint64_t frames() const { return frames_; }
    Canvas& canvas() { return *canvas_; }
    Renderer& renderer() { return renderer_; }
    std::vector<GpuLayerRef> layers() const { return mirror_.refs(*canvas_); }

  private:
    ToolSettings& tool() { return canvas_->parameters().users[0]; }

    std::string status(double fps) {
        const ToolSettings& t = tool();
        std::string mode;
        if (t.tool == ToolKind::Orientation)
            mode = std::string(" ") + toString(t.orientationMode);
        if (t.tool == ToolKind::Motion)
            mode = std::string(" ") + toString(t.motionMode);
        if (t.tool == ToolKind::Size)
            mode = std::string(" ") + toString(t.sizeMode);
        if (t.tool == ToolKind::Create)
            mode =
                std::string(" ") + toString(t.createKind) + " #" + std::to_string(t.createTexture);
        size_t prims = 0;
        for (const auto& l : canvas_->layers())
            prims += l->primitives.liveCount();
        return config_.window.title + " | " + toString(t.tool) + mode + " r" +
               std::to_string(int(t.radius)) + " s" + std::to_string(int(t.strength * 100)) +
               "% | " + canvas_->activeLayer().name +
               (canvas_->activeLayer().visible ? "" : " (hidden)") + " | " + std::to_string(prims) +
               " primitives | " + std::to_string(int(fps + 0.5)) + " fps";
    }

    /// A point of the window (0..1 across it) on the canvas (an opened document may change its
    /// size).
    glm::vec2 toCanvas(double fx, double fy) const {
        return {float(fx) * float(canvas_->config().width),
                float(fy) * float(canvas_->config().height)};
    }

    /// B: the active layer's buffers in turn (colour, size, orientation, shape, motion), then
    /// the canvas again; the palette's "process > view" sets the same (the parameter buffer's
    /// shownBuffer).
    void nextBufferView() {
        uint8_t& shown = canvas_->parameters().shownBuffer;
        shown = uint8_t((shown + 1) % (kBufferViewCount + 1));
        spdlog::info("showing {}", shown ? std::string("the ") + toString(BufferView(shown - 1)) +
                                               " buffer of the active layer (B: next)"
                                         : std::string("the canvas"));
    }

    /// While a buffer is shown, its picture (drawn again every 6 frames: the tools change it)
    /// is the renderer's background. False when the canvas is shown.
    bool showBuffer() {
        const uint8_t shown = canvas_->parameters().shownBuffer;
        if (shown != shownView_) { // chosen by B or from the palette
            shownView_ = shown, shownAt_ = 0;
            renderer_.setBackgroundImage({}, 0, 0);
            if (!shown)
                loadScene(renderer_, {{}, {}, config_.backgroundImage}, canvas_->config().width,
                          canvas_->config().height);
        }
        if (!shown)
            return false;
        if (shownAt_ == 0 || frames_ >= shownAt_ + 6) {
            const auto [w, h] = bufferViewSize(canvas_->config().width, canvas_->config().height);
            renderer_.setBackgroundImage(
                renderBufferView(canvas_->activeStack(), BufferView(shown - 1), w, h,
                                 bufferViewSpacing(w, h)),
                float(canvas_->config().width), float(canvas_->config().height), true);
            shownAt_ = std::max<uint64_t>(1, frames_);
        }
        return true;
    }

    void loadSource() {
        try {
            SourceImageOptions o{config_.sourceBlur};
            o.into = imageTarget_;
            loadSourceImage(config_.sourceImage, canvas_->activeStack(), o);
        } catch (const InputError& e) {
            spdlog::error("{}", e.what());
        }
    }

    void bindInput() {
        pointer_ = std::make_unique<WindowPointer>(
            *window_,
            [this](double fx, double fy) -> std::optional<glm::vec2> { return toCanvas(fx, fy); },
            [this](uint32_t contact, WindowPointer::State state, glm::vec2 p) {
                if (state == WindowPointer::State::Down)
                    ui_->down(*contacts_, kMouseSource, contact, p, 0);
                else if (state == WindowPointer::State::Move)
                    ui_->move(*contacts_, kMouseSource, contact, p);
                else
                    ui_->up(*contacts_, kMouseSource, contact);
            });
        window_->onDrop = [this](const std::vector<std::string>& paths) {
            const std::vector<std::filesystem::path> files(paths.begin(), paths.end());
            if (addDroppedTextures(canvas_->textures(), files, tool().createTexture))
                canvas_->markParametersChanged();
        };
        window_->onScroll = [this](double dy) {
            tool().radius = std::clamp(tool().radius * (dy > 0 ? 1.15f : 1 / 1.15f), 2.0f, 1000.0f);
        };
        window_->onKey = [this](int key, bool pressed) {
            if (!pressed)
                return;
            // An exception must not unwind through GLFW's C callback: report and go on.
            try {
                onKey(key);
            } catch (const InputError& e) {
                spdlog::error("{}", e.what());
            } catch (const CanvasError& e) {
                spdlog::error("{}", e.what());
            }
        };
    }

    void onKey(int key) {
        ToolSettings& t = tool();
        if (key >= GLFW_KEY_1 && key <= GLFW_KEY_8)
            t.tool = ToolKind(key - GLFW_KEY_1);
        switch (key) {
        case GLFW_KEY_M:
            if (t.tool == ToolKind::Orientation)
                t.orientationMode =
                    OrientationMode((int(t.orientationMode) + 1) % kOrientationModeCount);
            if (t.tool == ToolKind::Motion)
                t.motionMode = MotionMode((int(t.motionMode) + 1) % kMotionModeCount);
            if (t.tool == ToolKind::Size)
                t.sizeMode = SizeMode((int(t.sizeMode) + 1) % kSizeModeCount);
            break;
        case GLFW_KEY_K:
            t.createKind = PrimitiveKind((int(t.createKind) + 1) % kPrimitiveKindCount);
            break;
        case GLFW_KEY_T:
            t.createTexture =
                uint16_t((t.createTexture + 1) % std::max(1, renderer_.strokeTextureCount()));
            break;
        case GLFW_KEY_C:
            t.colour = kPaints[paint_++ % std::size(kPaints)];
            break;
        case GLFW_KEY_LEFT_BRACKET:
            t.radius = std::max(2.0f, t.radius / 1.25f);
            break;
        case GLFW_KEY_RIGHT_BRACKET:
            t.radius = std::min(1000.0f, t.radius * 1.25f);
            break;
        case GLFW_KEY_MINUS:
            t.strength = std::max(0.05f, t.strength - 0.1f);
            break;
        case GLFW_KEY_EQUAL:
            t.strength = std::min(1.0f, t.strength + 0.1f);
            break;
        case GLFW_KEY_N:
            canvas_->addLayer("layer " + std::to_string(canvas_->layers().size() + 1),
                              canvas_->activeLayer().defaults, true);
            break;
        case GLFW_KEY_Z:
            canvas_->undo();
            break;
        case GLFW_KEY_Y:
            canvas_->redo();
            break;
        case GLFW_KEY_L: {
            const int i = canvas_->layerIndex(canvas_->activeLayer().id);
            canvas_->activateLayer(canvas_->layers()[size_t(i + 1) % canvas_->layers().size()]->id);
            break;
        }
        case GLFW_KEY_H:
            canvas_->setLayerVisible(canvas_->activeLayer().id, !canvas_->activeLayer().visible);
            break;
        case GLFW_KEY_D:
            canvas_->parameters().dimInactiveLayers = !canvas_->parameters().dimInactiveLayers;
            break;
        case GLFW_KEY_I:
            loadSource();
            break;
        case GLFW_KEY_B:
            nextBufferView();
            break;
        case GLFW_KEY_9: // the tools that process a buffer in turn
            t.tool = t.tool == ToolKind::Blur      ? ToolKind::Sharpen
                     : t.tool == ToolKind::Sharpen ? ToolKind::Smear
                                                   : ToolKind::Blur;
            spdlog::info("tool: {} of the {} buffer (P: the buffer)", toString(t.tool),
                         toString(t.buffer));
            break;
        case GLFW_KEY_P:
            t.buffer = ProcessBuffer((int(t.buffer) + 1) % kProcessBufferCount);
            spdlog::info("blur, sharpen and smear now work on {}", toString(t.buffer));
            break;
        case GLFW_KEY_G:
            t.direct = !t.direct;
            spdlog::info("direct mode {}", t.direct ? "on: tools change the primitives themselves"
                                                    : "off: tools paint the buffers");
            break;
        case GLFW_KEY_U:
            imageTarget_ = ImageTarget((int(imageTarget_) + 1) % kImageTargetCount);
            spdlog::info("I now loads the source image into the {} buffer", toString(imageTarget_));
            break;
        case GLFW_KEY_S:
            save(config_.documentDir);
            break;
        case GLFW_KEY_O:
            open(config_.documentDir);
            break;
        case GLFW_KEY_ESCAPE:
            window_->requestClose();
            break;
        default:
            break;
        }
        canvas_->markParametersChanged();
    }

  public:
    bool save(const std::filesystem::path& dir) {
        if (dir.empty())
            return false;
        try {
            saveDocument(*canvas_, dir);
            return true;
        } catch (const InputError& e) {
            spdlog::error("{}", e.what());
            return false;
        }
    }

    void open(const std::filesystem::path& dir) {
        try {
            auto loaded = loadDocument(dir);
            if (config_.undo)
                loaded->enableUndo(config_.undoOptions);
            contacts_ = std::make_unique<ContactTools>(*loaded);
            touch_.reset(); // its tools point at the canvas being replaced
            canvas_ = std::move(loaded);
            touch_ = std::make_unique<TouchInput>(*canvas_, input_);
            ui_->setCanvas(*canvas_);
            touch_->setInterface(ui_.get());
            mirror_.reset(*canvas_);
        } catch (const InputError& e) {
            spdlog::error("{} (the open canvas is unchanged)", e.what());
        }
    }

  private:
    DesktopConfig config_;
    input::InputConfig input_;
    GlContext& context_;
    GlfwWindow* window_;
    Renderer renderer_;
    std::unique_ptr<Canvas> canvas_;
    std::unique_ptr<ContactTools> contacts_;
    std::unique_ptr<WindowPointer> pointer_; ///< the mouse: a contact per press
    std::unique_ptr<TouchInput> touch_;
    uint8_t shownView_ = 0; ///< the shownBuffer drawn (0: the canvas)
    uint64_t shownAt_ = 0;  ///< the frame its picture was drawn (0: not yet)
    ImageTarget imageTarget_ = ImageTarget::Colour; ///< where I loads the source image
    std::unique_ptr<TextureFolder> textureDir_;     ///< the config's textureDir, watched
    std::unique_ptr<ui::Interface>
        ui_; ///< the palette: the mouse and every touch go through it first
    Overlay overlay_, shownOverlay_;
    static constexpr int kMouseSource = 1;
    CanvasMirror mirror_;
    uint64_t frames_ = 0, titleFrames_ = 0;
    std::chrono::steady_clock::time_point lastTitle_ = std::chrono::steady_clock::now();
    size_t paint_ = 0;
};

} // namespace

int runDesktop(const MasterConfig& master, const DesktopOptions& o) {
    try {
        const DesktopConfig& config = master.desktop;
        const input::InputConfig& input = master.input;
        std::unique_ptr<GlfwWindow> window;
        std::unique_ptr<HeadlessEgl> headless;
        GlContext* context = nullptr;
        if (GlfwWindow::displayAvailable()) {
            window = std::make_unique<GlfwWindow>(config.window);
            context = window.get();
        } else {
            spdlog::warn("no display: running desktop mode headless on EGL for {} frame(s)",
                         o.frames ? o.frames : 1);
            headless = std::make_unique<HeadlessEgl>(config.window.width, config.window.height);
            context = headless.get();
        }
        if (!o.dump.empty())
            std::filesystem::create_directories(o.dump);
        Desktop desktop(config, input, *context, window.get());
        spdlog::info("{}", kDesktopKeys);
        const uint64_t limit = window ? o.frames : std::max<uint64_t>(1, o.frames);
        while (limit == 0 || desktop.frames() < limit) {
            if (window) {
                window->pollEvents();
                if (window->shouldClose())
                    break;
            }
            desktop.frame(o.dump);
        }
        if (!o.render.empty()) {
            context->makeCurrent();
            const auto layers = desktop.layers();
            desktop.renderer().draw(layers,
                                    {0, 0, float(desktop.canvas().config().width),
                                     float(desktop.canvas().config().height)},
                                    context->width(), context->height(),
                                    desktop.canvas().parameters().background);
            writeImage(o.render,
                       desktop.renderer().readPixels(context->width(), context->height()));
        }
        if (!o.save.empty() && !desktop.save(o.save))
            return 1;
        return 0;
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const GlError& e) {
        spdlog::error("{}: {}", o.config.string(), e.what());
        return 1;
    }
}

} // namespace npr
