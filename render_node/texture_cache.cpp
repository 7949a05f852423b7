// The node's texture cache.
#include "texture_cache.h"

#include "core/hash.h"
#include "image/builtin_textures.h"
#include "master_channel.h"
#include "render/renderer.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <iterator>

namespace npr {

namespace fs = std::filesystem;

constexpr int kMaxGap = 256;

TextureCache::TextureCache(fs::path dir, int tile) : dir_(std::move(dir)), tile_(tile) {}

fs::path TextureCache::fileOf(uint64_t hash) const {
    return dir_ / (hexDigest(hash) + ".tex");
}

bool TextureCache::load(uint64_t hash, Texture& out) {
    const fs::path file = fileOf(hash);
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return false;
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    std::string error;
    if (decodeTexture(bytes, out, error) && out.hash == hash)
        return true;
    spdlog::warn("tile {}: {}: {} (removed; asking the master again)", tile_, file.string(),
                 error.empty() ? "holds another texture" : error);
    std::error_code ec;
    fs::remove(file, ec);
    return false;
}

void TextureCache::keep(const Texture& texture) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    const fs::path file = fileOf(texture.hash);
    fs::path part = file;
    part += ".part";
    const std::vector<uint8_t> bytes = encodeTexture(texture);
    {
        std::ofstream out(part, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        if (!out) {
            spdlog::warn("tile {}: cannot write the texture cache {} (kept in memory only)", tile_,
                         part.string());
            return;
        }
    }
    fs::rename(part, file, ec); // whole or not at all: another node may share the folder
    if (ec)
        spdlog::warn("tile {}: cannot keep {}: {}", tile_, file.string(), ec.message());
}

bool TextureCache::place(Renderer& renderer, uint32_t index, const Texture& texture) {
    const bool stroke = texture.kind == TextureKind::Stroke;
    const auto count = [&] {
        return stroke ? renderer.strokeTextureCount() : renderer.imageTextureCount();
    };
    // The built-in ones are every build's own; a gap of more than kMaxGap (a scene out of
    // order, or a damaged one) is not filled with squares.
    const int builtin = stroke ? kBuiltinStrokeCount : kBuiltinImageCount;
    if (int(index) < builtin || int(index) > count() + kMaxGap)
        return false;
    if (const Texture* at = renderer.texture(texture.kind, int(index)))
        return at->hash != texture.hash && renderer.replaceTexture(int(index), texture);
    while (count() < int(index))
        renderer.addTexture(placeholderTexture(texture.kind, "(waiting)"));
    renderer.addTexture(texture);
    return true;
}

bool TextureCache::need(const std::string& scene, Renderer& renderer) {
    size_t skipped = 0;
    refs_ = sceneTextures(scene, skipped);
    if (skipped)
        spdlog::warn("tile {}: {} texture entr(ies) of the master's scene are malformed: left out",
                     tile_, skipped);
    missing_.clear();
    bool changed = false;
    for (const TextureRef& ref : refs_) {
        if (const Texture* at = renderer.texture(ref.kind, int(ref.index));
            at && at->hash == ref.hash)
            continue;
        Texture t;
        if (load(ref.hash, t)) {
            ++fromDisk_;
        } else {
            missing_.push_back(ref);
            t = placeholderTexture(ref.kind, ref.name);
        }
        t.name = ref.name;
        changed = place(renderer, ref.index, t) || changed;
    }
    if (!missing_.empty())
        spdlog::info("tile {}: {} of {} texture(s) not in {}: asking the master", tile_,
                     missing_.size(), refs_.size(), dir_.string());
    nextAsk_ = {};
    return changed;
}

bool TextureCache::arrived(const TextureMessage& m, Renderer& renderer) {
    ++received_;
    keep(m.texture);
    std::erase_if(missing_, [&](const TextureRef& r) { return r.hash == m.texture.hash; });
    const auto other = std::find_if(refs_.begin(), refs_.end(), [&](const TextureRef& r) {
        return r.kind == m.texture.kind && r.index == m.index && r.hash != m.texture.hash;
    });
    if (other != refs_.end())
        return false; // an older scene's texture: kept on disk, not drawn
    return place(renderer, m.index, m.texture);
}

std::vector<uint64_t> TextureCache::due(Clock::time_point now) {
    std::vector<uint64_t> hashes;
    if (missing_.empty() || now < nextAsk_)
        return hashes;
    for (const TextureRef& r : missing_)
        if (hashes.size() < TextureRequestMessage::kMaxHashes)
            hashes.push_back(r.hash);
    nextAsk_ = now + std::chrono::seconds(1);
    return hashes;
}

void TextureCache::ask(MasterChannel& channel) {
    std::vector<uint64_t> hashes = due(Clock::now());
    if (!hashes.empty())
        channel.send(encode(TextureRequestMessage{channel.nodeId(), std::move(hashes)}));
}

void TextureCache::stats(nlohmann::json& j) const {
    j["textures"] = {
        {"missing", missing_.size()}, {"fromDisk", fromDisk_}, {"received", received_}};
}

} // namespace npr
