// The wall broadcaster.
#include "broadcast/broadcaster.h"

#include "core/error.h"
#include "protocol/message.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <random>

namespace npr {

namespace {

using Clock = std::chrono::steady_clock;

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

} // namespace

WallBroadcaster::WallBroadcaster(const WallConfig& config, BroadcastOptions options)
    : config_(config), options_(std::move(options)),
      transport_(config.publishEndpoint("*"), config.controlEndpoint("*"), keysOf(config).get()),
      session_(newSession()) {
    if (!options_.hashLog.empty()) {
        hashLog_.open(options_.hashLog, std::ios::trunc);
        if (!hashLog_)
            throw InputError(options_.hashLog, "cannot write the hash log");
    }
}

WallBroadcaster::~WallBroadcaster() = default;

void WallBroadcaster::reset(const Canvas& canvas) {
    session_ = newSession();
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
        if (node.live && node.hasReady && !node.degraded && node.ready < frame)
            return false;
    return true;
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
        handled = handleReady(canvas, in, node, error);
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
    const auto t0 = Clock::now();
    const std::vector<uint8_t> bytes =
        encodeSnapshot(makeSnapshot(canvas, session_, options_.scene, builder_.overlay()));
    transport_.send(in.peer, bytes);
    ++node.snapshots, ++snapshots_;
    wireBytes_ += bytes.size();
    spdlog::info("snapshot for tile {} at frame {}: {} bytes in {:.1f} ms", r.node, canvas.frame(),
                 bytes.size(),
                 std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    return true;
}

bool WallBroadcaster::handleReady(const Canvas& canvas, const MasterTransport::Incoming& in,
                                  Node& node, std::string& error) {
    ReadyMessage r;
    if (!decode(in.bytes, r, error))
        return false;
    node.tile = r.node;
    node.hasReady = true;
    node.ready = std::max(node.ready, r.frame);
    if (node.degraded && r.frame >= canvas.frame()) {
        node.degraded = false;
        spdlog::info("tile {} caught up at frame {}", node.tile, r.frame);
    }
    return true;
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

void WallBroadcaster::serve(const Canvas& canvas, Clock::time_point deadline) {
    MasterTransport::Incoming in;
    while (transport_.receive(in, deadline))
        handle(canvas, in);
    updateLiveness();
}

void WallBroadcaster::frame(const Canvas& canvas, const ChangeSet& changes, uint64_t inputMicros) {
    const uint64_t f = canvas.frame();
    const bool withHash = options_.hashEvery > 0 && f % uint64_t(options_.hashEvery) == 0;
    const uint64_t hash = withHash ? replicatedHash(canvas) : 0;
    encodeDelta(builder_.build(canvas, changes, session_, hash), bytes_);
    transport_.publish(bytes_);
    wireBytes_ += bytes_.size();

    // The barrier.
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
            if (node.live && node.hasReady && !node.degraded && node.ready < f) {
                node.degraded = true;
                spdlog::warn(
                    "tile {} missed the barrier of frame {} ({} ms): degraded, the others go on",
                    node.tile, f, config_.barrierTimeoutMs);
            }
    }
    const double waited = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    barrierWaitMs_ += waited;
    barrierWaitMaxMs_ = std::max(barrierWaitMaxMs_, waited);
    const std::vector<uint8_t> swap = encode(SwapMessage{f, inputMicros});
    transport_.publish(swap);
    wireBytes_ += swap.size();
    ++frames_;
}

void WallBroadcaster::logState(const Canvas& canvas) {
    if (hashLog_.is_open())
        hashLog_ << canvas.frame() << " " << std::hex << replicatedHash(canvas) << std::dec << "\n"
                 << std::flush;
}

void WallBroadcaster::bye(const Canvas& canvas) {
    transport_.publish(encode(ByeMessage{canvas.frame()}));
    // Let the nodes' last stats arrive, and the PUB queue drain.
    serve(canvas, Clock::now() + std::chrono::milliseconds(300));
}

nlohmann::json WallBroadcaster::latencyJson() const {
    std::vector<double> ms;
    ms.reserve(presentLatency_.size());
    for (const auto& [frame, micros] : presentLatency_)
        ms.push_back(double(micros) / 1000.0);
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
                         {"stats", n.stats}});
    return {
        {"frames", frames_},
        {"barrierTimeouts", timeouts_},
        {"barrierWaitMs",
         {{"mean", frames_ ? barrierWaitMs_ / double(frames_) : 0.0}, {"max", barrierWaitMaxMs_}}},
        {"wireBytes", wireBytes_},
        {"snapshots", snapshots_},
        {"malformedMessages", malformed_},
        {"inputToPresentMs", latencyJson()},
        {"refusedConnections", transport_.refusedConnections()},
        {"nodes", nodes}};
}

} // namespace npr
