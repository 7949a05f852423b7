// The render node.
#include "node.h"

#include "core/error.h"
#include "protocol/message.h"
#include "render/glfw_window.h"
#include "render/gpu_layer.h"
#include "render/headless_egl.h"
#include "render/pattern_renderer.h"
#include "render/renderer.h"
#include "pfm.h"
#include "replica.h"
#include "structured_light.h"
#include "tile_calibration.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <deque>
#include <fstream>
#include <map>
#include <thread>

namespace npr {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

uint64_t micros() {
    return uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count());
}

/// Registers the scene's textures in the master's order (built-ins first, then the named
/// ones) so texture indices mean the same on both sides; an unreadable file is named in the
/// log and drawn as a plain square.
void loadScene(Renderer& renderer, const std::string& text, int canvasWidth, int canvasHeight) {
    const nlohmann::json scene = nlohmann::json::parse(text, nullptr, false);
    if (!scene.is_object()) {
        spdlog::error("the master's scene description is not a JSON object: drawing without user textures");
        return;
    }
    const auto add = [&](const char* key, bool stroke) {
        if (!scene.contains(key) || !scene[key].is_array()) return;
        for (const auto& entry : scene[key]) {
            if (!entry.is_array() || entry.size() != 2 || !entry[0].is_string() || !entry[1].is_string()) continue;
            const std::string name = entry[0].get<std::string>(), file = entry[1].get<std::string>();
            if ((stroke ? renderer.strokeTexture(name) : renderer.imageTexture(name)) >= 0) continue;
            renderer.addTextureFile(name, file, stroke);
        }
    };
    add("strokes", true);
    add("images", false);
    if (scene.contains("background") && scene["background"].is_string() && !scene["background"].get<std::string>().empty()) {
        try {
            renderer.setBackgroundImage(readImage(scene["background"].get<std::string>()), float(canvasWidth), float(canvasHeight));
        } catch (const InputError& e) {
            spdlog::error("{} (no background picture)", e.what());
        }
    }
}

/// A dumped picture: through OpenImageIO, or as PFM (which it does not write) for tools that
/// read pictures without it (the capture test's camera).
void writeDump(const std::filesystem::path& file, const Image& image) {
    if (file.extension() != ".pfm") return writeImage(file, image);
    calib::FloatMap m;
    m.width = image.width, m.height = image.height, m.channels = 3;
    m.values.reserve(size_t(image.width) * size_t(image.height) * 3);
    for (size_t p = 0; p < size_t(image.width) * size_t(image.height); ++p)
        for (int c = 0; c < 3; ++c) m.values.push_back(image.pixels[p * size_t(image.channels) + size_t(std::min(c, image.channels - 1))]);
    const auto bytes = calib::writePfm(m);
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

class Node {
public:
    Node(const NodeOptions& o, const WallConfig& wall, const TileConfig& tile, GlContext& context, GlfwWindow* window)
        : options_(o), wall_(wall), tile_(tile), context_(context), window_(window),
          nodeKeys_(wall.nodeKeys.empty() ? nullptr : std::make_unique<NodeKeys>(loadNodeKeys(wall.nodeKeys))),
          transport_(wall.publishEndpoint(o.masterHost), wall.controlEndpoint(o.masterHost), nodeKeys_.get()),
          calibration_(wall, tile.id) {
        id_ = uint32_t(tile.id < 0 ? 1023 : tile.id);
        if (o.dropDelta) {
            const uint64_t target = *o.dropDelta;
            transport_.setDropHook([this, target](std::span<const uint8_t> bytes) {
                DeltaFrame peek;
                std::string error;
                if (dropped_ || !decodeDelta(bytes, peek, error) || peek.frame != target) return false;
                spdlog::warn("test hook: dropping the delta of frame {}", target);
                dropped_ = true;
                return true;
            });
        }
        if (!o.presentLog.empty()) {
            presentLog_.open(o.presentLog, std::ios::app);
            if (!presentLog_) throw InputError(o.presentLog, "cannot write the present log");
        }
        if (!o.dump.empty()) std::filesystem::create_directories(o.dump);
        transport_.send(encode(HelloMessage{id_, kWireVersion}));
        requestSnapshot();
        // While the snapshot is on its way: a first draw compiles the shader variants and
        // uploads the built-in textures, so the first real frame is not late.
        context_.makeCurrent();
        if (auto p = calibration_.initial()) {
            pass_ = std::make_unique<WarpBlendPass>();
            pass_->set(*p);
            cpuPass_ = std::move(p);
        }
        if (window_) bindPointer();
        {
            std::vector<Primitive> one(kPrimitiveKindCount);
            for (int k = 0; k < kPrimitiveKindCount; ++k) one[size_t(k)].kind = PrimitiveKind(k), one[size_t(k)].id = uint32_t(k + 1), one[size_t(k)].size = 4;
            const RenderLayer warm{one, true, 1.0f};
            renderer_.draw(std::span(&warm, 1), RenderView{0, 0, 64, 64}, context_.width(), context_.height(), {0, 0, 0});
            Renderer::finish();
        }
        spdlog::info("tile {}: canvas rectangle {},{} {}x{} on a {}x{} output, master {}", tile.id, tile.x, tile.y, tile.width,
                     tile.height, tile.outputWidth, tile.outputHeight, wall.controlEndpoint(o.masterHost));
    }

    int run() {
        std::vector<uint8_t> bytes;
        auto nextBeat = Clock::now();
        while (!quit_ && !gStop) {
            if (window_) {
                window_->pollEvents();
                if (window_->shouldClose()) break;
            }
            const auto now = Clock::now();
            if (now >= nextBeat) {
                transport_.send(encode(HeartbeatMessage{id_, micros()}));
                nextBeat = now + std::chrono::milliseconds(wall_.heartbeatMs);
                if (now - lastStats_ > std::chrono::seconds(1)) sendStats(), lastStats_ = now;
            }
            if (!replica_.valid() && now - requested_ > std::chrono::seconds(2)) requestSnapshot(); // lost, or no master yet
            if (now - lastCalibrationLook_ > std::chrono::seconds(2)) {
                lastCalibrationLook_ = now;
                if (auto u = calibration_.poll()) {
                    context_.makeCurrent();
                    if (!u->pass) pass_.reset();
                    else {
                        if (!pass_) pass_ = std::make_unique<WarpBlendPass>();
                        pass_->set(*u->pass);
                    }
                    cpuPass_ = std::move(u->pass);
                    // An import may move the tile's rectangle; the window keeps its size.
                    tile_.x = u->tile.x, tile_.y = u->tile.y, tile_.width = u->tile.width, tile_.height = u->tile.height;
                    if (replica_.valid() && !patternMode_) render();
                }
            }
            const auto deadline = std::min(nextBeat, now + std::chrono::milliseconds(window_ ? 10 : 100));
            try {
                switch (transport_.receive(bytes, deadline)) {
                case NodeTransport::Source::Control: onControl(bytes); break;
                case NodeTransport::Source::Broadcast: onBroadcast(bytes); break;
                case NodeTransport::Source::None: break;
                }
            } catch (const std::bad_alloc&) {
                malformed("a message too large to hold");
                replica_.invalidate();
            }
        }
        sendStats();
        if (!options_.lastFrame.empty() && !lastImage_.pixels.empty()) {
            if (options_.lastFrame.has_parent_path()) std::filesystem::create_directories(options_.lastFrame.parent_path());
            writeImage(options_.lastFrame, lastImage_);
            std::ofstream meta(std::filesystem::path(options_.lastFrame).replace_extension(".json"), std::ios::trunc);
            meta << nlohmann::json{{"tile", tile_.id}, {"frame", lastPresented_}, {"rect", {tile_.x, tile_.y, tile_.width, tile_.height}},
                                   {"presented", presented_}}
                        .dump(2)
                 << "\n";
            spdlog::info("tile {}: wrote frame {} to {}", tile_.id, lastPresented_, options_.lastFrame.string());
        }
        spdlog::info("tile {}: presented {} frames, {} snapshots, {} resynchronisations", tile_.id, presented_, snapshots_, resyncs_);
        return 0;
    }

private:
    /// The mouse in this tile's window paints on the canvas: mapped through the tile's
    /// rectangle and calibration, sent to the master, which applies it like any touch.
    void bindPointer() {
        window_->onMouseButton = [this](int button, bool pressed) {
            if (button != 0) return;
            double x = 0, y = 0;
            window_->cursor(x, y);
            if (pressed && !pointerDown_) {
                ++pointerContact_;
                pointerDown_ = sendPointer(InputMessage::State::Down, x, y);
            } else if (!pressed && pointerDown_) {
                sendPointer(InputMessage::State::Up, x, y);
                pointerDown_ = false;
            }
        };
        window_->onCursor = [this](double x, double y) {
            if (pointerDown_) sendPointer(InputMessage::State::Move, x, y);
        };
    }

    /// False when the point is outside what this projector shows of the canvas.
    bool sendPointer(InputMessage::State state, double x, double y) {
        if (patternMode_) return false;
        const auto p = framebufferToCanvas(cpuPass_ ? &*cpuPass_ : nullptr, tile_, x / std::max(1, context_.width()),
                                           y / std::max(1, context_.height()));
        if (!p && state != InputMessage::State::Up) return false;
        if (p) lastPointer_ = *p;
        transport_.send(encode(InputMessage{id_, pointerContact_, state, lastPointer_[0], lastPointer_[1]}));
        return true;
    }

    void requestSnapshot() {
        transport_.send(encode(SnapshotRequestMessage{id_}));
        requested_ = Clock::now();
        waiting_ = true;
    }

    void sendStats() {
        const nlohmann::json j = {{"tile", tile_.id}, {"presented", presented_}, {"lastPresented", lastPresented_},
                                  {"snapshots", snapshots_}, {"resyncs", resyncs_}, {"malformed", malformed_},
                                  {"renderMs", presented_ ? renderMs_ / double(presented_) : 0.0}};
        nlohmann::json withLatency = j;
        withLatency["presentLatency"] = presentLatency_; // [frame, microseconds from input read to present]
        presentLatency_.clear();
        transport_.send(encode(StatsMessage{id_, withLatency.dump()}));
    }

    void malformed(const std::string& what) {
        if (malformed_++ < 20) spdlog::warn("tile {}: dropped a message: {}", tile_.id, what);
    }

    void onControl(const std::vector<uint8_t>& bytes) {
        Message m;
        std::string error;
        if (!decodeMessage(bytes, m, error)) return malformed(error);
        if (m.type != MessageType::Snapshot) return malformed(std::string("unexpected ") + toString(m.type) + " on the control socket");
        Snapshot s;
        if (!decodeSnapshot(bytes, s, error)) return malformed(error);
        if (!waiting_ && replica_.valid() && s.session == replica_.session() && s.frame <= replica_.frame()) return; // a duplicate
        const bool sceneChanged = s.scene != replica_.scene() || !sceneLoaded_;
        replica_.load(std::move(s));
        waiting_ = false;
        ++snapshots_;
        if (sceneChanged) {
            context_.makeCurrent();
            loadScene(renderer_, replica_.scene(), replica_.canvasWidth(), replica_.canvasHeight());
            sceneLoaded_ = true;
        }
        if (tile_.id == kWholeCanvas) tile_.width = replica_.canvasWidth(), tile_.height = replica_.canvasHeight();
        gpu_.clear();
        for (const ReplicaLayer& l : replica_.layers()) {
            auto& g = gpu_[l.info.id];
            g = std::make_unique<GpuLayer>();
            g->reset(l.records);
            g->flush();
        }
        spdlog::info("tile {}: snapshot of frame {} ({} primitives in {} layers)", tile_.id, replica_.frame(), replica_.primitiveCount(),
                     replica_.layers().size());
        // Deltas that arrived while waiting, in order; older ones are in the snapshot already.
        std::deque<std::vector<uint8_t>> pending;
        pending.swap(pending_);
        bool any = false;
        for (auto& p : pending) {
            if (!replica_.valid()) { // a gap among them: keep the rest for the next snapshot
                if (pending_.size() < 4096) pending_.push_back(std::move(p));
                continue;
            }
            any |= applyDelta(p);
        }
        if (!any && replica_.valid()) render();
    }

    void onBroadcast(const std::vector<uint8_t>& bytes) {
        Message m;
        std::string error;
        if (!decodeMessage(bytes, m, error)) return malformed(error);
        switch (m.type) {
        case MessageType::Delta:
            if (!replica_.valid()) {
                if (pending_.size() < 4096) pending_.push_back(bytes);
                return;
            }
            applyDelta(bytes);
            return;
        case MessageType::Swap: {
            SwapMessage s;
            if (!decode(bytes, s, error)) return malformed(error);
            if (rendered_ && renderedFrame_ == s.frame && !patternMode_) present(s.frame, s.inputMicros);
            return;
        }
        case MessageType::Bye:
            if (patternMode_) { // the capture is over
                patternMode_ = false;
                return;
            }
            spdlog::info("tile {}: the master is stopping", tile_.id);
            quit_ = true;
            return;
        case MessageType::Pattern: {
            PatternMessage p;
            if (!decode(bytes, p, error)) return malformed(error);
            showPattern(p);
            return;
        }
        default: return malformed(std::string("unexpected ") + toString(m.type) + " on the broadcast socket");
        }
    }

    /// True when the delta was applied and rendered.
    bool applyDelta(const std::vector<uint8_t>& bytes) {
        std::string error;
        if (!decodeDelta(bytes, frame_, error)) {
            malformed(error);
            return false;
        }
        switch (replica_.apply(frame_, error)) {
        case Replica::Result::Stale: return false;
        case Replica::Result::Gap:
        case Replica::Result::Inconsistent:
            rendered_ = false;
            pending_.clear();
            pending_.push_back(bytes); // it may follow the snapshot that comes
            if (!waiting_) {
                ++resyncs_;
                spdlog::warn("tile {}: {}: resynchronising from a snapshot", tile_.id, error);
                requestSnapshot();
            }
            return false;
        case Replica::Result::Applied: break;
        }
        mirror(frame_);
        render();
        return true;
    }

    void mirror(const DeltaFrame& d) {
        if (d.hasLayers) {
            std::erase_if(gpu_, [&](const auto& entry) {
                return std::none_of(d.layers.begin(), d.layers.end(), [&](const WireLayer& l) { return l.id == entry.first; });
            });
            for (const WireLayer& l : d.layers)
                if (!gpu_[l.id]) gpu_[l.id] = std::make_unique<GpuLayer>();
        }
        for (size_t i = 0; i < d.created.size(); ++i) gpu_[d.createdLayer[i]]->create(d.created[i]);
        if (!d.updated.empty() || !d.removed.empty()) {
            GpuLayer& g = *gpu_[d.layer];
            ReplicaLayer* l = replica_.findLayer(d.layer);
            for (const PrimitiveUpdate& u : d.updated)
                if (const Primitive* p = l->find(u.state.id)) g.update(*p);
            for (uint32_t id : d.removed) g.remove(id);
        }
        for (auto& [id, g] : gpu_) g->flush();
    }

    /// npr-calibrate capture: a structured-light pattern (this tile's) or black (another's),
    /// drawn raw into the framebuffer (no warp, no blend), presented, acknowledged.
    void showPattern(const PatternMessage& p) {
        if (p.index == PatternMessage::kPatternEnd) {
            spdlog::info("tile {}: capture over, back to the canvas", tile_.id);
            patternMode_ = false;
            if (replica_.valid()) render();
            return;
        }
        if (!patternMode_) spdlog::info("tile {}: structured-light capture: showing patterns", tile_.id);
        patternMode_ = true;
        const bool mine = p.tile == PatternMessage::kAllTiles || p.tile == id_;
        const calib::PatternSequence seq = calib::PatternSequence::make(context_.width(), context_.height(), p.period, p.shifts);
        Image picture;
        if (mine && p.index >= 0 && p.index < seq.count()) {
            picture = seq.signal(p.index, patternResponse_);
        } else {
            picture.width = picture.height = 1, picture.channels = 1;
            picture.pixels = {0.0f};
        }
        context_.makeCurrent();
        patterns_.drawImage(picture, context_.width(), context_.height());
        Renderer::finish();
        if (!options_.dump.empty()) {
            char name[48];
            std::snprintf(name, sizeof name, "pattern-%06llu.%s", static_cast<unsigned long long>(p.sequence), options_.dumpFormat.c_str());
            writeDump(options_.dump / name, Renderer::readPixels(context_.width(), context_.height()));
        }
        context_.present();
        transport_.send(encode(ReadyMessage{p.sequence, id_}));
    }

    void render() {
        if (patternMode_) return;
        const auto t0 = Clock::now();
        context_.makeCurrent();
        std::vector<GpuLayerRef> refs;
        for (const ReplicaLayer& l : replica_.layers()) refs.push_back({gpu_[l.info.id].get(), l.info.visible, l.info.opacity});
        const auto& b = replica_.background();
        const RenderView view{float(tile_.x), float(tile_.y), float(tile_.width), float(tile_.height)};
        if (replica_.overlayVersion() != overlayVersion_) {
            renderer_.setOverlay(replica_.overlay());
            overlayVersion_ = replica_.overlayVersion();
        }
        if (pass_) { // into the tile's offscreen picture, then through warp, blend and black level
            pass_->begin(tile_.outputWidth, tile_.outputHeight);
            renderer_.draw(refs, view, tile_.outputWidth, tile_.outputHeight, {b[0], b[1], b[2]});
            pass_->apply(context_.width(), context_.height());
        } else {
            renderer_.draw(refs, view, context_.width(), context_.height(), {b[0], b[1], b[2]});
        }
        Renderer::finish();
        renderMs_ += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        rendered_ = true;
        renderedFrame_ = replica_.frame();
        transport_.send(encode(ReadyMessage{renderedFrame_, id_}));
    }

    void present(uint64_t frame, uint64_t inputMicros) {
        if (!options_.dump.empty() || !options_.lastFrame.empty()) lastImage_ = renderer_.readPixels(context_.width(), context_.height());
        context_.present();
        // From when the master read the input this frame first shows to now (one machine's
        // monotonic clock: exact on a simulated wall, not across machines).
        if (inputMicros && presentLatency_.size() < 600) {
            const uint64_t now = micros();
            if (now > inputMicros) presentLatency_.push_back({frame, now - inputMicros});
        }
        ++presented_;
        lastPresented_ = frame;
        rendered_ = false;
        if (presentLog_.is_open()) presentLog_ << frame << " " << std::hex << replica_.stateHash() << std::dec << " " << micros() << "\n" << std::flush;
        if (!options_.dump.empty()) {
            char name[32];
            std::snprintf(name, sizeof name, "frame-%06llu.%s", static_cast<unsigned long long>(frame), options_.dumpFormat.c_str());
            writeDump(options_.dump / name, lastImage_);
        }
        if (options_.exitAfter && presented_ >= options_.exitAfter) quit_ = true;
    }

    const NodeOptions& options_;
    const WallConfig& wall_;
    TileConfig tile_;
    GlContext& context_;
    GlfwWindow* window_;
    std::unique_ptr<NodeKeys> nodeKeys_;
    NodeTransport transport_;
    Renderer renderer_;
    TileCalibrationSource calibration_;
    std::unique_ptr<WarpBlendPass> pass_;
    std::optional<PassCalibration> cpuPass_; ///< the pass's arrays, to map the pointer back to the canvas
    bool pointerDown_ = false;
    uint32_t pointerContact_ = 0;
    std::array<float, 2> lastPointer_{0, 0};
    std::vector<std::array<uint64_t, 2>> presentLatency_;
    PatternRenderer patterns_;
    calib::Response patternResponse_ = calib::Response::gamma(wall_.calibration.gamma);
    bool patternMode_ = false;
    Replica replica_;
    DeltaFrame frame_;
    std::map<uint32_t, std::unique_ptr<GpuLayer>> gpu_;
    std::deque<std::vector<uint8_t>> pending_;
    std::ofstream presentLog_;
    Image lastImage_;
    uint32_t id_ = 0;
    bool quit_ = false, waiting_ = false, rendered_ = false, sceneLoaded_ = false, dropped_ = false;
    uint64_t renderedFrame_ = 0, presented_ = 0, lastPresented_ = 0, snapshots_ = 0, resyncs_ = 0, malformed_ = 0;
    uint64_t overlayVersion_ = 0; ///< the replica's overlay the renderer has
    double renderMs_ = 0;
    Clock::time_point requested_{}, lastStats_{}, lastCalibrationLook_{Clock::now()};
};

/// `--pattern`: a set-up picture through the tile's calibration, until the window closes (or
/// once, headless, into --last-frame / --dump).
int runPattern(const NodeOptions& o, const WallConfig& wall, const TileConfig& tile, GlContext& context, GlfwWindow* window) {
    Pattern pattern;
    std::string error;
    if (!parsePattern(o.pattern, pattern, error)) throw InputError(std::string("--pattern"), error);
    context.makeCurrent();
    TileCalibrationSource calibration(wall, tile.id);
    std::unique_ptr<WarpBlendPass> pass;
    if (auto p = calibration.initial()) {
        pass = std::make_unique<WarpBlendPass>();
        pass->set(*p);
    }
    PatternRenderer patterns;
    const RenderView view{float(tile.x), float(tile.y), float(tile.width), float(tile.height)};
    spdlog::info("tile {}: showing the {} pattern{}", tile.id, o.pattern, pass ? " through the calibration" : "");
    auto lastLook = Clock::now();
    Image last;
    do {
        context.makeCurrent();
        if (pass) pass->begin(tile.outputWidth, tile.outputHeight);
        patterns.draw(pattern, view, float(wall.canvasWidth), float(wall.canvasHeight), pass ? tile.outputWidth : context.width(),
                      pass ? tile.outputHeight : context.height());
        if (pass) pass->apply(context.width(), context.height());
        if (!o.lastFrame.empty() || !o.dump.empty()) last = Renderer::readPixels(context.width(), context.height());
        context.present();
        if (!window) break;
        window->pollEvents();
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        if (Clock::now() - lastLook > std::chrono::seconds(2)) {
            lastLook = Clock::now();
            if (auto u = calibration.poll()) {
                if (!u->pass) pass.reset();
                else {
                    if (!pass) pass = std::make_unique<WarpBlendPass>();
                    pass->set(*u->pass);
                }
            }
        }
    } while (!window->shouldClose() && !gStop);
    for (const auto& file : {o.lastFrame, o.dump.empty() ? std::filesystem::path() : o.dump / "pattern.png"}) {
        if (file.empty()) continue;
        if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
        writeImage(file, last);
        spdlog::info("tile {}: wrote the pattern to {}", tile.id, file.string());
    }
    return 0;
}

} // namespace

int runNode(const NodeOptions& o) {
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    try {
        const WallConfig wall = loadWallConfig(o.config);
        if (!wall.hasWall()) throw InputError(o.config, "has no wall section: a render node needs the wall's tiles");
        TileConfig tile;
        if (o.tile == kWholeCanvas) {
            tile.id = kWholeCanvas;
            tile.width = tile.outputWidth = wall.canvasWidth;
            tile.height = tile.outputHeight = wall.canvasHeight;
        } else if (const TileConfig* t = wall.tile(o.tile)) {
            tile = *t;
        } else {
            std::string ids;
            for (const TileConfig& t : wall.tiles) ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
            throw InputError(o.config, "has no tile " + std::to_string(o.tile) + " (its tiles: " + ids + ")");
        }
        std::unique_ptr<GlfwWindow> window;
        std::unique_ptr<HeadlessEgl> headless;
        GlContext* context = nullptr;
        if (!o.headless && GlfwWindow::displayAvailable()) {
            WindowOptions w;
            w.title = tile.id == kWholeCanvas ? "NPR wall: whole canvas" : "NPR wall: tile " + std::to_string(tile.id);
            w.width = tile.outputWidth;
            w.height = tile.outputHeight;
            w.fullscreen = tile.fullscreen;
            w.monitor = tile.monitor;
            w.vsync = false; // the master's SWAP paces the wall
            window = std::make_unique<GlfwWindow>(w);
            context = window.get();
        } else {
            headless = std::make_unique<HeadlessEgl>(tile.outputWidth, tile.outputHeight);
            context = headless.get();
        }
        if (!o.pattern.empty()) return runPattern(o, wall, tile, *context, window.get());
        Node node(o, wall, tile, *context, window.get());
        return node.run();
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const GlError& e) {
        spdlog::error("tile {}: {}", o.tile, e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {}", o.tile, e.what());
        return 1;
    }
}

} // namespace npr
