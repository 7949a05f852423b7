// Textures: normalised pixels, their hash, files and the wire form.
#include "image/texture.h"

#include "core/bytes.h"
#include "core/error.h"
#include "core/hash.h"

#include <zstd.h>

#include <algorithm>

namespace npr {

const char* toString(TextureKind kind) {
    return kind == TextureKind::Stroke ? "stroke" : "image";
}

uint64_t textureHash(TextureKind kind, std::span<const uint8_t> pixels) {
    StateHasher h;
    h.value(uint8_t(kind));
    h.bytes(pixels.data(), pixels.size());
    return h.digest();
}

Texture makeTexture(const Image& image, TextureKind kind, std::string name) {
    Texture t;
    t.kind = kind;
    t.name = std::move(name);
    const int side = t.side(), channels = t.channels();
    const Image sized = resizeImage(image, side, side);
    t.pixels.resize(size_t(side) * size_t(side) * size_t(channels));
    const int c = sized.channels;
    for (size_t i = 0; i < size_t(side) * size_t(side); ++i) {
        const float* px = &sized.pixels[i * size_t(c)];
        for (int k = 0; k < channels; ++k) {
            float v;
            if (channels == 1)
                v = c == 4 || c == 2 ? px[c - 1] : px[0];
            else if (k < 3)
                v = c >= 3 ? px[k] : px[0];
            else
                v = c == 4 ? px[3] : (c == 2 ? px[1] : 1.0f);
            t.pixels[i * size_t(channels) + size_t(k)] =
                uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
        }
    }
    t.hash = textureHash(kind, t.pixels);
    return t;
}

Texture placeholderTexture(TextureKind kind, std::string name) {
    Image square;
    square.width = square.height = 4;
    square.channels = 4;
    square.pixels.assign(64, 1.0f);
    return makeTexture(square, kind, std::move(name));
}

Texture readTexture(const std::filesystem::path& file, TextureKind kind, std::string name) {
    int w = 0, h = 0, c = 0;
    readImageSize(file, w, h, c);
    if (w <= 0 || h <= 0)
        throw InputError(file, "has no pixels");
    if (w > kMaxTextureSourceSide || h > kMaxTextureSourceSide)
        throw InputError(file, std::to_string(w) + "x" + std::to_string(h) +
                                   " is larger than a texture may be made from (" +
                                   std::to_string(kMaxTextureSourceSide) + " a side)");
    return makeTexture(readImage(file), kind, std::move(name));
}

Image textureImage(const Texture& t) {
    Image out;
    out.width = out.height = t.side();
    out.channels = t.channels();
    out.pixels.resize(t.pixels.size());
    for (size_t i = 0; i < t.pixels.size(); ++i)
        out.pixels[i] = float(t.pixels[i]) / 255.0f;
    return out;
}

std::vector<uint8_t> encodeTexture(const Texture& t) {
    std::vector<uint8_t> out;
    ByteWriter w(out);
    w.u8(uint8_t(t.kind));
    w.varint(t.name.size());
    w.raw(t.name.data(), t.name.size());
    w.u64(t.hash);
    const size_t head = out.size();
    out.resize(head + ZSTD_compressBound(t.pixels.size()));
    const size_t packed =
        ZSTD_compress(out.data() + head, out.size() - head, t.pixels.data(), t.pixels.size(), 9);
    out.resize(ZSTD_isError(packed) ? head : head + packed);
    return out;
}

bool decodeTexture(std::span<const uint8_t> bytes, Texture& out, std::string& error) {
    const auto fail = [&](const std::string& why) {
        error = "texture: " + why;
        return false;
    };
    ByteReader r(bytes);
    const uint8_t kind = r.u8();
    const uint64_t nameSize = r.varint();
    if (!r.ok() || kind > 1)
        return fail("unknown kind");
    if (nameSize > 256 || nameSize > r.remaining())
        return fail("name longer than 256 bytes or the message");
    Texture t;
    t.kind = TextureKind(kind);
    t.name.assign(reinterpret_cast<const char*>(bytes.data() + r.position()), size_t(nameSize));
    r.skip(size_t(nameSize));
    t.hash = r.u64();
    if (!r.ok())
        return fail("truncated before the pixels");
    const size_t expected = size_t(t.side()) * size_t(t.side()) * size_t(t.channels());
    const uint8_t* packed = bytes.data() + r.position();
    const size_t packedSize = r.remaining();
    if (ZSTD_getFrameContentSize(packed, packedSize) != expected)
        return fail("pixels are not one zstd frame of " + std::to_string(expected) + " bytes");
    t.pixels.resize(expected);
    const size_t got = ZSTD_decompress(t.pixels.data(), expected, packed, packedSize);
    if (ZSTD_isError(got) || got != expected)
        return fail("pixels do not decompress");
    if (textureHash(t.kind, t.pixels) != t.hash)
        return fail("pixels do not match their hash " + hexDigest(t.hash));
    out = std::move(t);
    return true;
}

} // namespace npr
