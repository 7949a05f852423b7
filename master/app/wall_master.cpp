// The wall master.
#include "app/wall_master.h"

#include "app/canvas_mirror.h"
#include "app/desktop_config.h"
#include "render/glfw_window.h"
#include "render/headless_egl.h"
#include "tools/contact_tools.h"
#include "broadcast/broadcaster.h"
#include "canvas/document.h"
#include "core/error.h"
#include "journal/journal.h"
#include "session/session_runner.h"
#include "input/input_hub.h"
#include "app/touch_input.h"
#include "tools/source_image.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <ctime>
#include <fstream>
#include <thread>
#include <utility>

namespace npr {

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

using NamedFiles = std::vector<std::pair<std::string, std::filesystem::path>>;

std::string sceneJson(const NamedFiles& strokes, const NamedFiles& images, const std::filesystem::path& background) {
    nlohmann::json j = {{"strokes", nlohmann::json::array()}, {"images", nlohmann::json::array()}, {"background", ""}};
    const auto absolute = [](const std::filesystem::path& p) {
        std::error_code ec;
        const auto a = std::filesystem::absolute(p, ec);
        return (ec ? p : a).lexically_normal().string();
    };
    for (const auto& [name, file] : strokes) j["strokes"].push_back({name, absolute(file)});
    for (const auto& [name, file] : images) j["images"].push_back({name, absolute(file)});
    if (!background.empty()) j["background"] = absolute(background);
    return j.dump();
}

/// The master's own window: the whole canvas, and the mouse paints with user 0's tool.
class MasterView {
public:
    MasterView(const DesktopConfig& config, Canvas& canvas, const NamedFiles& strokes, const NamedFiles& images,
               const std::filesystem::path& background, bool mouse)
        : window_(windowOptions(config)), canvas_(canvas), contacts_(canvas) {
        for (const auto& [name, file] : strokes) renderer_.addTextureFile(name, file, true);
        for (const auto& [name, file] : images) renderer_.addTextureFile(name, file, false);
        if (!background.empty()) {
            try {
                renderer_.setBackgroundImage(readImage(background), float(canvas.config().width), float(canvas.config().height));
            } catch (const InputError& e) {
                spdlog::error("{} (no background picture)", e.what());
            }
        }
        mirror_.reset(canvas);
        if (!mouse) return; // input.windows: false, the window only shows
        window_.onMouseButton = [this](int button, bool pressed) {
            if (button != 0) return;
            double x, y;
            window_.cursor(x, y);
            const glm::vec2 p = toCanvas(x, y);
            stamp();
            mouseDown_ = pressed;
            if (pressed) {
                ui::routeDown(ui_, contacts_, kMouseSource, kMouse, p, 0);
                if (recorder_) recorder_->contactDown(kMouseSource, kMouse, p, 0);
            } else {
                ui::routeUp(ui_, contacts_, kMouseSource, kMouse);
                if (recorder_) recorder_->contactUp(kMouseSource, kMouse);
            }
        };
        window_.onCursor = [this](double x, double y) {
            if (!mouseDown_) return;
            stamp();
            const glm::vec2 p = toCanvas(x, y);
            ui::routeMove(ui_, contacts_, kMouseSource, kMouse, p);
            if (recorder_) recorder_->contactMove(kMouseSource, kMouse, p);
        };
    }
    static constexpr int kMouseSource = 1;
    ContactTools& contacts() { return contacts_; }
    /// When the oldest mouse event since the last call was read (0: none).
    uint64_t takeInputMicros() { return std::exchange(inputMicros_, 0); }
    void setRecorder(InputRecorder* recorder) { recorder_ = recorder; }
    void setInterface(ui::Interface* ui) { ui_ = ui; }
    /// The interface drawn over the canvas in this window too.
    void setOverlay(const Overlay& overlay) {
        window_.makeCurrent();
        renderer_.setOverlay(overlay);
    }
    bool closed() const { return window_.shouldClose(); }
    void pollEvents() { window_.pollEvents(); }
    void show(const ChangeSet& changes, size_t nodes) {
        mirror_.apply(canvas_, changes);
        window_.makeCurrent();
        const auto layers = mirror_.refs(canvas_);
        renderer_.draw(layers, {0, 0, float(canvas_.config().width), float(canvas_.config().height)}, window_.width(), window_.height(),
                       canvas_.parameters().background);
        window_.present();
        if (canvas_.frame() % 15 == 0)
            window_.setTitle("NPR wall master: frame " + std::to_string(canvas_.frame()) + ", " + std::to_string(nodes) + " tile(s) live");
    }

private:
    static constexpr uint32_t kMouse = 1000; // beside the session's contacts
    void stamp() {
        if (!inputMicros_) inputMicros_ = input::monotonicMicros();
    }
    uint64_t inputMicros_ = 0;
    bool mouseDown_ = false;
    static WindowOptions windowOptions(const DesktopConfig& c) {
        WindowOptions w = c.window;
        w.vsync = false; // the wall's rate paces the master
        return w;
    }
    glm::vec2 toCanvas(double x, double y) const {
        return {float(x) * float(canvas_.config().width) / float(std::max(window_.width(), 1)),
                float(y) * float(canvas_.config().height) / float(std::max(window_.height(), 1))};
    }
    GlfwWindow window_;
    Renderer renderer_;
    Canvas& canvas_;
    CanvasMirror mirror_;
    ContactTools contacts_;
    InputRecorder* recorder_ = nullptr;
    ui::Interface* ui_ = nullptr;
};

} // namespace

int runWallMaster(const WallMasterOptions& o) {
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    try {
        const WallConfig wall = loadWallConfig(o.config);
        if (!wall.hasWall()) throw InputError(o.config, "has no wall section");
        const DesktopConfig desktop = loadDesktopConfig(o.config);
        const input::InputConfig inputConfig = input::loadInputConfig(o.config, wall.calibration.touch, wall.canvasWidth, wall.canvasHeight);
        std::unique_ptr<Session> session;
        std::unique_ptr<Canvas> canvas;
        std::unique_ptr<SessionRunner> runner;
        std::string scene;
        NamedFiles strokes, images;
        std::filesystem::path backgroundImage;
        std::unique_ptr<Resumed> resumed;
        if (!o.resume.empty()) {
            resumed = std::make_unique<Resumed>(resumeJournal(o.resume, desktop.undoOptions));
            if (resumed->canvas->config().width != wall.canvasWidth || resumed->canvas->config().height != wall.canvasHeight)
                throw InputError(o.resume, "its canvas does not match the wall's " + std::to_string(wall.canvasWidth) + "x" +
                                               std::to_string(wall.canvasHeight));
            canvas = std::move(resumed->canvas);
            scene = resumed->scene;
            spdlog::info("resumed {} at frame {}: checkpoint of frame {} and {} journaled frame(s) replayed ({} input(s) after the "
                         "last step dropped), state {:016x}",
                         o.resume.string(), canvas->frame(), resumed->checkpointFrame, resumed->replayedFrames, resumed->droppedEvents,
                         canvas->stateHash());
        } else if (!o.session.empty()) {
            session = std::make_unique<Session>(loadSession(o.session));
            if (session->canvas.width != wall.canvasWidth || session->canvas.height != wall.canvasHeight)
                throw InputError(o.session, "its canvas is " + std::to_string(session->canvas.width) + "x" + std::to_string(session->canvas.height) +
                                                " but the wall " + o.config.string() + " tiles a " + std::to_string(wall.canvasWidth) + "x" +
                                                std::to_string(wall.canvasHeight) + " canvas");
            canvas = std::make_unique<Canvas>(session->canvas);
            runner = std::make_unique<SessionRunner>(*session, *canvas);
            strokes = session->strokeTextures, images = session->imageTextures, backgroundImage = session->backgroundImage;
        }
        if (!canvas) {
            canvas = std::make_unique<Canvas>(desktop.canvas);
            LayerDefaults defaults;
            defaults.size = 28;
            canvas->addLayer("layer 1", defaults);
            if (!desktop.sourceImage.empty())
                loadSourceImage(desktop.sourceImage, canvas->activeStack(), SourceImageOptions{desktop.sourceBlur});
            strokes = desktop.strokeTextures, backgroundImage = desktop.backgroundImage;
        }
        if (!resumed) {
            scene = sceneJson(strokes, images, backgroundImage);
            canvas->step();
            canvas->discardPendingChanges();
        } else {
            // The textures the journal's run had: the master window shows them too.
            const nlohmann::json j = nlohmann::json::parse(scene, nullptr, false);
            const auto named = [&](const char* key, NamedFiles& out) {
                if (j.is_object() && j.contains(key) && j[key].is_array())
                    for (const auto& e : j[key])
                        if (e.is_array() && e.size() == 2 && e[0].is_string() && e[1].is_string()) out.emplace_back(e[0], e[1].get<std::string>());
            };
            named("strokes", strokes);
            named("images", images);
            if (j.is_object() && j.contains("background") && j["background"].is_string()) backgroundImage = j["background"].get<std::string>();
        }
        // The palettes: the journal's when resuming, else the config's; the menu offers the
        // session's textures after the built-in ones.
        // A session brings its own palettes (or none), so it plays the same under any config.
        ui::InterfaceState uiState = resumed   ? resumed->interface
                                     : session ? (session->hasInterface ? session->interface : ui::InterfaceState{})
                                               : ui::loadInterfaceConfig(o.config, wall.canvasWidth, wall.canvasHeight);
        if (!resumed) {
            for (const auto& [name, file] : strokes)
                if (uiState.strokeTextures.size() < 8) uiState.strokeTextures.push_back(name);
            for (const auto& [name, file] : images)
                if (uiState.imageTextures.size() < 8) uiState.imageTextures.push_back(name);
        }
        ui::Interface interface(*canvas, uiState);
        if (desktop.undo) canvas->enableUndo(desktop.undoOptions); // after a resume it starts empty
        if (runner) runner->setInterface(&interface);
        Overlay overlay;
        std::vector<uint8_t> overlayBytes, shownOverlay;
        std::unique_ptr<MasterView> view;
        if (!o.headless && GlfwWindow::displayAvailable()) {
            try {
                view = std::make_unique<MasterView>(desktop, *canvas, strokes, images, backgroundImage, inputConfig.windows);
            } catch (const GlError& e) {
                spdlog::warn("no master window ({}): running headless", e.what());
            }
        }
        WallBroadcaster broadcaster(wall, {scene, o.hashLog});
        broadcaster.reset(*canvas);
        broadcaster.logState(*canvas); // the hash log starts with the state the wall starts from
        std::unique_ptr<Journal> journal;
        if (view && resumed) view->contacts().restore(resumed->contacts[MasterView::kMouseSource]);
        if (view) view->setInterface(&interface);
        // Touch: the config's sources, and the mouse in the tiles' windows.
        TouchInput touch(*canvas, inputConfig);
        if (resumed) touch.contacts().restore(resumed->contacts[TouchInput::kSource]);
        touch.setInterface(&interface);
        if (inputConfig.windows)
            broadcaster.setInputHandler([&touch](const InputMessage& m) { touch.fromWindow(m); });
        const fs::path journalDir = !o.resume.empty() ? o.resume : wall.journalDir;
        if (!journalDir.empty() && o.resume.empty() && hasJournal(journalDir)) {
            // A fresh start never overwrites a painting: the old journal is kept beside.
            const std::time_t now = std::time(nullptr);
            char stamp[32];
            std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
            fs::path kept = journalDir;
            kept += std::string("-") + stamp;
            std::error_code ec;
            fs::rename(journalDir, kept, ec);
            if (ec) throw InputError(journalDir, "holds an earlier run's journal that cannot be moved aside: " + ec.message());
            spdlog::warn("{} held an earlier run's journal: kept as {} (resume it with --resume {})", journalDir.string(), kept.string(),
                         kept.string());
        }
        if (!journalDir.empty()) {
            std::map<int, const ContactTools*> sources;
            if (runner) sources[0] = &runner->contacts();
            if (view) sources[MasterView::kMouseSource] = &view->contacts();
            sources[TouchInput::kSource] = &touch.contacts();
            journal = std::make_unique<Journal>(journalDir, wall.checkpointSeconds, *canvas, sources, scene, &interface,
                                                wall.journalKeepHistory);
            if (runner) runner->setRecorder(journal.get(), 0);
            if (view) view->setRecorder(journal.get());
            touch.setRecorder(journal.get());
            spdlog::info("journal in {} (checkpoint every {} s); after a crash: npr-master --config {} --resume {}", journalDir.string(),
                         wall.checkpointSeconds, o.config.string(), journalDir.string());
        }
        const uint64_t frames = o.frames ? o.frames : (session ? session->length : 0);
        const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / wall.rate));
        if (o.startDelaySeconds > 0) {
            // Let the tiles join first (each is in the barrier once it has drawn the snapshot).
            const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.startDelaySeconds));
            while (Clock::now() < until && broadcaster.readyNodes() < wall.tiles.size())
                broadcaster.serve(*canvas, std::min(until, Clock::now() + std::chrono::milliseconds(50)));
            spdlog::info("{} of {} tile(s) ready", broadcaster.readyNodes(), wall.tiles.size());
        }
        spdlog::info("wall master: {} tile(s), {} Hz, {}", wall.tiles.size(), wall.rate,
                     frames ? std::to_string(frames) + " frames" : std::string("until stopped"));
        touch.start();
        auto next = Clock::now();
        const uint64_t progressEvery = frames ? std::max<uint64_t>(1, frames / 10) : uint64_t(wall.rate * 10);
        uint64_t f = 0;
        for (; (frames == 0 || f < frames) && !gStop; ++f) {
            uint64_t inputMicros = 0;
            if (view) {
                view->pollEvents();
                if (view->closed()) break;
                inputMicros = view->takeInputMicros();
            }
            if (runner) runner->applyFrame(f);
            inputMicros = oldest(inputMicros, touch.apply());
            // The palettes as the inputs left them: to the nodes when they changed.
            interface.buildOverlay(overlay);
            encodeOverlay(overlay, overlayBytes);
            broadcaster.setOverlay(overlayBytes);
            if (view && overlayBytes != shownOverlay) {
                view->setOverlay(overlay);
                shownOverlay = overlayBytes;
            }
            const ChangeSet& changes = canvas->step();
            broadcaster.logState(*canvas);
            // Journaled before it is published: what the wall shows survives a crash.
            if (journal) journal->stepped(*canvas);
            broadcaster.frame(*canvas, changes, inputMicros);
            if (view) view->show(changes, broadcaster.liveNodes());
            next += period;
            if (next < Clock::now()) next = Clock::now(); // behind: no catch-up burst
            broadcaster.serve(*canvas, next);
            if ((f + 1) % progressEvery == 0)
                spdlog::info("frame {} of {}: {} node(s) live", f + 1, frames ? std::to_string(frames) : std::string("an open run"),
                             broadcaster.liveNodes());
        }
        broadcaster.bye(*canvas);
        if (!o.save.empty()) saveDocument(*canvas, o.save);
        nlohmann::json stats = broadcaster.stats();
        stats["input"] = touch.statsJson();
        if (!o.statsJson.empty()) {
            std::ofstream out(o.statsJson, std::ios::trunc);
            out << stats.dump(2) << "\n";
            if (!out) throw InputError(o.statsJson, "cannot write the stats file");
        }
        spdlog::info("wall master done: {} frames, {} barrier timeouts, {} snapshots, {:.1f} KB on the wire", f,
                     stats["barrierTimeouts"].get<uint64_t>(), stats["snapshots"].get<uint64_t>(), double(stats["wireBytes"].get<uint64_t>()) / 1e3);
        return 0;
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const CanvasError& e) {
        spdlog::error("{}: {}", o.session.string(), e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("wall master: {}", e.what());
        return 1;
    }
}

} // namespace npr
