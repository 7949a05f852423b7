// The binary primitive table: round trip and every way a file can be broken.
#include "primitives/primitive_table.h"

#include <gtest/gtest.h>

#include <cstring>

namespace npr {
namespace {

std::vector<Primitive> sample() {
    std::vector<Primitive> v;
    for (uint32_t i = 0; i < 50; ++i) {
        Primitive p;
        p.x = float(i) * 3.5f;
        p.y = float(i) * 1.25f;
        p.size = 10 + float(i);
        p.angle = 0.1f * float(i);
        p.shape = 0.5f;
        p.rgba = 0xff000000u | i;
        p.id = 100 + 2 * i;
        p.kind = PrimitiveKind(i % 4);
        p.flags = kPrimitiveAlive;
        p.texture = uint16_t(i % 3);
        v.push_back(p);
    }
    return v;
}

TEST(PrimitiveTable, RoundTrip) {
    const auto in = sample();
    const auto bytes = encodePrimitiveTable(in);
    std::vector<Primitive> out;
    std::string error;
    ASSERT_TRUE(decodePrimitiveTable(bytes, out, error)) << error;
    ASSERT_EQ(out.size(), in.size());
    for (size_t i = 0; i < in.size(); ++i)
        EXPECT_EQ(std::memcmp(&in[i], &out[i], sizeof(Primitive)), 0) << i;
}

TEST(PrimitiveTable, EmptyTableRoundTrips) {
    std::vector<Primitive> out;
    std::string error;
    EXPECT_TRUE(decodePrimitiveTable(encodePrimitiveTable({}), out, error)) << error;
    EXPECT_TRUE(out.empty());
}

TEST(PrimitiveTable, RejectsTruncation) {
    auto bytes = encodePrimitiveTable(sample());
    for (size_t cut : {size_t(0), size_t(5), size_t(31), bytes.size() / 2, bytes.size() - 1}) {
        std::vector<uint8_t> part(bytes.begin(), bytes.begin() + long(cut));
        std::vector<Primitive> out;
        std::string error;
        EXPECT_FALSE(decodePrimitiveTable(part, out, error)) << cut;
        EXPECT_TRUE(out.empty());
        EXPECT_NE(error.find("truncated"), std::string::npos) << error;
    }
}

TEST(PrimitiveTable, RejectsCorruption) {
    auto bytes = encodePrimitiveTable(sample());
    bytes[40] ^= 0x10;
    std::vector<Primitive> out;
    std::string error;
    EXPECT_FALSE(decodePrimitiveTable(bytes, out, error));
    EXPECT_NE(error.find("checksum"), std::string::npos) << error;
}

TEST(PrimitiveTable, RejectsForeignBytes) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    png.resize(200, 0);
    std::vector<Primitive> out;
    std::string error;
    EXPECT_FALSE(decodePrimitiveTable(png, out, error));
    EXPECT_NE(error.find("magic"), std::string::npos) << error;
}

} // namespace
} // namespace npr
