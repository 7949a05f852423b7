// The parameter buffer: fixed-size binary form and JSON form.
#include "canvas/parameter_buffer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace npr {
namespace {

ParameterBuffer sample() {
    ParameterBuffer p;
    p.users[3].tool = ToolKind::Motion;
    p.users[3].motionMode = MotionMode::Repel;
    p.users[3].radius = 77;
    p.users[5].createKind = PrimitiveKind::Image;
    p.users[5].createTexture = 12;
    p.activeLayer = 4;
    p.dimInactiveLayers = true;
    p.background = {0.1f, 0.2f, 0.3f};
    return p;
}

TEST(ParameterBuffer, FixedSizeRoundTrip) {
    const ParameterBuffer p = sample();
    const auto bytes = p.serialize();
    EXPECT_EQ(bytes.size(), ParameterBuffer::serializedSize());
    EXPECT_EQ(ParameterBuffer{}.serialize().size(), bytes.size());
    ParameterBuffer q;
    std::string error;
    ASSERT_TRUE(ParameterBuffer::deserialize(bytes, q, error)) << error;
    EXPECT_EQ(q, p);
}

TEST(ParameterBuffer, AVersion1BufferReadsWithDirectOffAndNoView) {
    ParameterBuffer p = sample();
    p.users[3].direct = true;
    p.shownBuffer = 3;
    const auto v2 = p.serialize();
    // The same buffer as version 1 wrote it: no direct byte after each user, no view byte.
    const size_t user = (v2.size() - 4 - 4 - 4 - 1 - 12 - 1) / kMaxUsers;
    std::vector<uint8_t> v1 = {1, 0, 0, 0};
    for (int u = 0; u < kMaxUsers; ++u)
        v1.insert(v1.end(), v2.begin() + 4 + long(u * user),
                  v2.begin() + 4 + long((u + 1) * user - 1));
    v1.insert(v1.end(), v2.end() - 22, v2.end() - 1);
    ASSERT_EQ(v1.size(), ParameterBuffer::serializedSize(1));
    ParameterBuffer q;
    std::string error;
    ASSERT_TRUE(ParameterBuffer::deserialize(v1, q, error)) << error;
    ParameterBuffer expected = p;
    expected.users[3].direct = false;
    expected.shownBuffer = 0;
    EXPECT_EQ(q, expected);
    ASSERT_TRUE(ParameterBuffer::deserialize(v2, q, error)) << error;
    EXPECT_TRUE(q.users[3].direct);
    EXPECT_EQ(q.shownBuffer, 3);
    auto badView = v2;
    badView.back() = kShownBufferMax + 1;
    EXPECT_FALSE(ParameterBuffer::deserialize(badView, q, error));
}

TEST(ParameterBuffer, RejectsBadBytes) {
    auto bytes = sample().serialize();
    ParameterBuffer q = sample();
    std::string error;
    EXPECT_FALSE(ParameterBuffer::deserialize(std::span(bytes).first(bytes.size() - 1), q, error));
    EXPECT_NE(error.find("bytes"), std::string::npos);
    auto badVersion = bytes;
    badVersion[0] = 9;
    EXPECT_FALSE(ParameterBuffer::deserialize(badVersion, q, error));
    auto badTool = bytes;
    badTool[4] = 200; // users[0].tool
    EXPECT_FALSE(ParameterBuffer::deserialize(badTool, q, error));
    EXPECT_EQ(q, sample()); // untouched on failure
}

TEST(ParameterBuffer, JsonRoundTripAndValidation) {
    const ParameterBuffer p = sample();
    ParameterBuffer q;
    std::vector<std::string> errors;
    fromJson(toJson(p), q, errors, "p");
    EXPECT_TRUE(errors.empty());
    EXPECT_EQ(q, p);
    fromJson(nlohmann::json{{"users", {{{"tool", "hammer"}, {"radius", -3}, {"strength", 2}}}}}, q,
             errors, "p");
    ASSERT_EQ(errors.size(), 3u); // every problem, not just the first
    EXPECT_NE(errors[0].find("hammer"), std::string::npos);
}

} // namespace
} // namespace npr
