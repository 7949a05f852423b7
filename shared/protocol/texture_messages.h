// Textures by content on the wall: a node asks the master for the textures it lacks (by hash),
// and the master sends a texture's bytes once to the node that asked, or to every node when a
// texture is added while the wall runs. A node keeps what it received in its disk cache.
#pragma once

#include "image/texture.h"
#include "protocol/message.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// Node to master, on the node's control socket.
struct TextureRequestMessage {
    static constexpr size_t kMaxHashes = 4096;
    uint32_t node = 0;
    std::vector<uint64_t> hashes;
};

/// Master to node(s): the texture at `index` among its kind's (the canvas's library order).
struct TextureMessage {
    static constexpr uint32_t kMaxIndex = 65535; ///< primitives hold a 16-bit texture index
    uint32_t index = 0;
    Texture texture;
};

std::vector<uint8_t> encode(const TextureRequestMessage& m);
std::vector<uint8_t> encode(const TextureMessage& m);
/// Each decodes a whole framed message of its type; false (with why) for anything malformed,
/// and for a texture whose bytes do not match its hash (the node drops it and asks again).
bool decode(std::span<const uint8_t> bytes, TextureRequestMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, TextureMessage& out, std::string& error);

/// A user texture of the canvas as the scene lists it for the nodes (the built-in ones every
/// build has are not listed): where it goes among its kind's, its name and its hash.
struct TextureRef {
    TextureKind kind = TextureKind::Stroke;
    uint32_t index = 0;
    std::string name;
    uint64_t hash = 0;
    bool operator==(const TextureRef&) const = default;
};
/// The scene's JSON with its "textures" list set to `refs` (any list there before is
/// replaced): [{"kind": "stroke", "index": 4, "name": "...", "hash": "16 hex digits"}, ...].
std::string sceneWithTextures(const std::string& scene, const std::vector<TextureRef>& refs);
/// The scene's list, in its order; an entry of the wrong shape is left out and counted in
/// `skipped`. A scene that is not a JSON object lists nothing.
std::vector<TextureRef> sceneTextures(const std::string& scene, size_t& skipped);

} // namespace npr
