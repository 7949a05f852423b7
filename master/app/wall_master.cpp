// The wall master: the canvas (resumed from a journal, from a session, or fresh from the
// config) with its palettes, journal and touch input, stepped at the wall's rate, each step
// broadcast to the render nodes through the swap barrier. runWallMaster reads top to bottom:
// start the canvas, the interface, the window, the broadcast, touch and the journal, wait for
// the tiles, run the frames, finish.
#include "app/wall_master.h"

#include "app/desktop_config.h"
#include "app/master_config.h"
#include "app/master_view.h"
#include "app/touch_input.h"
#include "app/wall_operator.h"
#include "broadcast/broadcaster.h"
#include "canvas/document.h"
#include "canvas/texture_folder.h"
#include "core/error.h"
#include "journal/journal.h"
#include "render/headless_egl.h"
#include "session/session_runner.h"
#include "tools/source_image.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <ctime>
#include <fstream>
#include <sys/resource.h>

namespace npr {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
volatile std::sig_atomic_t gStop = 0;
void onSignal(int) {
    gStop = 1;
}

/// What the wall starts from: a resumed journal, a session, or the config's fresh canvas.
struct WallStart {
    std::unique_ptr<Resumed> resumed;
    std::unique_ptr<Session> session;
    std::unique_ptr<Canvas> canvas;
    std::unique_ptr<SessionRunner> runner;
    std::unique_ptr<TextureFolder> textureDir; ///< the config's, watched: into the library
    SceneFiles scene;                          ///< the textures and background the nodes load
    std::string sceneJson;                     ///< as the nodes receive it
};

std::string sizeText(int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

void resumeCanvas(WallStart& s, const WallMasterOptions& o, const WallConfig& wall,
                  const DesktopConfig& desktop) {
    s.resumed = std::make_unique<Resumed>(resumeJournal(o.resume, desktop.undoOptions));
    const CanvasConfig& c = s.resumed->canvas->config();
    if (c.width != wall.canvasWidth || c.height != wall.canvasHeight)
        throw InputError(o.resume, "its canvas does not match the wall's " +
                                       sizeText(wall.canvasWidth, wall.canvasHeight));
    s.canvas = std::move(s.resumed->canvas);
    s.sceneJson = s.resumed->scene;
    s.scene =
        sceneFromJson(s.sceneJson); // the journal's textures: the master window shows them too
    spdlog::info("resumed {} at frame {}: checkpoint of frame {} and {} journaled frame(s) "
                 "replayed ({} input(s) after "
                 "the last step dropped), state {:016x}",
                 o.resume.string(), s.canvas->frame(), s.resumed->checkpointFrame,
                 s.resumed->replayedFrames, s.resumed->droppedEvents, s.canvas->stateHash());
}

void sessionCanvas(WallStart& s, const WallMasterOptions& o, const WallConfig& wall) {
    s.session = std::make_unique<Session>(loadSession(o.session));
    const CanvasConfig& c = s.session->canvas;
    if (c.width != wall.canvasWidth || c.height != wall.canvasHeight)
        throw InputError(o.session, "its canvas is " + sizeText(c.width, c.height) +
                                        " but the wall " + o.config.string() + " tiles a " +
                                        sizeText(wall.canvasWidth, wall.canvasHeight) + " canvas");
    s.canvas = std::make_unique<Canvas>(c);
    s.runner = std::make_unique<SessionRunner>(*s.session, *s.canvas);
    s.scene = {s.session->strokeTextures, s.session->imageTextures, s.session->backgroundImage};
}

void freshCanvas(WallStart& s, const DesktopConfig& desktop) {
    s.canvas = std::make_unique<Canvas>(desktop.canvas);
    LayerDefaults defaults;
    defaults.size = 28;
    s.canvas->addLayer("layer 1", defaults);
    if (!desktop.sourceImage.empty())
        loadSourceImage(desktop.sourceImage, s.canvas->activeStack(),
                        SourceImageOptions{desktop.sourceBlur});
    for (const auto& [name, file] : desktop.strokeTextures) // as a session's: the canvas's too
        addTextureFile(s.canvas->textures(), name, file, TextureKind::Stroke);
    s.scene = {desktop.strokeTextures, {}, desktop.backgroundImage};
}

WallStart startCanvas(const WallMasterOptions& o, const WallConfig& wall,
                      const DesktopConfig& desktop) {
    WallStart s;
    if (!o.resume.empty())
        resumeCanvas(s, o, wall, desktop);
    else if (!o.session.empty())
        sessionCanvas(s, o, wall);
    else
        freshCanvas(s, desktop);
    s.textureDir = watchTextureDir(desktop.textureDir, s.canvas->textures());
    if (!s.resumed) {
        s.sceneJson = sceneToJson(s.scene);
        s.canvas->step();
        s.canvas->discardPendingChanges();
    }
    return s;
}

/// The palettes: the journal's when resuming, else the config's; a session brings its own (or
/// none), so it plays the same under any config. The menu offers the scene's textures after
/// the built-in ones.
ui::InterfaceState startInterface(const WallStart& s, const MasterConfig& config) {
    if (s.resumed)
        return s.resumed->interface;
    ui::InterfaceState ui =
        s.session ? (s.session->hasInterface ? s.session->interface : ui::InterfaceState{})
                  : config.interface;
    for (const auto& [name, file] : s.scene.strokes)
        if (ui.strokeTextures.size() < 8)
            ui.strokeTextures.push_back(name);
    for (const auto& [name, file] : s.scene.images)
        if (ui.imageTextures.size() < 8)
            ui.imageTextures.push_back(name);
    return ui;
}

std::unique_ptr<MasterView> openView(const WallMasterOptions& o, const DesktopConfig& desktop,
                                     WallStart& s, bool mouse) {
    if (o.headless || !GlfwWindow::displayAvailable())
        return nullptr;
    try {
        return std::make_unique<MasterView>(desktop, *s.canvas, s.scene, mouse);
    } catch (const GlError& e) {
        spdlog::warn("no master window ({}): running headless", e.what());
        return nullptr;
    }
}

/// A fresh start never overwrites a painting: an earlier run's journal is moved aside.
void keepEarlierJournal(const fs::path& dir) {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    fs::path kept = dir;
    kept += std::string("-") + stamp;
    std::error_code ec;
    fs::rename(dir, kept, ec);
    if (ec)
        throw InputError(dir, "holds an earlier run's journal that cannot be moved aside: " +
                                  ec.message());
    spdlog::warn("{} held an earlier run's journal: kept as {} (resume it with --resume {})",
                 dir.string(), kept.string(), kept.string());
}

/// Every input source of the canvas, wired to the interface and, when there is one, the journal.
struct WallInputs {
    WallStart& start;
    MasterView* view;
    TouchInput& touch;
};

std::unique_ptr<Journal> openJournal(const WallMasterOptions& o, const WallConfig& wall,
                                     WallInputs in, ui::Interface& interface) {
    const fs::path dir = !o.resume.empty() ? o.resume : wall.journalDir;
    if (dir.empty())
        return nullptr;
    if (o.resume.empty() && hasJournal(dir))
        keepEarlierJournal(dir);
    std::map<int, const ContactTools*> sources;
    if (in.start.runner)
        sources[0] = &in.start.runner->contacts();
    if (in.view)
        sources[MasterView::kMouseSource] = &in.view->contacts();
    sources[TouchInput::kSource] = &in.touch.contacts();
    auto journal =
        std::make_unique<Journal>(dir, wall.checkpointSeconds, *in.start.canvas, sources,
                                  in.start.sceneJson, &interface, wall.journalKeepHistory);
    if (in.start.runner)
        in.start.runner->setRecorder(journal.get(), 0);
    if (in.view)
        in.view->setRecorder(journal.get());
    in.touch.setRecorder(journal.get());
    spdlog::info(
        "journal in {} (checkpoint every {} s); after a crash: npr-master --config {} --resume {}",
        dir.string(), wall.checkpointSeconds, o.config.string(), dir.string());
    return journal;
}

/// The palettes as they start (restored by a resume): in the first snapshots and the hash of
/// the state the wall starts from.
void startOverlay(const ui::Interface& interface, WallBroadcaster& broadcaster) {
    Overlay overlay;
    std::vector<uint8_t> bytes;
    interface.buildOverlay(overlay);
    encodeOverlay(overlay, bytes);
    broadcaster.setOverlay(bytes);
}

/// Lets the tiles join first (each is in the barrier once it has drawn the snapshot).
void waitForTiles(WallBroadcaster& broadcaster, const Canvas& canvas, const WallConfig& wall,
                  double seconds, WallOperator& operatorPage) {
    if (seconds <= 0)
        return;
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(seconds));
    while (Clock::now() < until && broadcaster.readyNodes() < wall.tiles.size()) {
        broadcaster.serve(canvas, std::min(until, Clock::now() + std::chrono::milliseconds(50)));
        operatorPage.serve(); // the page shows the tiles joining
    }
    spdlog::info("{} of {} tile(s) ready", broadcaster.readyNodes(), wall.tiles.size());
}

/// The frame loop's parts, each frame: inputs, the palettes' overlay, step, journal, publish;
/// between frames the status page's requests.
struct WallFrames {
    WallInputs in;
    ui::Interface& interface;
    WallBroadcaster& broadcaster;
    Journal* journal;
    WallOperator& operatorPage;
    Overlay overlay;
    std::vector<uint8_t> overlayBytes, shownOverlay;

    /// The palettes as the inputs left them: to the nodes (and the window) when they changed.
    void publishOverlay() {
        interface.buildOverlay(overlay);
        encodeOverlay(overlay, overlayBytes);
        broadcaster.setOverlay(overlayBytes);
        if (in.view && overlayBytes != shownOverlay) {
            in.view->setOverlay(overlay);
            shownOverlay = overlayBytes;
        }
    }

    enum class Tick { Stepped, Paused, Closed };
    /// One frame: Closed when the master's window was closed, Paused (nothing stepped, touches
    /// ignored) while the status page has paused the canvas.
    Tick frame(uint64_t f) {
        uint64_t inputMicros = 0;
        if (in.view) {
            in.view->setFrozen(operatorPage.paused());
            in.view->pollEvents();
            if (in.view->closed())
                return Tick::Closed;
            inputMicros = in.view->takeInputMicros();
        }
        if (operatorPage.paused()) {
            in.touch.apply(true);
            return Tick::Paused;
        }
        const auto t0 = Clock::now();
        if (in.start.runner)
            in.start.runner->applyFrame(f);
        if (in.start.textureDir) // a picture dropped there: the menus, the journal, the nodes
            in.start.textureDir->poll(in.start.canvas->textures());
        inputMicros = oldest(inputMicros, in.touch.apply());
        publishOverlay();
        Canvas& canvas = *in.start.canvas;
        const ChangeSet& changes = canvas.step();
        operatorPage.stepped(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        broadcaster.logState(canvas);
        if (journal)
            journal->stepped(
                canvas); // before it is published: what the wall shows survives a crash
        broadcaster.frame(canvas, changes, inputMicros);
        if (in.view)
            in.view->show(changes, broadcaster.liveNodes());
        return Tick::Stepped;
    }

    /// Runs `frames` frames (0: until stopped) at the wall's rate; returns how many ran.
    uint64_t run(uint64_t frames, const WallConfig& wall) {
        const auto period = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / wall.rate));
        const uint64_t progressEvery =
            frames ? std::max<uint64_t>(1, frames / 10) : uint64_t(wall.rate * 10);
        auto next = Clock::now();
        uint64_t f = 0;
        while ((frames == 0 || f < frames) && !gStop) {
            const Tick tick = frame(f);
            if (tick == Tick::Closed)
                break;
            f += tick == Tick::Stepped;
            operatorPage.serve();
            next += period;
            if (next < Clock::now())
                next = Clock::now(); // behind: no catch-up burst
            broadcaster.serve(*in.start.canvas, next);
            if (tick == Tick::Stepped && f % progressEvery == 0)
                spdlog::info("frame {} of {}: {} node(s) live", f,
                             frames ? std::to_string(frames) : std::string("an open run"),
                             broadcaster.liveNodes());
        }
        return f;
    }
};

/// The master's own CPU time so far, user and system (the scaling table's "master CPU").
double processCpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto seconds = [](const timeval& t) {
        return double(t.tv_sec) + double(t.tv_usec) / 1e6;
    };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
}

/// After the last frame: bye to the nodes, the document and the stats.
void finishWall(const WallMasterOptions& o, WallBroadcaster& broadcaster, const Canvas& canvas,
                const TouchInput& touch, uint64_t frames) {
    broadcaster.bye(canvas);
    if (!o.save.empty())
        saveDocument(canvas, o.save);
    nlohmann::json stats = broadcaster.stats();
    stats["input"] = touch.statsJson();
    stats["cpuMsPerFrame"] = frames ? processCpuSeconds() * 1000.0 / double(frames) : 0.0;
    if (!o.statsJson.empty()) {
        std::ofstream out(o.statsJson, std::ios::trunc);
        out << stats.dump(2) << "\n";
        if (!out)
            throw InputError(o.statsJson, "cannot write the stats file");
    }
    spdlog::info(
        "wall master done: {} frames, {} barrier timeouts, {} snapshots, {:.1f} KB on the wire",
        frames, stats["barrierTimeouts"].get<uint64_t>(), stats["snapshots"].get<uint64_t>(),
        double(stats["wireBytes"].get<uint64_t>()) / 1e3);
}

int runWall(const MasterConfig& config, const WallMasterOptions& o,
            const std::shared_ptr<op::LogRing>& log) {
    const WallConfig& wall = config.wall;
    if (!wall.hasWall())
        throw InputError(o.config, "has no wall section");
    const DesktopConfig& desktop = config.desktop;
    const input::InputConfig& inputConfig = config.input;
    WallStart start = startCanvas(o, wall, desktop);
    Canvas& canvas = *start.canvas;
    ui::Interface interface(canvas, startInterface(start, config));
    if (desktop.undo)
        canvas.enableUndo(desktop.undoOptions); // after a resume it starts empty
    if (start.runner)
        start.runner->setInterface(&interface);
    const std::unique_ptr<MasterView> view = openView(o, desktop, start, inputConfig.windows);
    WallBroadcaster broadcaster(wall, {start.sceneJson, o.hashLog});
    broadcaster.reset(canvas);
    startOverlay(interface, broadcaster);
    broadcaster.logState(canvas); // the hash log starts with the state the wall starts from
    if (view && start.resumed)
        view->contacts().restore(start.resumed->contacts[MasterView::kMouseSource]);
    if (view)
        view->setInterface(&interface);
    TouchInput touch(canvas,
                     inputConfig); // the config's sources, and the mouse in the tiles' windows
    if (start.resumed)
        touch.contacts().restore(start.resumed->contacts[TouchInput::kSource]);
    touch.setInterface(&interface);
    if (inputConfig.windows)
        broadcaster.setInputHandler([&touch](const InputMessage& m) { touch.fromWindow(m); });
    const WallInputs inputs{start, view.get(), touch};
    const std::unique_ptr<Journal> journal = openJournal(o, wall, inputs, interface);
    WallOperator operatorPage({wall, desktop, canvas, broadcaster, touch, journal.get()}, log);
    const uint64_t frames = o.frames ? o.frames : (start.session ? start.session->length : 0);
    waitForTiles(broadcaster, canvas, wall, o.startDelaySeconds, operatorPage);
    spdlog::info("wall master: {} tile(s), {} Hz, {}", wall.tiles.size(), wall.rate,
                 frames ? std::to_string(frames) + " frames" : std::string("until stopped"));
    touch.start();
    WallFrames loop{inputs, interface, broadcaster, journal.get(), operatorPage, {}, {}, {}};
    const uint64_t ran = loop.run(frames, wall);
    finishWall(o, broadcaster, canvas, touch, ran);
    return 0;
}

} // namespace

int runWallMaster(const MasterConfig& config, const WallMasterOptions& o) {
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    try {
        return runWall(config, o, op::attachLogRing(200));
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
