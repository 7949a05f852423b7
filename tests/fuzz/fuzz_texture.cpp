// Fuzz target: the texture decoder (textures sent to render nodes and kept in their caches).
// What decodes must carry pixels matching its hash, and encode to bytes that decode the same.
#include "image/texture.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    npr::Texture t, again;
    std::string error;
    if (!npr::decodeTexture({data, size}, t, error)) {
        if (error.empty())
            std::abort();
        return 0;
    }
    if (npr::textureHash(t.kind, t.pixels) != t.hash)
        std::abort();
    if (!npr::decodeTexture(npr::encodeTexture(t), again, error) || again.pixels != t.pixels ||
        again.hash != t.hash || again.name != t.name || again.kind != t.kind)
        std::abort();
    return 0;
}
