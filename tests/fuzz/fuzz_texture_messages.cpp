// Fuzz target: the texture request and texture message decoders (a node's control socket and
// the master's texture broadcasts), reached past the checksum by sealing the input as either;
// and the input as a snapshot's scene, whose texture list a node reads.
#include "protocol/texture_messages.h"

#include <cstdlib>
#include <cstring>

namespace {

std::vector<uint8_t> sealed(npr::MessageType type, const uint8_t* data, size_t size) {
    std::vector<uint8_t> m(npr::kWireHeaderSize + size);
    if (size)
        std::memcpy(m.data() + npr::kWireHeaderSize, data, size);
    npr::sealMessage(type, m);
    return m;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string error;
    npr::TextureRequestMessage request, requestAgain;
    if (npr::decode(sealed(npr::MessageType::TextureRequest, data, size), request, error)) {
        if (!npr::decode(npr::encode(request), requestAgain, error) ||
            requestAgain.hashes != request.hashes || requestAgain.node != request.node)
            std::abort();
    } else if (error.empty()) {
        std::abort();
    }
    npr::TextureMessage texture, textureAgain;
    error.clear();
    if (npr::decode(sealed(npr::MessageType::Texture, data, size), texture, error)) {
        if (npr::textureHash(texture.texture.kind, texture.texture.pixels) != texture.texture.hash)
            std::abort(); // what decodes matches its hash
        if (!npr::decode(npr::encode(texture), textureAgain, error) ||
            textureAgain.index != texture.index ||
            textureAgain.texture.pixels != texture.texture.pixels)
            std::abort();
    } else if (error.empty()) {
        std::abort();
    }
    size_t skipped = 0;
    const std::vector<npr::TextureRef> refs =
        npr::sceneTextures(std::string(reinterpret_cast<const char*>(data), size), skipped);
    if (!refs.empty() && npr::sceneTextures(npr::sceneWithTextures("{}", refs), skipped) != refs)
        std::abort(); // what was read writes back the same
    return 0;
}
