// Message framing and the fixed messages.
#include "protocol/message.h"

#include "core/bytes.h"

#include <xxhash.h>

#include <cmath>

namespace npr {

const char* toString(MessageType type) {
    switch (type) {
    case MessageType::Hello:
        return "hello";
    case MessageType::SnapshotRequest:
        return "snapshot request";
    case MessageType::Snapshot:
        return "snapshot";
    case MessageType::Delta:
        return "delta";
    case MessageType::Ready:
        return "ready";
    case MessageType::Swap:
        return "swap";
    case MessageType::Heartbeat:
        return "heartbeat";
    case MessageType::Stats:
        return "stats";
    case MessageType::Bye:
        return "bye";
    case MessageType::Pattern:
        return "pattern";
    case MessageType::Input:
        return "input";
    case MessageType::Operator:
        return "operator";
    case MessageType::Thumbnail:
        return "thumbnail";
    case MessageType::TextureRequest:
        return "texture request";
    case MessageType::Texture:
        return "texture";
    case MessageType::BufferImage:
        return "buffer image";
    }
    return "unknown";
}

std::vector<uint8_t> frameMessage(MessageType type, std::span<const uint8_t> payload) {
    std::vector<uint8_t> out(kWireHeaderSize + payload.size());
    std::copy(payload.begin(), payload.end(), out.begin() + kWireHeaderSize);
    sealMessage(type, out);
    return out;
}

void sealMessage(MessageType type, std::span<uint8_t> message) {
    const auto payload = message.subspan(kWireHeaderSize);
    const uint32_t checksum = XXH32(payload.data(), payload.size(), 0);
    message[0] = kWireMagic | kWireVersion;
    message[1] = uint8_t(type);
    for (int i = 0; i < 4; ++i)
        message[2 + size_t(i)] = uint8_t(checksum >> (8 * i));
}

bool decodeMessage(std::span<const uint8_t> bytes, Message& out, std::string& error) {
    if (bytes.size() < kWireHeaderSize)
        return error = "message of " + std::to_string(bytes.size()) +
                       " bytes is shorter than its header",
               false;
    ByteReader r(bytes);
    const uint8_t first = r.u8(), type = r.u8();
    const uint8_t magic = first & 0xf0, version = first & 0x0f;
    const uint32_t checksum = r.u32();
    if (magic != kWireMagic)
        return error = "not an npr wire message (bad magic)", false;
    if (version != kWireVersion)
        return error = "protocol version " + std::to_string(version) + ", this build speaks " +
                       std::to_string(kWireVersion),
               false;
    if (type < uint8_t(MessageType::Hello) || type > uint8_t(MessageType::BufferImage))
        return error = "unknown message type " + std::to_string(type), false;
    const auto payload = bytes.subspan(kWireHeaderSize);
    if (payload.size() > kWireMaxPayload)
        return error = "payload of " + std::to_string(payload.size()) + " bytes exceeds the limit",
               false;
    if (XXH32(payload.data(), payload.size(), 0) != checksum)
        return error = "checksum mismatch", false;
    out.type = MessageType(type);
    out.payload = payload;
    return true;
}

bool decodeMessageOf(std::span<const uint8_t> bytes, MessageType type, Message& m,
                     std::string& error) {
    if (!decodeMessage(bytes, m, error))
        return false;
    if (m.type != type)
        return error = std::string("expected a ") + toString(type) + " message, got " +
                       toString(m.type),
               false;
    return true;
}

namespace {

template <class F> std::vector<uint8_t> build(MessageType type, F&& fill) {
    std::vector<uint8_t> payload;
    ByteWriter w(payload);
    fill(w);
    return frameMessage(type, payload);
}

/// Frames and type-checks, then reads a payload of exactly `size` bytes.
template <class F>
bool parse(std::span<const uint8_t> bytes, MessageType type, size_t size, std::string& error,
           F&& read) {
    Message m;
    if (!decodeMessageOf(bytes, type, m, error))
        return false;
    if (m.payload.size() != size)
        return error = std::string(toString(type)) + " payload has " +
                       std::to_string(m.payload.size()) + " bytes, expected " +
                       std::to_string(size),
               false;
    ByteReader r(m.payload);
    read(r);
    return r.ok() || (error = "truncated payload", false);
}

} // namespace

namespace {

void writeRect(ByteWriter& w, const NodeRect& r) {
    w.f32(r.x), w.f32(r.y), w.f32(r.width), w.f32(r.height);
}
NodeRect readRect(ByteReader& r) {
    NodeRect n;
    n.x = r.f32(), n.y = r.f32(), n.width = r.f32(), n.height = r.f32();
    return n;
}
bool rectOk(const NodeRect& r, std::string& e) {
    const bool ok = std::isfinite(r.x) && std::isfinite(r.y) && std::abs(r.x) < 1e7f &&
                    std::abs(r.y) < 1e7f && r.width >= 0 && r.width < 1e7f && r.height >= 0 &&
                    r.height < 1e7f;
    return ok || (e = "a node rectangle that is not a canvas rectangle", false);
}

} // namespace

std::vector<uint8_t> encode(const HelloMessage& m) {
    return build(MessageType::Hello, [&](ByteWriter& w) {
        w.u32(m.node), w.u16(m.protocol);
        writeRect(w, m.rect);
    });
}
std::vector<uint8_t> encode(const ReadyMessage& m) {
    return build(MessageType::Ready, [&](ByteWriter& w) { w.u64(m.frame), w.u32(m.node); });
}
std::vector<uint8_t> encode(const SwapMessage& m) {
    return build(MessageType::Swap, [&](ByteWriter& w) {
        w.varint(m.frame);
        w.varint(m.inputMicros);
    });
}
std::vector<uint8_t> encode(const HeartbeatMessage& m) {
    return build(MessageType::Heartbeat,
                 [&](ByteWriter& w) { w.u32(m.node), w.u64(m.microseconds); });
}

bool decode(std::span<const uint8_t> b, HelloMessage& o, std::string& e) {
    HelloMessage m;
    if (!parse(b, MessageType::Hello, 22, e,
               [&](ByteReader& r) {
                   m.node = r.u32(), m.protocol = r.u16();
                   m.rect = readRect(r);
               }) ||
        !rectOk(m.rect, e))
        return false;
    o = m;
    return true;
}
bool decode(std::span<const uint8_t> b, ReadyMessage& o, std::string& e) {
    ReadyMessage m;
    if (!parse(b, MessageType::Ready, 12, e,
               [&](ByteReader& r) { m.frame = r.u64(), m.node = r.u32(); }))
        return false;
    o = m;
    return true;
}
bool decode(std::span<const uint8_t> b, SwapMessage& o, std::string& e) {
    SwapMessage m;
    Message message;
    if (!decodeMessage(b, message, e))
        return false;
    if (message.type != MessageType::Swap)
        return e = std::string("expected a swap message, got ") + toString(message.type), false;
    ByteReader r(message.payload);
    m.frame = r.varint();
    m.inputMicros = r.varint();
    if (!r.ok() || r.position() != message.payload.size() || encode(m).size() != b.size())
        return e = "swap payload is not two minimal varints", false;
    o = m;
    return true;
}
bool decode(std::span<const uint8_t> b, HeartbeatMessage& o, std::string& e) {
    HeartbeatMessage m;
    if (!parse(b, MessageType::Heartbeat, 12, e,
               [&](ByteReader& r) { m.node = r.u32(), m.microseconds = r.u64(); }))
        return false;
    o = m;
    return true;
}
std::vector<uint8_t> encode(const StatsMessage& m) {
    std::vector<uint8_t> message(kWireHeaderSize + 4 + m.json.size());
    for (int i = 0; i < 4; ++i)
        message[kWireHeaderSize + size_t(i)] = uint8_t(m.node >> (8 * i));
    std::copy(m.json.begin(), m.json.end(), message.begin() + kWireHeaderSize + 4);
    sealMessage(MessageType::Stats, message);
    return message;
}
std::vector<uint8_t> encode(const PatternMessage& m) {
    return build(MessageType::Pattern, [&](ByteWriter& w) {
        w.u64(m.sequence);
        w.u32(m.tile);
        w.u32(uint32_t(m.index));
        w.u16(m.period);
        w.u16(m.shifts);
    });
}

bool decode(std::span<const uint8_t> b, PatternMessage& o, std::string& e) {
    PatternMessage m;
    if (!parse(b, MessageType::Pattern, 20, e, [&](ByteReader& r) {
            m.sequence = r.u64();
            m.tile = r.u32();
            m.index = int32_t(r.u32());
            m.period = r.u16();
            m.shifts = r.u16();
        }))
        return false;
    if (m.index < PatternMessage::kPatternEnd)
        return e = "pattern index " + std::to_string(m.index) + " is not a pattern", false;
    if (m.period < 2 || m.period > 1024 || m.shifts < 3 || m.shifts > 64)
        return e = "pattern period " + std::to_string(m.period) + " / shifts " +
                   std::to_string(m.shifts) + " out of range",
               false;
    o = m;
    return true;
}

std::vector<uint8_t> encode(const InputMessage& m) {
    return build(MessageType::Input, [&](ByteWriter& w) {
        w.u32(m.node), w.u32(m.contact), w.u8(uint8_t(m.state));
        w.f32(m.x), w.f32(m.y);
    });
}

bool decode(std::span<const uint8_t> b, InputMessage& o, std::string& e) {
    InputMessage m;
    uint8_t state = 0;
    if (!parse(b, MessageType::Input, 17, e, [&](ByteReader& r) {
            m.node = r.u32(), m.contact = r.u32(), state = r.u8();
            m.x = r.f32(), m.y = r.f32();
        }))
        return false;
    if (state > 2)
        return e = "input state " + std::to_string(state) + " is not down, move or up", false;
    if (!std::isfinite(m.x) || !std::isfinite(m.y) || std::abs(m.x) > 1e7f || std::abs(m.y) > 1e7f)
        return e = "input position is not a canvas position", false;
    m.state = InputMessage::State(state);
    o = m;
    return true;
}

std::vector<uint8_t> encode(const ByeMessage& m) {
    return build(MessageType::Bye, [&](ByteWriter& w) { w.u64(m.frame); });
}
std::vector<uint8_t> encode(const SnapshotRequestMessage& m) {
    return build(MessageType::SnapshotRequest, [&](ByteWriter& w) {
        w.u32(m.node);
        writeRect(w, m.rect);
        w.u64(m.gridDigest);
    });
}
bool decode(std::span<const uint8_t> b, StatsMessage& o, std::string& e) {
    Message m;
    if (!decodeMessage(b, m, e))
        return false;
    if (m.type != MessageType::Stats)
        return e = std::string("expected a stats message, got ") + toString(m.type), false;
    if (m.payload.size() < 4)
        return e = "stats payload shorter than its node id", false;
    ByteReader r(m.payload);
    o.node = r.u32();
    o.json.assign(reinterpret_cast<const char*>(m.payload.data()) + 4, m.payload.size() - 4);
    return true;
}
bool decode(std::span<const uint8_t> b, ByeMessage& o, std::string& e) {
    ByeMessage m;
    if (!parse(b, MessageType::Bye, 8, e, [&](ByteReader& r) { m.frame = r.u64(); }))
        return false;
    o = m;
    return true;
}
bool decode(std::span<const uint8_t> b, SnapshotRequestMessage& o, std::string& e) {
    SnapshotRequestMessage m;
    if (!parse(b, MessageType::SnapshotRequest, 28, e,
               [&](ByteReader& r) {
                   m.node = r.u32(), m.rect = readRect(r);
                   m.gridDigest = r.u64();
               }) ||
        !rectOk(m.rect, e))
        return false;
    o = m;
    return true;
}

} // namespace npr
