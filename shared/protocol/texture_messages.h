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

} // namespace npr
