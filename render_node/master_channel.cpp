// MasterChannel: encode what the node says, decode and dispatch what the master says.
#include "master_channel.h"

#include "protocol/delta.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace npr {
namespace {

uint64_t micros() {
    return uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count());
}

std::unique_ptr<NodeKeys> keysOf(const WallConfig& wall) {
    return wall.nodeKeys.empty() ? nullptr
                                 : std::make_unique<NodeKeys>(loadNodeKeys(wall.nodeKeys));
}

} // namespace

MasterChannel::MasterChannel(const WallConfig& wall, const std::string& masterHost, uint32_t nodeId,
                             int tileId, const NodeRect& rect)
    : keys_(keysOf(wall)),
      transport_(wall.publishEndpoint(masterHost), wall.controlEndpoint(masterHost), keys_.get()),
      beats_(wall.controlEndpoint(masterHost), keys_.get(), nodeId,
             std::chrono::milliseconds(wall.heartbeatMs)),
      id_(nodeId), tile_(tileId), rect_(rect), grid_(wall.regionGrid()) {
    transport_.subscribe(globalTopic());
    transport_.subscribe(nodeTopic(id_));
}

void MasterChannel::hold(const std::vector<uint32_t>& regions) {
    // Both lists increasing: a merge finds what to drop and what to add.
    size_t i = 0, k = 0;
    while (i < held_.size() || k < regions.size()) {
        if (k == regions.size() || (i < held_.size() && held_[i] < regions[k]))
            transport_.unsubscribe(regionTopic(held_[i++]));
        else if (i == held_.size() || regions[k] < held_[i])
            transport_.subscribe(regionTopic(regions[k++]));
        else
            ++i, ++k;
    }
    held_ = regions;
}

void MasterChannel::hello() {
    transport_.send(encode(HelloMessage{id_, kWireVersion, rect_}));
}
void MasterChannel::requestSnapshot() {
    transport_.send(encode(SnapshotRequestMessage{id_, rect_, gridKnown_ ? grid_.digest() : 0}));
}
void MasterChannel::heartbeat() {
    transport_.send(encode(HeartbeatMessage{id_, micros()}));
}
void MasterChannel::ready(uint64_t frame) {
    transport_.send(encode(ReadyMessage{frame, id_}));
}
void MasterChannel::stats(const nlohmann::json& stats) {
    transport_.send(encode(StatsMessage{id_, stats.dump()}));
}

void MasterChannel::pointer(uint32_t contact, InputMessage::State state, float x, float y) {
    transport_.send(encode(InputMessage{id_, contact, state, x, y}));
}

void MasterChannel::malformed(const std::string& what) {
    if (malformed_++ < 20)
        spdlog::warn("tile {}: dropped a message: {}", tile_, what);
}

bool MasterChannel::receive(ChannelListener& listener,
                            std::chrono::steady_clock::time_point deadline) {
    try {
        switch (transport_.receive(bytes_, topic_, deadline)) {
        case NodeTransport::Source::Control:
            dispatchControl(listener);
            return true;
        case NodeTransport::Source::Broadcast:
            dispatchBroadcast(listener);
            return true;
        case NodeTransport::Source::None:
            return false;
        }
    } catch (const std::bad_alloc&) {
        malformed("a message too large to hold");
        throw;
    }
    return false;
}

void MasterChannel::dispatchControl(ChannelListener& listener) {
    Message m;
    std::string error;
    if (!decodeMessage(bytes_, m, error))
        return malformed(error);
    if (m.type == MessageType::Operator) {
        OperatorMessage request;
        if (!decode(bytes_, request, error))
            return malformed(error);
        return listener.onOperator(request);
    }
    if (m.type == MessageType::Texture)
        return texture(listener);
    if (m.type != MessageType::Snapshot)
        return malformed(std::string("unexpected ") + toString(m.type) + " on the control socket");
    Snapshot s;
    if (!decodeSnapshot(bytes_, s, error))
        return malformed(error);
    listener.onSnapshot(std::move(s));
}

void MasterChannel::dispatchBroadcast(ChannelListener& listener) {
    Message m;
    std::string error;
    if (!decodeMessage(bytes_, m, error))
        return malformed(error);
    switch (m.type) {
    case MessageType::Delta: {
        TopicName topic;
        if (!parseTopic(std::span(topic_.data(), topic_.size()), topic) ||
            topic.kind == TopicName::Kind::Node)
            return malformed("a frame part under a topic that is no region's");
        return listener.onPart(topic.kind == TopicName::Kind::Global, topic.index, bytes_);
    }
    case MessageType::Swap: {
        SwapMessage s;
        if (!decode(bytes_, s, error))
            return malformed(error);
        return listener.onSwap(s);
    }
    case MessageType::Pattern: {
        PatternMessage p;
        if (!decode(bytes_, p, error))
            return malformed(error);
        return listener.onPattern(p);
    }
    case MessageType::Bye: {
        ByeMessage b;
        if (!decode(bytes_, b, error))
            return malformed(error);
        return listener.onBye(b);
    }
    case MessageType::Texture:
        return texture(listener);
    case MessageType::BufferImage: {
        BufferImageMessage b;
        if (!decode(bytes_, b, error))
            return malformed(error);
        return listener.onBufferImage(std::move(b));
    }
    default:
        return malformed(std::string("unexpected ") + toString(m.type) +
                         " on the broadcast socket");
    }
}

void MasterChannel::texture(ChannelListener& listener) {
    TextureMessage t;
    std::string error;
    if (corruptTextures_ && bytes_.size() > 16) { // test hook: the zstd frame's last byte
        --corruptTextures_;
        bytes_.back() ^= 0x5a;
        spdlog::warn("test hook: a texture message damaged on arrival");
    }
    if (!decode(bytes_, t, error))
        return malformed(error); // still missing: the node's cache asks again
    listener.onTexture(std::move(t));
}

void MasterChannel::dropDeltaOnce(uint64_t frame) {
    transport_.setDropHook([this, frame](std::span<const uint8_t> bytes) {
        DeltaFrame peek;
        std::string error;
        if (dropped_ || !decodeDelta(bytes, peek, error) || peek.frame != frame || !peek.commit)
            return false;
        spdlog::warn("test hook: dropping the delta of frame {}", frame);
        dropped_ = true;
        return true;
    });
}

} // namespace npr
