// Operator and thumbnail messages.
#include "protocol/operator_messages.h"

#include "core/bytes.h"

namespace npr {

const char* toString(OperatorMessage::Action action) {
    switch (action) {
    case OperatorMessage::Action::Pattern:
        return "pattern";
    case OperatorMessage::Action::PatternOff:
        return "pattern off";
    case OperatorMessage::Action::ReloadCalibration:
        return "calibration reload";
    case OperatorMessage::Action::Restart:
        return "restart";
    case OperatorMessage::Action::Thumbnail:
        return "thumbnail";
    }
    return "unknown";
}

bool checkSetupPattern(const std::string& text, std::string& error) {
    if (text == "grid" || text == "ramps" || text == "white")
        return true;
    if (text.rfind("gray:", 0) == 0 || text.rfind("grey:", 0) == 0) {
        const std::string n = text.substr(5);
        if (!n.empty() && n.size() <= 3 && n.find_first_not_of("0123456789") == std::string::npos &&
            std::stoi(n) <= 255)
            return true;
    }
    error =
        "pattern \"" + text.substr(0, 40) + "\" is not one of grid, ramps, white, gray:N (0..255)";
    return false;
}

std::vector<uint8_t> encode(const OperatorMessage& m) {
    std::vector<uint8_t> payload;
    ByteWriter w(payload);
    w.u8(uint8_t(m.action));
    w.u16(m.maxSide);
    w.u64(m.request);
    const size_t n = std::min(m.pattern.size(), OperatorMessage::kMaxPattern);
    w.u8(uint8_t(n));
    w.raw(m.pattern.data(), n);
    return frameMessage(MessageType::Operator, payload);
}

bool decode(std::span<const uint8_t> bytes, OperatorMessage& out, std::string& e) {
    Message msg;
    if (!decodeMessageOf(bytes, MessageType::Operator, msg, e))
        return false;
    ByteReader r(msg.payload);
    OperatorMessage m;
    const uint8_t action = r.u8();
    m.maxSide = r.u16();
    m.request = r.u64();
    const uint8_t n = r.u8();
    if (!r.ok())
        return e = "operator message shorter than its fields", false;
    if (action < 1 || action > 5)
        return e = "operator action " + std::to_string(action) + " is not one this build knows",
               false;
    if (n > OperatorMessage::kMaxPattern || r.remaining() != n)
        return e = "operator pattern of " + std::to_string(r.remaining()) + " bytes (at most " +
                   std::to_string(OperatorMessage::kMaxPattern) + ")",
               false;
    m.action = OperatorMessage::Action(action);
    m.pattern.assign(reinterpret_cast<const char*>(msg.payload.data()) + r.position(), n);
    if (m.action == OperatorMessage::Action::Pattern && !checkSetupPattern(m.pattern, e))
        return false;
    if (m.maxSide < 8 || m.maxSide > ThumbnailMessage::kMaxSide)
        return e = "thumbnail side " + std::to_string(m.maxSide) + " is not in 8.." +
                   std::to_string(ThumbnailMessage::kMaxSide),
               false;
    out = std::move(m);
    return true;
}

std::vector<uint8_t> encode(const ThumbnailMessage& m) {
    std::vector<uint8_t> payload;
    payload.reserve(24 + m.rgb.size());
    ByteWriter w(payload);
    w.u32(m.node);
    w.u64(m.request);
    w.u64(m.frame);
    w.u16(m.width);
    w.u16(m.height);
    w.raw(m.rgb.data(), m.rgb.size());
    return frameMessage(MessageType::Thumbnail, payload);
}

bool decode(std::span<const uint8_t> bytes, ThumbnailMessage& out, std::string& e) {
    Message msg;
    if (!decodeMessageOf(bytes, MessageType::Thumbnail, msg, e))
        return false;
    ByteReader r(msg.payload);
    ThumbnailMessage m;
    m.node = r.u32();
    m.request = r.u64();
    m.frame = r.u64();
    m.width = r.u16();
    m.height = r.u16();
    if (!r.ok())
        return e = "thumbnail shorter than its header", false;
    if (m.width == 0 || m.height == 0 || m.width > ThumbnailMessage::kMaxSide ||
        m.height > ThumbnailMessage::kMaxSide)
        return e = "thumbnail of " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                   " pixels (each side 1.." + std::to_string(ThumbnailMessage::kMaxSide) + ")",
               false;
    const size_t size = size_t(m.width) * m.height * 3;
    if (r.remaining() != size)
        return e = "thumbnail of " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                   " carries " + std::to_string(r.remaining()) + " bytes, not " +
                   std::to_string(size),
               false;
    const uint8_t* p = msg.payload.data() + r.position();
    m.rgb.assign(p, p + size);
    out = std::move(m);
    return true;
}

} // namespace npr
