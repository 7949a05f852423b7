// The wall broadcaster.
#include "broadcast/broadcaster.h"

#include "core/error.h"
#include "protocol/message.h"
#include "protocol/quantize.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>

namespace npr {

namespace {

using Clock = std::chrono::steady_clock;

/// Frames in a row a tile may hold the others back by more than a frame period.
constexpr int kLateFrames = 3;

std::unique_ptr<MasterKeys> keysOf(const WallConfig& c) {
    if (c.masterKeys.empty())
        return nullptr;
    return std::make_unique<MasterKeys>(loadMasterKeys(c.masterKeys));
}

uint32_t newSession() {
    std::random_device rd;
    uint32_t s = 0;
    while (s == 0)
        s = rd();
    return s;
}

/// By region (the global part last): whether a node with this rectangle holds it.
std::vector<uint8_t> holdsAround(const RegionGrid& grid, const NodeRect& r) {
    std::vector<uint8_t> holds(size_t(grid.global()) + 1, 0);
    if (r.width > 0 && r.height > 0) // a tile given over to a buffer holds only the global part
        for (uint32_t region : grid.around({r.x, r.y, r.width, r.height}))
            holds[region] = 1;
    holds[grid.global()] = 1;
    return holds;
}

} // namespace

WallBroadcaster::WallBroadcaster(const WallConfig& config, BroadcastOptions options)
    : config_(config), options_(std::move(options)),
      transport_(config.publishEndpoint("*"), config.controlEndpoint("*"), keysOf(config).get()),
      encoder_(config.regionGrid()), session_(newSession()) {
    if (!options_.hashLog.empty()) {
        hashLog_.open(options_.hashLog, std::ios::trunc);
        if (!hashLog_)
            throw InputError(options_.hashLog, "cannot write the hash log");
    }
    const RegionGrid& grid = encoder_.grid();
    tilesOfRegion_.resize(size_t(grid.global()) + 1);
    for (size_t t = 0; t < config.tiles.size(); ++t) {
        const TileConfig& tile = config.tiles[t];
        const bool buffer = tile.showBuffer >= 0; // holds no primitives, shows a picture
        if (buffer)
            tileViews_[size_t(tile.showBuffer)] = true;
        tileHolds_.push_back(
            holdsAround(grid, buffer ? NodeRect{}
                                     : NodeRect{float(tile.x), float(tile.y), float(tile.width),
                                                float(tile.height)}));
        for (uint32_t r = 0; r <= grid.global(); ++r)
            if (tileHolds_.back()[r])
                tilesOfRegion_[r].push_back(uint16_t(t));
    }
    spdlog::info("{} regions in {} size classes up to {:.0f} px for {} tiles", grid.count(),
                 grid.classes().size(), grid.margin(), config.tiles.size());
}

WallBroadcaster::~WallBroadcaster() = default;

void WallBroadcaster::reset(const Canvas& canvas) {
    session_ = newSession();
    encoder_.reset(canvas);
    // The snapshots list what the canvas has now; only later additions are published.
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image})
        texturesPublished_[size_t(kind)] = canvas.textures().list(kind).size();
    spdlog::info("wall session {:08x} from frame {}: nodes will resynchronise", session_,
                 canvas.frame());
}

size_t WallBroadcaster::liveNodes() const {
    size_t n = 0;
    for (const auto& [id, node] : nodes_)
        n += node.live;
    return n;
}

size_t WallBroadcaster::readyNodes() const {
    size_t n = 0;
    for (const auto& [id, node] : nodes_)
        n += node.live && node.hasReady;
    return n;
}

void WallBroadcaster::updateLiveness() {
    const auto now = Clock::now();
    for (auto& [id, node] : nodes_) {
        const bool live =
            now - node.lastSeen < std::chrono::milliseconds(config_.heartbeatTimeoutMs);
        if (node.live && !live)
            spdlog::warn("tile {} silent for {} ms: dropped until it returns", node.tile,
                         config_.heartbeatTimeoutMs);
        node.live = live;
    }
}

bool WallBroadcaster::barrierMet(uint64_t frame) const {
    for (const auto& [id, node] : nodes_)
        if (node.inFrame && node.live && node.hasReady && !node.degraded && node.ready < frame)
            return false;
    return true;
}

void WallBroadcaster::setRegions(Node& node, const NodeRect& rect) {
    node.holds = holdsAround(encoder_.grid(), rect);
}

void WallBroadcaster::handle(const Canvas& canvas, const MasterTransport::Incoming& in) {
    Message m;
    std::string error;
    if (!decodeMessage(in.bytes, m, error)) {
        if (malformed_++ < 20)
            spdlog::warn("dropped a control message: {}", error);
        return;
    }
    auto it = nodes_.find(in.peer);
    const bool known = it != nodes_.end();
    if (!known && m.type == MessageType::Heartbeat) // a node's heartbeat thread
        return beatFromThread(in);
    Node& node = nodes_[in.peer];
    const bool returning = known && !node.live;
    node.lastSeen = Clock::now();
    node.live = true;
    bool handled = false;
    switch (m.type) {
    case MessageType::Hello:
        handled = handleHello(in, node, known, error);
        break;
    case MessageType::SnapshotRequest:
        handled = handleSnapshotRequest(canvas, in, node, error);
        break;
    case MessageType::Ready:
        handled = handleReady(in, node, error);
        break;
    case MessageType::Heartbeat:
        handled = handleHeartbeat(in, node, returning, error);
        break;
    case MessageType::Stats:
        handled = handleStats(in, node, known, error);
        break;
    case MessageType::Input:
        handled = handleInput(in, known, error);
        break;
    case MessageType::Thumbnail:
        handled = handleThumbnail(in, node, known, error);
        break;
    case MessageType::TextureRequest:
        handled = handleTextureRequest(canvas, in, node, error);
        break;
    default:
        error = std::string("a ") + toString(m.type) + " message is not for the master";
    }
    if (handled)
        return;
    if (malformed_++ < 20)
        spdlog::warn("dropped a control message: {}", error);
    if (!known && !node.hasReady && node.tile == 0)
        nodes_.erase(in.peer); // a stranger, not a node
}

bool WallBroadcaster::handleHello(const MasterTransport::Incoming& in, Node& node, bool known,
                                  std::string& error) {
    HelloMessage h;
    if (!decode(in.bytes, h, error))
        return false;
    node.tile = h.node;
    node.hasReady = false;
    node.degraded = false;
    setRegions(node, h.rect);
    spdlog::info("tile {} joined{}", h.node, known ? " again" : "");
    return true;
}

bool WallBroadcaster::handleSnapshotRequest(const Canvas& canvas,
                                            const MasterTransport::Incoming& in, Node& node,
                                            std::string& error) {
    SnapshotRequestMessage r;
    if (!decode(in.bytes, r, error))
        return false;
    node.tile = r.node;
    setRegions(node, r.rect);
    resendBufferImages(); // a node that joins gets the pictures it shows
    const auto t0 = Clock::now();
    std::vector<uint32_t> regions;
    for (uint32_t region = 0; region < encoder_.grid().global(); ++region)
        if (node.holds[region])
            regions.push_back(region);
    Snapshot snapshot = makeSnapshot(canvas, encoder_, session_, scene(canvas), regions);
    if (r.gridDigest == encoder_.grid().digest()) // the node has the grid: only its digest
        snapshot.gridIncluded = false, snapshot.gridDigest = r.gridDigest;
    const std::vector<uint8_t> bytes = encodeSnapshot(snapshot);
    transport_.send(in.peer, bytes);
    ++node.snapshots, ++snapshots_;
    wireBytes_ += bytes.size();
    egressBytes_ += bytes.size();
    node.bytesSent += bytes.size();
    spdlog::info("snapshot for tile {} at frame {}: {} of {} regions, {} bytes in {:.1f} ms",
                 r.node, canvas.frame(), regions.size(), encoder_.grid().count(), bytes.size(),
                 std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    return true;
}

bool WallBroadcaster::handleReady(const MasterTransport::Incoming& in, Node& node,
                                  std::string& error) {
    ReadyMessage r;
    if (!decode(in.bytes, r, error))
        return false;
    node.tile = r.node;
    node.hasReady = true;
    node.ready = std::max(node.ready, r.frame);
    node.readyAt = Clock::now();
    if (node.degraded && r.frame >= node.committed) {
        node.degraded = false;
        spdlog::info("tile {} caught up at frame {}", node.tile, r.frame);
    }
    return true;
}

void WallBroadcaster::beatFromThread(const MasterTransport::Incoming& in) {
    HeartbeatMessage h;
    std::string error;
    if (!decode(in.bytes, h, error)) {
        if (malformed_++ < 20)
            spdlog::warn("dropped a heartbeat: {}", error);
        return;
    }
    for (auto& [id, node] : nodes_)
        if (node.tile == h.node && !node.holds.empty()) { // said hello: a node's second line
            if (!node.live)
                spdlog::info("tile {} is back", node.tile);
            node.lastSeen = Clock::now();
            node.live = true;
        }
}

bool WallBroadcaster::handleHeartbeat(const MasterTransport::Incoming& in, Node& node,
                                      bool returning, std::string& error) {
    HeartbeatMessage h;
    if (!decode(in.bytes, h, error))
        return false;
    node.tile = h.node;
    if (returning)
        spdlog::info("tile {} is back", node.tile);
    return true;
}

bool WallBroadcaster::handleStats(const MasterTransport::Incoming& in, Node& node, bool known,
                                  std::string& error) {
    StatsMessage s;
    if (!decode(in.bytes, s, error))
        return false;
    if (!known || node.tile != s.node)
        return false; // stats only from a node that said hello
    // Kept only when it is a small JSON object: it goes into the master's stats file.
    node.stats =
        s.json.size() <= 16384 ? nlohmann::json::parse(s.json, nullptr, false) : nlohmann::json();
    if (!node.stats.is_object())
        node.stats = nullptr;
    if (node.stats.is_object() && node.stats.contains("presentLatency")) {
        addPresentLatency(node.stats["presentLatency"]);
        node.stats.erase("presentLatency"); // summed up in the master's own stats
    }
    return true;
}

void WallBroadcaster::addPresentLatency(const nlohmann::json& pairs) {
    if (!pairs.is_array())
        return;
    for (const auto& p : pairs)
        if (p.is_array() && p.size() == 2 && p[0].is_number_unsigned() &&
            p[1].is_number_unsigned()) {
            uint64_t& worst = presentLatency_[p[0].get<uint64_t>()];
            worst = std::max(worst, p[1].get<uint64_t>());
            if (presentLatency_.size() > 100000)
                presentLatency_.erase(presentLatency_.begin()); // the recent frames
        }
}

bool WallBroadcaster::handleInput(const MasterTransport::Incoming& in, bool known,
                                  std::string& error) {
    InputMessage input;
    if (!decode(in.bytes, input, error))
        return false;
    if (!known)
        return false; // only from a node that said hello
    if (onInput_)
        onInput_(input);
    return true;
}

void WallBroadcaster::degrade(Node& node) {
    node.degraded = true;
    ++node.degradedCount;
}

void WallBroadcaster::serve(const Canvas& canvas, Clock::time_point deadline) {
    MasterTransport::Incoming in;
    while (transport_.receive(in, deadline))
        handle(canvas, in);
    updateLiveness();
}

void WallBroadcaster::publish(const Topic& topic, std::span<const uint8_t> bytes, uint32_t region) {
    transport_.publish(topic, bytes);
    const uint64_t n = bytes.size() + topic.size();
    wireBytes_ += n;
    TopicName name;
    parseTopic(std::span(topic.data(), topic.size()), name);
    for (auto& [id, node] : nodes_) {
        if (!node.live || node.holds.empty())
            continue;
        const bool receives = name.kind == TopicName::Kind::Global ||
                              (name.kind == TopicName::Kind::Node && name.index == node.tile) ||
                              (name.kind == TopicName::Kind::Region && node.holds[region]);
        if (receives)
            node.bytesSent += n, egressBytes_ += n;
    }
}

void WallBroadcaster::countIdeal(const WirePart& part) {
    const RoutedPart& p = encoder_.router().part(part.region);
    const std::vector<uint16_t>& tiles = tilesOfRegion_[part.region];
    const auto count = [&](std::span<const uint16_t> sizes, std::span<const Extent> extents) {
        for (size_t i = 0; i < sizes.size() && i < extents.size(); ++i)
            for (uint16_t t : tiles) {
                const TileConfig& tile = config_.tiles[t];
                if (extents[i].touches(float(tile.x), float(tile.y), float(tile.width),
                                       float(tile.height)))
                    idealBytes_ += sizes[i];
            }
    };
    count(part.sizes.created, p.createdExtent);
    count(part.sizes.updated, p.updatedExtent);
    count(part.sizes.removed, p.removedExtent);
}

void WallBroadcaster::publishParts(std::span<const WirePart> parts) {
    for (const WirePart& part : parts) {
        publish(part.topic, part.bytes, part.region);
        streamBytes_ += part.bytes.size() + part.topic.size();
        countIdeal(part);
        for (auto& [id, node] : nodes_) {
            const bool committed =
                part.commitAll || std::find(part.commits.begin(), part.commits.end(), node.tile) !=
                                      part.commits.end();
            if (committed && node.live && !node.holds.empty())
                node.inFrame = true;
        }
    }
}

void WallBroadcaster::waitAtBarrier(const Canvas& canvas, uint64_t f) {
    const auto t0 = Clock::now(),
               deadline = t0 + std::chrono::milliseconds(config_.barrierTimeoutMs);
    MasterTransport::Incoming in;
    // What arrived while the master was busy counts before anyone is judged silent.
    while (transport_.receive(in, t0))
        handle(canvas, in);
    updateLiveness();
    while (!barrierMet(f)) {
        if (!transport_.receive(in, deadline))
            break;
        handle(canvas, in);
    }
    if (!barrierMet(f)) {
        ++timeouts_;
        for (auto& [id, node] : nodes_)
            if (node.inFrame && node.live && node.hasReady && !node.degraded && node.ready < f) {
                degrade(node);
                spdlog::warn(
                    "tile {} missed the barrier of frame {} ({} ms): degraded, the others go on",
                    node.tile, f, config_.barrierTimeoutMs);
            }
    }
    const double waited = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    barrierWaitMs_ += waited;
    barrierWaitMaxMs_ = std::max(barrierWaitMaxMs_, waited);
    degradeLaggards(t0, f);
}

void WallBroadcaster::degradeLaggards(Clock::time_point published, uint64_t f) {
    // A node whose READY keeps coming later than a frame period after the publish, while
    // another of the frame's tiles was ready in time, slows the whole wall to its pace (a
    // capped or congested link, a slow machine): after a few such frames it is degraded and
    // the wall keeps its rate; it rejoins the barrier once it is ready in time. When every tile
    // is late the machine or the master is slow, and nobody is singled out.
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / config_.rate));
    bool anyInTime = false;
    for (auto& [id, node] : nodes_) {
        if (node.inFrame && node.ready >= f) { // its READY's delay, for the status page
            const double ms =
                std::chrono::duration<double, std::milli>(node.readyAt - published).count();
            node.readyDelayMs = node.readyDelayMs < 0 ? ms : 0.9 * node.readyDelayMs + 0.1 * ms;
        }
        anyInTime =
            anyInTime || (node.inFrame && node.ready >= f && node.readyAt - published <= period);
    }
    for (auto& [id, node] : nodes_) {
        if (!node.inFrame || node.degraded || !node.live || !node.hasReady)
            continue;
        const bool late = node.ready >= f && node.readyAt - published > period;
        node.lateFrames = late && anyInTime ? node.lateFrames + 1 : 0;
        if (node.lateFrames >= kLateFrames) {
            degrade(node), node.lateFrames = 0;
            spdlog::warn("tile {} missed the wall's rate for {} frames (frame {}): degraded, the "
                         "others go on",
                         node.tile, kLateFrames, f);
        }
    }
}

void WallBroadcaster::swap(uint64_t f, uint64_t inputMicros, bool everyone) {
    const std::vector<uint8_t> swap = encode(SwapMessage{f, inputMicros});
    streamBytes_ += swap.size() + globalTopic().size();
    if (everyone)
        return publish(globalTopic(), swap, 0);
    std::vector<uint32_t> tiles; // one copy per tile, even when a tile's node is there twice
    for (const auto& [id, node] : nodes_)
        if (node.inFrame && std::find(tiles.begin(), tiles.end(), node.tile) == tiles.end())
            tiles.push_back(node.tile);
    for (uint32_t tile : tiles)
        publish(nodeTopic(tile), swap, 0);
}

void WallBroadcaster::frame(const Canvas& canvas, const ChangeSet& changes, uint64_t inputMicros) {
    const uint64_t f = canvas.frame();
    const bool check = options_.hashEvery > 0 && f % uint64_t(options_.hashEvery) == 0;
    nodeRegions_.clear();
    for (auto& [id, node] : nodes_) {
        node.inFrame = false;
        if (node.live && !node.holds.empty())
            nodeRegions_.push_back({node.tile, &node.holds});
    }
    publishNewTextures(canvas);
    noteBufferChanges(canvas, changes);
    publishBufferImages(canvas);
    const std::span<const WirePart> parts =
        encoder_.encode(canvas, changes, session_, check, nodeRegions_);
    publishParts(parts);
    ++frames_;
    size_t taking = 0;
    for (auto& [id, node] : nodes_)
        if (node.inFrame)
            node.committed = f, ++taking;
    if (parts.empty() || taking == 0)
        return; // no tile changed: nothing to draw, nothing to swap
    ++framesPublished_, participants_ += taking;
    waitAtBarrier(canvas, f);
    swap(f, inputMicros, parts.back().commitAll);
}

void WallBroadcaster::logState(const Canvas& canvas) {
    if (!hashLog_.is_open())
        return;
    // From scratch, independently of the encoder's running sums.
    const RegionGrid& grid = encoder_.grid();
    std::vector<uint64_t> sums(size_t(grid.global()) + 1, 0);
    uint64_t total = 0;
    for (const auto& l : canvas.layers())
        l->primitives.forEach([&](const Primitive& p) {
            const Primitive q = wire::quantize(p);
            const uint64_t h = recordHash(l->id, q);
            sums[grid.home(q)] += h, total += h;
        });
    const uint64_t header =
        headerDigest(wireLayers(canvas), background(canvas), encoder_.overlay());
    hashLog_ << canvas.frame() << " " << std::hex << combineStateHash(header, total);
    for (size_t t = 0; t < config_.tiles.size(); ++t) {
        uint64_t held = 0;
        for (uint32_t r = 0; r <= grid.global(); ++r)
            held += tileHolds_[t][r] ? sums[r] : 0;
        hashLog_ << " " << std::dec << config_.tiles[t].id << ":" << std::hex
                 << combineStateHash(header, held);
    }
    hashLog_ << std::dec << "\n" << std::flush;
}

void WallBroadcaster::bye(const Canvas& canvas) {
    publish(globalTopic(), encode(ByeMessage{canvas.frame()}), 0);
    // Let the nodes' last stats arrive, and the PUB queue drain.
    serve(canvas, Clock::now() + std::chrono::milliseconds(300));
}

nlohmann::json WallBroadcaster::latencyJson(size_t frames) const {
    std::vector<double> ms;
    const size_t n = frames ? std::min(frames, presentLatency_.size()) : presentLatency_.size();
    ms.reserve(n);
    for (auto it = presentLatency_.rbegin(); ms.size() < n; ++it) // the newest frames
        ms.push_back(double(it->second) / 1000.0);
    if (ms.empty())
        return {{"frames", 0},
                {"p50", nullptr},
                {"p99", nullptr},
                {"max", nullptr},
                {"framePeriodMs", 1000.0 / config_.rate}};
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) {
        return ms[std::min(ms.size() - 1, size_t(q * double(ms.size() - 1) + 0.5))];
    };
    return {{"frames", ms.size()},
            {"p50", at(0.5)},
            {"p99", at(0.99)},
            {"max", ms.back()},
            {"framePeriodMs", 1000.0 / config_.rate}};
}

nlohmann::json WallBroadcaster::stats() const {
    nlohmann::json nodes = nlohmann::json::array();
    for (const auto& [id, n] : nodes_)
        nodes.push_back({{"tile", n.tile},
                         {"live", n.live},
                         {"degraded", n.degraded},
                         {"snapshots", n.snapshots},
                         {"bytesSent", n.bytesSent},
                         {"stats", n.stats}});
    return {
        {"frames", frames_},
        {"barrierTimeouts", timeouts_},
        {"barrierWaitMs",
         {{"mean", frames_ ? barrierWaitMs_ / double(frames_) : 0.0}, {"max", barrierWaitMaxMs_}}},
        {"wireBytes", wireBytes_},
        {"egressBytes", egressBytes_},
        {"streamBytes", streamBytes_},
        {"idealEgressBytes", idealBytes_},
        {"idealEgressRatio", streamBytes_ ? double(idealBytes_) / double(streamBytes_) : 0.0},
        {"regions",
         {{"count", encoder_.grid().count()},
          {"classes", encoder_.grid().classes().size()},
          {"margin", encoder_.grid().margin()}}},
        {"framesWithChanges", framesPublished_},
        {"tilesPerFrame",
         framesPublished_ ? double(participants_) / double(framesPublished_) : 0.0},
        {"snapshots", snapshots_},
        {"texturesSent", texturesSent_},
        {"bufferImagesSent", bufferImagesSent_},
        {"malformedMessages", malformed_},
        {"inputToPresentMs", latencyJson()},
        {"refusedConnections", transport_.refusedConnections()},
        {"nodes", nodes}};
}

} // namespace npr
