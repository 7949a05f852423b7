// Texture request and texture messages.
#include "protocol/texture_messages.h"

#include "core/bytes.h"
#include "core/hash.h"

#include <nlohmann/json.hpp>

#include <charconv>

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

namespace {

bool refOf(const nlohmann::json& e, TextureRef& ref) {
    if (!e.is_object() || !e.contains("kind") || !e.contains("index") || !e.contains("hash"))
        return false;
    const auto& kind = e["kind"];
    const auto& index = e["index"];
    const auto& hash = e["hash"];
    if (!kind.is_string() || !index.is_number_unsigned() || !hash.is_string())
        return false;
    const std::string k = kind.get<std::string>(), h = hash.get<std::string>();
    if ((k != "stroke" && k != "image") || index.get<uint64_t>() > TextureMessage::kMaxIndex ||
        h.size() != 16)
        return false;
    const auto [end, ec] = std::from_chars(h.data(), h.data() + h.size(), ref.hash, 16);
    if (ec != std::errc() || end != h.data() + h.size())
        return false;
    ref.kind = k == "stroke" ? TextureKind::Stroke : TextureKind::Image;
    ref.index = uint32_t(index.get<uint64_t>());
    ref.name = e.contains("name") && e["name"].is_string() ? e["name"].get<std::string>() : "";
    return true;
}

} // namespace

std::string sceneWithTextures(const std::string& scene, const std::vector<TextureRef>& refs) {
    nlohmann::json j = nlohmann::json::parse(scene, nullptr, false);
    if (!j.is_object())
        j = nlohmann::json::object();
    nlohmann::json list = nlohmann::json::array();
    for (const TextureRef& r : refs)
        list.push_back({{"kind", toString(r.kind)},
                        {"index", r.index},
                        {"name", r.name},
                        {"hash", hexDigest(r.hash)}});
    j["textures"] = std::move(list);
    return j.dump();
}

std::vector<TextureRef> sceneTextures(const std::string& scene, size_t& skipped) {
    std::vector<TextureRef> refs;
    skipped = 0;
    const nlohmann::json j = nlohmann::json::parse(scene, nullptr, false);
    if (!j.is_object() || !j.contains("textures") || !j["textures"].is_array())
        return refs;
    for (const auto& e : j["textures"]) {
        TextureRef ref;
        if (refOf(e, ref))
            refs.push_back(std::move(ref));
        else
            ++skipped;
    }
    return refs;
}

} // namespace npr
