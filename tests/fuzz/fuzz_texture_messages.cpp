// Fuzz target: the texture request and texture message decoders (a node's control socket and
// the master's texture broadcasts), reached past the checksum by sealing the input as either.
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
    return 0;
}
