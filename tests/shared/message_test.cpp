// Wire framing: round trips, and every way a message can be broken is refused with a reason.
#include "protocol/message.h"
#include "protocol/operator_messages.h"

#include <gtest/gtest.h>

#include <cmath>

namespace npr {
namespace {

TEST(Message, FixedMessagesRoundTrip) {
    std::string error;
    HelloMessage hello{7, kWireVersion, {680, 510, 760, 570}}, h2;
    ASSERT_TRUE(decode(encode(hello), h2, error)) << error;
    EXPECT_EQ(h2.node, 7u);
    EXPECT_EQ(h2.rect.x, 680.0f);
    EXPECT_EQ(h2.rect.height, 570.0f);
    ReadyMessage ready{123456789012ull, 3}, r2;
    ASSERT_TRUE(decode(encode(ready), r2, error)) << error;
    EXPECT_EQ(r2.frame, 123456789012ull);
    EXPECT_EQ(r2.node, 3u);
    SwapMessage swap{42, 1234567}, s2;
    ASSERT_TRUE(decode(encode(swap), s2, error)) << error;
    EXPECT_EQ(s2.frame, 42u);
    EXPECT_EQ(s2.inputMicros, 1234567u);
    StatsMessage stats{3, R"({"presented": 12})"}, st2;
    ASSERT_TRUE(decode(encode(stats), st2, error)) << error;
    EXPECT_EQ(st2.node, 3u);
    EXPECT_EQ(st2.json, stats.json);
    ByeMessage bye{900}, by2;
    ASSERT_TRUE(decode(encode(bye), by2, error)) << error;
    EXPECT_EQ(by2.frame, 900u);
    SnapshotRequestMessage request{4, {0, 0, 2800, 2100}}, rq2;
    ASSERT_TRUE(decode(encode(request), rq2, error)) << error;
    EXPECT_EQ(rq2.node, 4u);
    EXPECT_EQ(rq2.rect.width, 2800.0f);
    // A rectangle that is no canvas rectangle is refused.
    EXPECT_FALSE(decode(encode(SnapshotRequestMessage{4, {0, 0, -5, 10}}), rq2, error));
    EXPECT_NE(error.find("rectangle"), std::string::npos) << error;
    // A swap is two varints: a few bytes, whatever the frame.
    EXPECT_LE(encode(SwapMessage{123456, 0}).size(), kWireHeaderSize + 4);
    HeartbeatMessage beat{2, 99}, b2;
    ASSERT_TRUE(decode(encode(beat), b2, error)) << error;
    EXPECT_EQ(b2.microseconds, 99u);
    InputMessage input{3, 17, InputMessage::State::Up, 1234.5f, 99.25f}, in2;
    ASSERT_TRUE(decode(encode(input), in2, error)) << error;
    EXPECT_EQ(in2.node, 3u);
    EXPECT_EQ(in2.contact, 17u);
    EXPECT_EQ(in2.state, InputMessage::State::Up);
    EXPECT_FLOAT_EQ(in2.x, 1234.5f);
    EXPECT_FLOAT_EQ(in2.y, 99.25f);
    // A state that is not one, and a position that is not a place, are refused.
    auto bad = encode(input);
    bad[kWireHeaderSize + 8] = 7;
    bad = frameMessage(MessageType::Input, std::span(bad).subspan(kWireHeaderSize));
    EXPECT_FALSE(decode(bad, in2, error));
    EXPECT_NE(error.find("input state 7"), std::string::npos);
    EXPECT_FALSE(decode(encode(InputMessage{3, 1, InputMessage::State::Move, std::nanf(""), 0}),
                        in2, error));
}

TEST(Message, BrokenMessagesAreRefusedWithAReason) {
    const auto good = encode(ReadyMessage{5, 1});
    auto expectRefused = [](std::vector<uint8_t> bytes, const std::string& reason) {
        ReadyMessage out{77, 77};
        std::string error;
        EXPECT_FALSE(decode(bytes, out, error));
        EXPECT_NE(error.find(reason), std::string::npos) << error;
        EXPECT_EQ(out.frame, 77u); // untouched
    };
    expectRefused({}, "shorter than its header");
    expectRefused(std::vector<uint8_t>(good.begin(), good.end() - 1), "checksum");
    auto badMagic = good;
    badMagic[0] ^= 0x10;
    expectRefused(badMagic, "bad magic");
    auto badVersion = good;
    badVersion[0] = kWireMagic | 9;
    expectRefused(badVersion, "protocol version 9");
    auto badType = good;
    badType[1] = 99;
    expectRefused(badType, "unknown message type 99");
    auto corrupt = good;
    ASSERT_GT(corrupt.size(), kWireHeaderSize);
    corrupt[kWireHeaderSize] ^= 0x40;
    expectRefused(corrupt, "checksum");
    expectRefused(encode(SwapMessage{5}), "expected a ready message, got swap");
}

TEST(OperatorMessages, RoundTripAndBounds) {
    OperatorMessage m;
    m.action = OperatorMessage::Action::Pattern;
    m.pattern = "gray:64";
    m.request = 9;
    OperatorMessage back;
    std::string error;
    ASSERT_TRUE(decode(encode(m), back, error)) << error;
    EXPECT_EQ(back.action, m.action);
    EXPECT_EQ(back.pattern, "gray:64");
    EXPECT_EQ(back.request, 9u);
    m.pattern = "plaid"; // not a set-up pattern
    EXPECT_FALSE(decode(encode(m), back, error));
    EXPECT_NE(error.find("plaid"), std::string::npos) << error;
    m.action = OperatorMessage::Action::Thumbnail;
    m.maxSide = 4000;
    EXPECT_FALSE(decode(encode(m), back, error));
    auto bad = encode(OperatorMessage{});
    bad[kWireHeaderSize] = 42; // an action this build does not know
    bad = frameMessage(MessageType::Operator, std::span(bad).subspan(kWireHeaderSize));
    EXPECT_FALSE(decode(bad, back, error));
    EXPECT_NE(error.find("42"), std::string::npos) << error;

    ThumbnailMessage t;
    t.node = 3, t.request = 9, t.frame = 120, t.width = 5, t.height = 2;
    t.rgb.assign(30, 200);
    ThumbnailMessage tb;
    ASSERT_TRUE(decode(encode(t), tb, error)) << error;
    EXPECT_EQ(tb.rgb, t.rgb);
    EXPECT_EQ(tb.frame, 120u);
    t.rgb.pop_back(); // fewer bytes than its size says
    EXPECT_FALSE(decode(encode(t), tb, error));
    EXPECT_NE(error.find("29 bytes"), std::string::npos) << error;
    t.width = 600, t.rgb.assign(size_t(600) * 2 * 3, 0); // over the side limit
    EXPECT_FALSE(decode(encode(t), tb, error));
}

} // namespace
} // namespace npr
