// Texture request and texture messages.
#include "protocol/texture_messages.h"

#include "core/bytes.h"

namespace npr {

std::vector<uint8_t> encode(const TextureRequestMessage& m) {
    std::vector<uint8_t> payload;
    ByteWriter w(payload);
    w.varint(m.node);
    const size_t n = std::min(m.hashes.size(), TextureRequestMessage::kMaxHashes);
    w.varint(n);
    for (size_t i = 0; i < n; ++i)
        w.u64(m.hashes[i]);
    return frameMessage(MessageType::TextureRequest, payload);
}

bool decode(std::span<const uint8_t> bytes, TextureRequestMessage& out, std::string& error) {
    Message m;
    if (!decodeMessageOf(bytes, MessageType::TextureRequest, m, error))
        return false;
    ByteReader r(m.payload);
    TextureRequestMessage t;
    const uint64_t node = r.varint(), n = r.varint();
    if (!r.ok() || node > UINT32_MAX)
        return error = "texture request: truncated header", false;
    if (n > TextureRequestMessage::kMaxHashes || n * 8 != r.remaining())
        return error = "texture request: " + std::to_string(n) +
                       " hashes do not fit the message (at most 4096)",
               false;
    t.node = uint32_t(node);
    t.hashes.resize(size_t(n));
    for (uint64_t& h : t.hashes)
        h = r.u64();
    out = std::move(t);
    return true;
}

std::vector<uint8_t> encode(const TextureMessage& m) {
    std::vector<uint8_t> payload;
    ByteWriter w(payload);
    w.varint(m.index);
    const std::vector<uint8_t> texture = encodeTexture(m.texture);
    w.raw(texture.data(), texture.size());
    return frameMessage(MessageType::Texture, payload);
}

bool decode(std::span<const uint8_t> bytes, TextureMessage& out, std::string& error) {
    Message m;
    if (!decodeMessageOf(bytes, MessageType::Texture, m, error))
        return false;
    ByteReader r(m.payload);
    const uint64_t index = r.varint();
    if (!r.ok() || index > TextureMessage::kMaxIndex)
        return error = "texture message: index out of range", false;
    TextureMessage t;
    t.index = uint32_t(index);
    if (!decodeTexture(m.payload.subspan(r.position()), t.texture, error))
        return false;
    out = std::move(t);
    return true;
}

} // namespace npr
