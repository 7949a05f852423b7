// WallBroadcaster: the master's side of the wall. After every step it publishes the frame's
// parts (each node receives those of the regions it holds), keeps the swap barrier among the
// tiles the frame changed (SWAP N once each of them is READY N, or at the barrier timeout,
// marking the late ones degraded), serves snapshots of a node's regions, tracks liveness and
// counts what leaves the master for every node.
#pragma once

#include "broadcast/wire_view.h"
#include "canvas/canvas.h"
#include "protocol/message.h"
#include "protocol/operator_messages.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace npr {

struct BroadcastOptions {
    std::string scene; ///< JSON the nodes load (textures, background)
    /// "frame hash tile:hash ..." per frame (the whole state, and what each tile of the config
    /// holds), for tests (empty: none)
    std::filesystem::path hashLog;
    int hashEvery = 60; ///< frames between checks of the regions' sums (0: never)
};

class WallBroadcaster {
  public:
    WallBroadcaster(const WallConfig& config, BroadcastOptions options);
    ~WallBroadcaster();

    /// A new master run or a newly opened canvas: nodes resynchronise from a snapshot.
    void reset(const Canvas& canvas);
    /// Publishes the step's parts, waits at the barrier (serving control traffic), swaps.
    void frame(const Canvas& canvas, const ChangeSet& changes, uint64_t inputMicros = 0);
    /// The interface as it is now (encodeOverlay's bytes): sent with the next frame when it
    /// differs from what the nodes have, and in every snapshot.
    void setOverlay(const std::vector<uint8_t>& overlay) { encoder_.setOverlay(overlay); }
    /// Serves control traffic until `deadline` (between ticks).
    void serve(const Canvas& canvas, std::chrono::steady_clock::time_point deadline);
    /// Writes the canvas's replicated hashes to the hash log (tests), computed from scratch:
    /// the state a run starts from, then after every step, before it is journaled and
    /// published.
    void logState(const Canvas& canvas);
    /// Tells the nodes the wall is stopping.
    void bye(const Canvas& canvas);

    /// Pointer input from tiles' windows (already in canvas pixels), handed on as it arrives.
    using InputHandler = std::function<void(const InputMessage&)>;
    void setInputHandler(InputHandler handler) { onInput_ = std::move(handler); }

    /// The status page's request to tile `tile`'s node (kAllTiles: every node); returns how
    /// many live nodes it went to.
    static constexpr int kAllTiles = -1;
    size_t sendOperator(int tile, const OperatorMessage& request);
    /// Thumbnails from the tiles, handed on as they arrive.
    using ThumbnailHandler = std::function<void(const ThumbnailMessage&)>;
    void setThumbnailHandler(ThumbnailHandler handler) { onThumbnail_ = std::move(handler); }
    /// Each tile of the config as the status page shows it: its state ("live", "degraded",
    /// "dropped", "not joined"), its node's last stats, what it was sent and its READY delay.
    nlohmann::json tileStatus() const;

    /// Input to present on the slowest tile over the last `frames` frames with input (0: all
    /// kept): {"frames", "p50", "p99", "max", "framePeriodMs"}, null quantiles without any.
    nlohmann::json latencyJson(size_t frames = 0) const;
    uint64_t barrierTimeouts() const { return timeouts_; }
    uint64_t snapshotsSent() const { return snapshots_; }

    size_t liveNodes() const;
    /// Live nodes that have drawn a frame (they are in the barrier).
    size_t readyNodes() const;
    nlohmann::json stats() const;

  private:
    struct Node {
        uint32_t tile = 0;
        std::chrono::steady_clock::time_point lastSeen;
        uint64_t ready = 0;     ///< last frame it was ready with
        uint64_t committed = 0; ///< last frame committed to it (it took part in)
        std::chrono::steady_clock::time_point readyAt{}; ///< when its last READY came
        int lateFrames = 0; ///< frames in a row it held the others back
        bool hasReady = false;
        bool degraded = false;
        bool live = true;
        bool inFrame = false; ///< takes part in the frame being published
        uint64_t snapshots = 0;
        uint64_t degradedCount = 0; ///< times it was degraded
        double readyDelayMs = -1;   ///< publish to its READY, a running mean (-1: none yet)
        uint64_t bytesSent = 0;     ///< every part, swap and snapshot it was sent
        std::vector<uint8_t> holds; ///< by region (the global part last): what it receives
        nlohmann::json stats;
    };
    void handle(const Canvas& canvas, const MasterTransport::Incoming& in);
    /// handle's parts, one per message type: false when the message is dropped (`error` then
    /// says why when its decoding failed).
    bool handleHello(const MasterTransport::Incoming& in, Node& node, bool known,
                     std::string& error);
    /// A beat from a node's heartbeat thread (its own connection): the node it names is alive.
    void beatFromThread(const MasterTransport::Incoming& in);
    /// The regions around a node's rectangle become what it holds.
    void setRegions(Node& node, const NodeRect& rect);
    /// Publishes one part or message and counts its bytes for the nodes that receive it.
    void publish(const Topic& topic, std::span<const uint8_t> bytes, uint32_t region);
    void publishParts(std::span<const WirePart> parts);
    void countIdeal(const WirePart& part);
    void swap(uint64_t frame, uint64_t inputMicros, bool everyone);
    void waitAtBarrier(const Canvas& canvas, uint64_t frame);
    void degradeLaggards(std::chrono::steady_clock::time_point published, uint64_t frame);
    bool handleSnapshotRequest(const Canvas& canvas, const MasterTransport::Incoming& in,
                               Node& node, std::string& error);
    bool handleReady(const MasterTransport::Incoming& in, Node& node, std::string& error);
    bool handleHeartbeat(const MasterTransport::Incoming& in, Node& node, bool returning,
                         std::string& error);
    bool handleStats(const MasterTransport::Incoming& in, Node& node, bool known,
                     std::string& error);
    bool handleInput(const MasterTransport::Incoming& in, bool known, std::string& error);
    bool handleThumbnail(const MasterTransport::Incoming& in, const Node& node, bool known,
                         std::string& error);
    // broadcaster_textures.cpp: textures by content.
    /// The scene the snapshots carry: the options' with the canvas's user textures listed.
    const std::string& scene(const Canvas& canvas);
    /// A node's request: each texture it names (by hash) sent to it alone.
    bool handleTextureRequest(const Canvas& canvas, const MasterTransport::Incoming& in, Node& node,
                              std::string& error);
    /// Textures added since the last frame, to every node on the global topic (before the
    /// frame's parts that use them).
    void publishNewTextures(const Canvas& canvas);
    // Buffer pictures (broadcaster_buffers.cpp).
    void noteBufferChanges(const Canvas& canvas, const ChangeSet& changes);
    void publishBufferImages(const Canvas& canvas);
    void resendBufferImages();
    void sendTo(const std::string& peer, Node& node, std::span<const uint8_t> bytes);
    void degrade(Node& node);
    /// A node's [frame, microseconds] pairs into presentLatency_ (the worst tile per frame).
    void addPresentLatency(const nlohmann::json& pairs);
    bool barrierMet(uint64_t frame) const;
    void updateLiveness();

    WallConfig config_;
    BroadcastOptions options_;
    MasterTransport transport_;
    FrameEncoder encoder_;
    std::map<std::string, Node> nodes_;    ///< by routing id
    std::vector<NodeRegions> nodeRegions_; ///< reused: the nodes the encoder commits to
    /// The config's tiles: their rectangles and, by region, which of them hold it (the ideal).
    std::vector<std::vector<uint8_t>> tileHolds_;
    std::vector<std::vector<uint16_t>> tilesOfRegion_;
    uint32_t session_ = 0;
    std::string scene_;             ///< options_.scene with the textures of sceneVersion_
    uint64_t sceneVersion_ = ~0ull; ///< the library version scene_ lists
    /// How many textures of each kind (stroke, image) went out on the global topic.
    std::array<size_t, 2> texturesPublished_{};
    uint64_t texturesSent_ = 0;       ///< Texture messages, asked for and published
    std::array<bool, 5> tileViews_{}; ///< the buffer views some tile of the config shows
    /// Per view, the hash of the picture sent last to the tiles showing it and as the overlay.
    std::array<uint64_t, 10> bufferImageSent_{};
    bool buffersChanged_ = true, overlaySent_ = false;
    uint8_t shownSent_ = 0xff; ///< the parameter buffer's shownBuffer the pictures were for
    uint32_t bufferLayer_ = 0; ///< the active layer they were drawn from
    std::chrono::steady_clock::time_point nextBufferImage_{};
    uint64_t bufferImagesSent_ = 0;
    std::ofstream hashLog_;
    InputHandler onInput_;
    ThumbnailHandler onThumbnail_;
    /// Input to present per frame: the slowest tile's time from the input's read to its
    /// present (nodes report [frame, microseconds] pairs with their stats); the last 100000
    /// frames with input.
    std::map<uint64_t, uint64_t> presentLatency_;
    // Stats.
    uint64_t frames_ = 0, timeouts_ = 0, wireBytes_ = 0, snapshots_ = 0, malformed_ = 0;
    uint64_t egressBytes_ = 0; ///< the sum over nodes of what was sent to each
    uint64_t streamBytes_ = 0; ///< what one node holding everything would have been sent
    uint64_t idealBytes_ = 0;  ///< each record's bytes times the tiles its bounds touch
    uint64_t framesPublished_ = 0, participants_ = 0;
    double barrierWaitMs_ = 0, barrierWaitMaxMs_ = 0;
};

} // namespace npr
