// Textures by content: normalised bytes, a hash that names them, a wire form that refuses
// what does not match its hash, and pictures too big or unreadable named and refused.
#include "core/error.h"
#include "image/texture.h"
#include "protocol/texture_messages.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace npr {
namespace {

Image gradient(int w, int h, int channels) {
    Image im;
    im.width = w, im.height = h, im.channels = channels;
    im.pixels.resize(size_t(w) * size_t(h) * size_t(channels));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c)
                im.row(y)[size_t(x) * size_t(channels) + size_t(c)] =
                    float(x) / float(w - 1) * (c == channels - 1 ? 1.0f : 0.5f);
    return im;
}

/// A scratch folder for the test, removed when it ends (also after a failure).
struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("npr-texture-test-" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(dir); }
    ~Scratch() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    std::filesystem::path operator/(const std::string& name) const { return dir / name; }
};

TEST(Texture, StrokeTakesTheAlphaAndTheHashNamesTheBytes) {
    const Texture t = makeTexture(gradient(64, 32, 4), TextureKind::Stroke, "ramp");
    ASSERT_EQ(t.pixels.size(), size_t(256 * 256));
    EXPECT_LT(t.pixels[0], 10);    // alpha 0 on the left
    EXPECT_GT(t.pixels[255], 245); // alpha 1 on the right
    EXPECT_EQ(t.hash, textureHash(TextureKind::Stroke, t.pixels));
    const Texture same = makeTexture(gradient(64, 32, 4), TextureKind::Stroke, "other name");
    EXPECT_EQ(same.hash, t.hash) << "the name is not the content";
    const Texture image = makeTexture(gradient(64, 32, 4), TextureKind::Image, "ramp");
    EXPECT_EQ(image.pixels.size(), size_t(128 * 128 * 4));
    EXPECT_NE(image.hash, t.hash);
}

TEST(Texture, WireFormRoundTripsAndRefusesAWrongHash) {
    const Texture t = makeTexture(gradient(40, 40, 1), TextureKind::Stroke, "grey");
    std::vector<uint8_t> bytes = encodeTexture(t);
    EXPECT_LT(bytes.size(), t.pixels.size() / 4) << "compressed";
    Texture back;
    std::string why;
    ASSERT_TRUE(decodeTexture(bytes, back, why)) << why;
    EXPECT_EQ(back.pixels, t.pixels);
    EXPECT_EQ(back.name, "grey");
    EXPECT_EQ(back.hash, t.hash);
    bytes[1 + 1 + 4] ^= 1; // a bit of the hash
    EXPECT_FALSE(decodeTexture(bytes, back, why));
    EXPECT_NE(why.find("hash"), std::string::npos) << why;
    EXPECT_EQ(back.name, "grey") << "a failed decode leaves the output as it was";
    bytes.resize(bytes.size() - 3);
    EXPECT_FALSE(decodeTexture(bytes, back, why));
}

TEST(Texture, TooLargeOrUnreadablePicturesAreNamed) {
    const Scratch scratch;
    const auto big = scratch / "big.png";
    writeImage(big, gradient(kMaxTextureSourceSide + 1, 2, 1));
    try {
        readTexture(big, TextureKind::Stroke, "big");
        FAIL() << "an oversized picture became a texture";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("big.png"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("8192"), std::string::npos) << e.what();
    }
    const auto junk = scratch / "junk.png";
    { std::ofstream(junk) << "not a picture"; }
    EXPECT_THROW(readTexture(junk, TextureKind::Image, "junk"), InputError);
    const auto fine = scratch / "fine.png";
    writeImage(fine, gradient(300, 200, 3));
    EXPECT_EQ(readTexture(fine, TextureKind::Stroke, "fine").pixels.size(), size_t(256 * 256));
}

TEST(TextureMessages, RequestAndTextureRoundTripAndABadTextureIsRefused) {
    TextureRequestMessage request;
    request.node = 3;
    request.hashes = {1, 0xfedcba9876543210ull};
    TextureRequestMessage back;
    std::string why;
    ASSERT_TRUE(decode(encode(request), back, why)) << why;
    EXPECT_EQ(back.node, 3u);
    EXPECT_EQ(back.hashes, request.hashes);

    TextureMessage m;
    m.index = 5;
    m.texture = makeTexture(gradient(32, 32, 1), TextureKind::Stroke, "ramp");
    std::vector<uint8_t> bytes = encode(m);
    TextureMessage got;
    ASSERT_TRUE(decode(bytes, got, why)) << why;
    EXPECT_EQ(got.index, 5u);
    EXPECT_EQ(got.texture.hash, m.texture.hash);
    // A texture whose bytes were changed on the way (and the frame sealed again, as a faulty
    // sender would): its hash no longer matches and it is dropped.
    m.texture.pixels[100] ^= 0xff;
    bytes = encode(m);
    EXPECT_FALSE(decode(bytes, got, why));
    EXPECT_NE(why.find("hash"), std::string::npos) << why;
    EXPECT_EQ(got.index, 5u) << "a refused message leaves the output as it was";
}

} // namespace
} // namespace npr
