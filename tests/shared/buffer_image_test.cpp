// The buffer image message (a buffer as a picture for the render nodes) and the tile config
// that asks for one.
#include "protocol/buffer_image.h"
#include "wall/wall_config.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace npr {
namespace {

BufferImageMessage sample() {
    BufferImageMessage m;
    m.view = 2, m.layer = 7, m.frame = 1234, m.width = 40, m.height = 30;
    m.rgb.resize(40 * 30 * 3);
    for (size_t i = 0; i < m.rgb.size(); ++i)
        m.rgb[i] = uint8_t(i * 7 % 251);
    return m;
}

TEST(BufferImage, RoundTripsCompressed) {
    const BufferImageMessage m = sample();
    const auto bytes = encode(m);
    EXPECT_LT(bytes.size(), m.rgb.size()) << "compressed";
    BufferImageMessage back;
    std::string error;
    ASSERT_TRUE(decode(bytes, back, error)) << error;
    EXPECT_EQ(back.view, 2);
    EXPECT_FALSE(back.overlay);
    EXPECT_EQ(back.layer, 7u);
    EXPECT_EQ(back.frame, 1234u);
    EXPECT_EQ(back.width, 40);
    EXPECT_EQ(back.rgb, m.rgb);
    BufferImageMessage off;
    off.overlay = true; // the palette's view off: no picture
    ASSERT_TRUE(decode(encode(off), back, error)) << error;
    EXPECT_TRUE(back.overlay);
    EXPECT_EQ(back.width, 0);
}

TEST(BufferImage, RefusesWhatIsMalformedAndSaysWhy) {
    std::string error;
    BufferImageMessage out = sample();
    BufferImageMessage bad = sample();
    bad.view = 9;
    EXPECT_FALSE(decode(encode(bad), out, error));
    EXPECT_NE(error.find("view"), std::string::npos);
    bad = sample(), bad.width = 4000, bad.rgb.resize(4000 * 30 * 3);
    EXPECT_FALSE(decode(encode(bad), out, error));
    EXPECT_NE(error.find("2048"), std::string::npos);
    bad = sample(), bad.rgb.resize(bad.rgb.size() - 3); // a row's worth short of 40x30
    EXPECT_FALSE(decode(encode(bad), out, error));
    EXPECT_NE(error.find("declare"), std::string::npos);
    BufferImageMessage empty; // not the overlay: an empty picture is no picture
    EXPECT_FALSE(decode(encode(empty), out, error));
    auto cut = encode(sample());
    cut.resize(cut.size() - 5);
    EXPECT_FALSE(decode(cut, out, error)) << "a truncated message fails its checksum";
    EXPECT_EQ(out.rgb, sample().rgb) << "what was there is untouched";
}

TEST(BufferImage, ATileShowsTheCanvasOrANamedBuffer) {
    nlohmann::json doc = {
        {"canvas", {{"width", 800}, {"height", 600}}},
        {"wall",
         {{"tiles",
           {{{"id", 0}, {"rect", {0, 0, 800, 600}}},
            {{"id", 1}, {"rect", {0, 0, 800, 600}}, {"show", "buffer:orientation"}},
            {{"id", 2}, {"rect", {0, 0, 400, 300}}, {"show", "canvas"}}}}}}};
    std::vector<std::string> problems;
    const WallConfig c = parseWallConfig(doc, "wall.json", problems);
    ASSERT_TRUE(problems.empty()) << problems.front();
    EXPECT_EQ(c.tiles[0].showBuffer, -1);
    EXPECT_EQ(c.tiles[1].showBuffer, 2);
    EXPECT_EQ(c.tiles[2].showBuffer, -1);
    doc["wall"]["tiles"][1]["show"] = "buffer:paint";
    doc["wall"]["tiles"][2]["show"] = 3;
    parseWallConfig(doc, "wall.json", problems);
    ASSERT_EQ(problems.size(), 2u) << "every problem at once";
    EXPECT_NE(problems[0].find("wall.tiles[1].show"), std::string::npos) << problems[0];
    EXPECT_NE(problems[0].find("buffer:paint"), std::string::npos);
}

} // namespace
} // namespace npr
