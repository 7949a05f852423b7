// The render node: wires its parts together and runs one single-threaded loop, top to bottom:
// heartbeats and stats, the snapshot retry and the calibration reload on their timers, then
// one message from the master (MasterChannel) handled below. The parts: ReplicaMirror (the
// replica and its GPU layers), TilePass (calibration and its reload), SwapSync (READY/SWAP
// and how the swap is aligned), CapturePatterns, TileOperator (the status page's requests),
// PointerForwarding, FrameOutput, NodeCounters.
#include "node.h"

#include "buffer_pictures.h"
#include "core/error.h"
#include "frame_output.h"
#include "master_channel.h"
#include "node_setup.h"
#include "node_stats.h"
#include "pattern_mode.h"
#include "pointer_forwarding.h"
#include "render/canvas_window.h"
#include "render/glfw_window.h"
#include "render/renderer.h"
#include "replica_mirror.h"
#include "replica_sync.h"
#include "swap_sync.h"
#include "test_hooks.h"
#include "texture_cache.h"
#include "tile_operator.h"
#include "tile_pass.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace npr {
namespace {

using Clock = std::chrono::steady_clock;

bool (*stopRequested)() = nullptr; ///< runNode's signal handler has been called

class Node final : public ChannelListener {
  public:
    Node(const NodeOptions& o, const WallConfig& wall, const TileConfig& tile, GlContext& context,
         GlfwWindow* window)
        : wall_(wall), tile_(tile), context_(context), hooks_(nodeTestHooksFromEnvironment()),
          channel_(wall, o.masterHost, uint32_t(tile.id < 0 ? 1023 : tile.id), tile.id,
                   tile.showBuffer >= 0 ? NodeRect{} : rectOf(tile)),
          output_(o), pass_(wall, tile.id), patterns_(wall),
          operator_({wall, context, pass_, tile_, output_, channel_, [this] { drawCanvas(); }}),
          window_(window), sync_(mirror_, channel_, tile.id, [this] { render(); }),
          textures_(o.textureCache, tile.id) {
        channel_.applyTestHooks(hooks_);
        // The regions the config says this tile holds (the snapshot says the master's grid's).
        channel_.hold(heldRegions(wall, tile));
        channel_.hello();
        sync_.requestSnapshot();
        context_.makeCurrent();
        pass_.start();
        swapSync_ = makeSwapSync(wall, tile.id, context, window, channel_);
        if (window)
            pointer_ =
                std::make_unique<PointerForwarding>(*window, channel_, pass_, tile_, patternMode_);
        warmUp(renderer_, context_);
        logStart(tile, wall.controlEndpoint(o.masterHost));
    }

    int run() {
        auto nextBeat = Clock::now();
        while (!quit_ && !stopRequested()) {
            if (window_) {
                window_->pollEvents();
                if (window_->shouldClose())
                    break;
            }
            const auto now = Clock::now();
            if (now >= nextBeat) {
                channel_.heartbeat();
                nextBeat = now + std::chrono::milliseconds(wall_.heartbeatMs);
                if (now - lastStats_ > std::chrono::seconds(1))
                    sendStats(), lastStats_ = now;
            }
            sync_.retryIfLost();
            textures_.ask(channel_);
            if (pass_.reloadIfChanged(context_, tile_) && mirror_.valid() && !patternMode_)
                operator_.showing() ? operator_.redraw() : render();
            const auto deadline =
                std::min(nextBeat, now + std::chrono::milliseconds(window_ ? 10 : 100));
            try {
                channel_.receive(*this, deadline);
            } catch (const std::bad_alloc&) {
                mirror_.invalidate(); // counted as malformed by the channel
            }
        }
        sendStats();
        const bool written = output_.writeLast(tile_, counters_.presentedCount());
        spdlog::info("tile {}: presented {} frames, {} snapshots, {} resynchronisations", tile_.id,
                     counters_.presentedCount(), sync_.snapshots(), sync_.resyncs());
        if (restart_)
            return kExitToRestart;
        return written ? 0 : 1;
    }

    void onSnapshot(Snapshot&& s) override {
        const bool sceneChanged = s.scene != mirror_.replica().scene() || !sceneLoaded_;
        context_.makeCurrent();
        const int applied = sync_.snapshot(std::move(s), [&] {
            const Replica& replica = mirror_.replica();
            if (sceneChanged) // textures by hash (the cache), the background by path
                pictures_.loadBackground(renderer_, replica),
                    sceneLoaded_ = true, textures_.need(replica.scene(), renderer_);
            if (tile_.id == kWholeCanvas) {
                tile_.width = replica.canvasWidth(), tile_.height = replica.canvasHeight();
                channel_.setRect(rectOf(tile_));
            }
            output_.started(replica.frame(), replica.stateHash()); // the present log goes on
            // From the hello to the first snapshot drawn (just below).
            counters_.joined(
                std::chrono::duration<double, std::milli>(Clock::now() - started_).count());
        });
        if (sync_.lostFrame())
            rendered_ = false;
        if (applied == 0 && mirror_.valid()) {
            render();
            // No swap comes for the snapshot's frame (the wall is past it): shown at once, so
            // a tile whose regions do not change shows the canvas, not an empty output.
            if (rendered_ && !patternMode_ && !operator_.showing())
                present(renderedFrame_, 0);
        }
    }

    void onPart(bool global, uint32_t region, const std::vector<uint8_t>& bytes) override {
        context_.makeCurrent();
        sync_.part(global, region, bytes);
        if (sync_.lostFrame())
            rendered_ = false;
    }

    void onSwap(const SwapMessage& s) override {
        if (rendered_ && renderedFrame_ == s.frame && !patternMode_)
            present(s.frame, s.inputMicros);
    }

    void onPattern(const PatternMessage& p) override {
        patterns_.show(p, context_, channel_, output_, tile_.id);
        patternMode_ = patterns_.active();
        if (!patternMode_ && mirror_.valid())
            render();
    }

    void onOperator(const OperatorMessage& m) override {
        bool canvasBack = false;
        restart_ = restart_ || operator_.handle(m, canvasBack);
        quit_ = quit_ || restart_;
        if (canvasBack)
            showAgain();
    }

    void onTexture(TextureMessage&& m) override {
        context_.makeCurrent();
        if (textures_.arrived(m, renderer_) && !operator_.showing())
            redraw();
    }

    void onBufferImage(BufferImageMessage&& m) override {
        context_.makeCurrent();
        if (pictures_.arrived(std::move(m), renderer_, mirror_.replica()) && !operator_.showing() &&
            mirror_.valid())
            redraw();
    }

    void onBye(const ByeMessage& bye) override {
        lastFrame_ = bye.frame;
        if (patternMode_) { // the capture is over
            patterns_.stop(), patternMode_ = false;
            return;
        }
        spdlog::info("tile {}: the master is stopping", tile_.id);
        output_.ended(lastFrame_);
        quit_ = true;
    }

  private:
    void sendStats() {
        nlohmann::json j = counters_.take();
        j["tile"] = tile_.id, j["snapshots"] = sync_.snapshots(), j["resyncs"] = sync_.resyncs();
        j["malformed"] = channel_.malformedCount(), j["bytesReceived"] = channel_.bytesReceived();
        j["primitivesHeld"] = mirror_.replica().primitiveCount(), j["calibration"] = pass_.status();
        j["regionsHeld"] = mirror_.replica().regions().size();
        j["swapSync"] = swapSync_ ? swapSync_->name() : "software";
        textures_.stats(j), pictures_.stats(j);
        if (operator_.showing())
            j["pattern"] = operator_.pattern();
        channel_.stats(j);
    }

    /// The replica into the framebuffer, through the calibration pass (no present).
    void drawCanvas() {
        context_.makeCurrent();
        const Replica& replica = mirror_.replica();
        if (replica.overlayVersion() != overlayVersion_) {
            renderer_.setOverlay(replica.overlay());
            overlayVersion_ = replica.overlayVersion();
        }
        std::span<const GpuLayerRef> layers = mirror_.drawList(); // none under a picture
        layers = pictures_.showing() ? layers.first(0) : layers;
        const auto& b = replica.background();
        const RenderView view{float(tile_.x), float(tile_.y), float(tile_.width),
                              float(tile_.height)};
        pass_.draw(tile_, context_.width(), context_.height(), [&](int w, int h) {
            renderer_.draw(layers, view, w, h, {b[0], b[1], b[2]});
        });
        Renderer::finish();
    }

    void render() {
        if (patternMode_)
            return;
        const Replica& replica = mirror_.replica();
        if (operator_.showing()) { // the pattern stays: READY only, the barrier goes on
            renderedFrame_ = replica.frame(), rendered_ = false;
            swapSync_->ready(renderedFrame_);
            return;
        }
        const auto t0 = Clock::now();
        drawCanvas();
        counters_.rendered(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        rendered_ = true;
        renderedFrame_ = replica.frame();
        output_.drawn(renderedFrame_, replica.stateHash());
        swapSync_->ready(renderedFrame_);
    }

    /// Something new to show (a texture, a picture): a frame waiting for its swap is drawn
    /// again (the swap shows it), an idle tile draws and presents at once.
    void redraw() { rendered_ ? drawCanvas() : showAgain(); }

    /// Drawn again and shown at once: no swap may come for a while.
    void showAgain() {
        if (!mirror_.valid() || patternMode_)
            return;
        render();
        if (rendered_)
            present(renderedFrame_, 0);
    }

    void present(uint64_t frame, uint64_t inputMicros) {
        Image pixels;
        if (output_.wantsPixels())
            pixels = renderer_.readPixels(context_.width(), context_.height());
        swapSync_->swap();
        // From when the master read the input this frame first shows to now (one machine's
        // monotonic clock: exact on a simulated wall, not across machines).
        counters_.presented(frame, inputMicros, micros());
        rendered_ = false;
        output_.presented(frame, std::move(pixels));
        if (hooks_.exitAfter && counters_.presentedCount() >= hooks_.exitAfter)
            quit_ = true;
    }

    const WallConfig& wall_;
    TileConfig tile_;
    GlContext& context_;
    NodeTestHooks hooks_;
    MasterChannel channel_;
    FrameOutput output_;
    Renderer renderer_;
    TilePass pass_;
    CapturePatterns patterns_;
    TileOperator operator_;
    GlfwWindow* window_; ///< nullptr when headless
    std::unique_ptr<SwapSync> swapSync_;
    std::unique_ptr<PointerForwarding> pointer_;
    ReplicaMirror mirror_;
    ReplicaSync sync_;
    NodeCounters counters_;
    TextureCache textures_;
    BufferPictures pictures_{tile_};
    bool patternMode_ = false, quit_ = false, rendered_ = false, sceneLoaded_ = false;
    bool restart_ = false; ///< the status page asked for a restart
    uint64_t renderedFrame_ = 0;
    uint64_t lastFrame_ = 0;      ///< the master's last frame (its bye)
    uint64_t overlayVersion_ = 0; ///< the replica's overlay the renderer has
    Clock::time_point lastStats_{};
    Clock::time_point started_ = Clock::now(); ///< the hello went out about now
};

} // namespace

int runJoinedNode(const NodeOptions& o, const WallConfig& wall, const TileConfig& tile,
                  GlContext& context, GlfwWindow* window, bool (*stop)()) {
    stopRequested = stop;
    Node node(o, wall, tile, context, window);
    return node.run();
}

} // namespace npr
