// Textures by content: a picture made into a stroke texture (256x256 coverage, one byte a
// texel) or an image primitive's picture (128x128 RGBA8), identified by a hash of those bytes.
// Every machine draws the same bytes: the master normalises once, the nodes upload as given.
#pragma once

#include "image/image_io.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace npr {

enum class TextureKind : uint8_t { Stroke = 0, Image = 1 };
const char* toString(TextureKind kind);

inline constexpr int kStrokeTextureSide = 256;
inline constexpr int kImageTextureSide = 128;
/// The largest picture a texture is made from, a side (bigger ones are refused by name).
inline constexpr int kMaxTextureSourceSide = 8192;

struct Texture {
    TextureKind kind = TextureKind::Stroke;
    std::string name;
    uint64_t hash = 0;           ///< textureHash of kind and pixels
    std::vector<uint8_t> pixels; ///< side x side, 1 channel (stroke) or RGBA (image)
    int side() const {
        return kind == TextureKind::Stroke ? kStrokeTextureSide : kImageTextureSide;
    }
    int channels() const { return kind == TextureKind::Stroke ? 1 : 4; }
};

/// The content hash: the kind and every byte.
uint64_t textureHash(TextureKind kind, std::span<const uint8_t> pixels);

/// Resized to the kind's side and reduced to 8 bits: for a stroke the alpha where the picture
/// has one, else its first channel (grey); for an image RGBA (grey spread, opaque without
/// alpha). The hash is set.
Texture makeTexture(const Image& image, TextureKind kind, std::string name);

/// A plain opaque square of the kind: what stands in for a picture that cannot be read, or for
/// a texture a render node is still waiting for.
Texture placeholderTexture(TextureKind kind, std::string name);

/// Reads a picture (whatever OpenImageIO reads) into a texture. Throws InputError naming the
/// file: unreadable, empty, or larger than kMaxTextureSourceSide a side.
Texture readTexture(const std::filesystem::path& file, TextureKind kind, std::string name);

/// The texture's bytes as an image (for a window's renderer or a golden check).
Image textureImage(const Texture& texture);

/// A texture as bytes for the wire and the nodes' caches: kind u8, name (varint length and
/// bytes), hash u64, then the pixels zstd-compressed.
std::vector<uint8_t> encodeTexture(const Texture& texture);
/// Decodes and checks: a known kind, a name of at most 256 bytes, pixels of exactly the kind's
/// size, and the hash of what was decoded equal to the one it carries (false with why).
bool decodeTexture(std::span<const uint8_t> bytes, Texture& out, std::string& error);

} // namespace npr
