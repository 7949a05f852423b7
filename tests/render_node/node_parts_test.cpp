// The render node's parts that need neither GL nor a master: test hooks from the environment.
// (The channel, the mirror, the pass and the swap sync run in the wall tests, real processes.)
#include "core/error.h"
#include "frame_output.h"
#include "test_hooks.h"
#include "tile_operator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace npr {
namespace {

TEST(NodeTestHooks, ParseDropDeltaAndExitAfter) {
    const NodeTestHooks h = parseNodeTestHooks("drop-delta=30,exit-after=100,corrupt-textures=2");
    ASSERT_TRUE(h.dropDelta.has_value());
    EXPECT_EQ(*h.dropDelta, 30u);
    EXPECT_EQ(h.exitAfter, 100u);
    EXPECT_EQ(h.corruptTextures, 2u);
    const NodeTestHooks none = parseNodeTestHooks("");
    EXPECT_FALSE(none.dropDelta.has_value());
    EXPECT_EQ(none.exitAfter, 0u);
}

TEST(NodeTestHooks, AnUnknownHookOrABadNumberIsNamed) {
    try {
        parseNodeTestHooks("drop-delta=30,explode=1");
        FAIL() << "an unknown hook was taken";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("NPR_NODE_TEST_HOOKS: explode is not a hook"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(parseNodeTestHooks("drop-delta=3x"), InputError);
    EXPECT_THROW(parseNodeTestHooks("drop-delta"), InputError);
}

TEST(NodeTestHooks, ComeFromTheEnvironmentOnly) {
    ::unsetenv("NPR_NODE_TEST_HOOKS");
    EXPECT_FALSE(nodeTestHooksFromEnvironment().dropDelta.has_value());
    ::setenv("NPR_NODE_TEST_HOOKS", "drop-delta=7", 1);
    EXPECT_EQ(nodeTestHooksFromEnvironment().dropDelta.value_or(0), 7u);
    ::unsetenv("NPR_NODE_TEST_HOOKS");
}

// The present log has every frame from the snapshot on: presented ones with their time, the
// others (unchanged for the tile, or overtaken before their swap) with 0; and a last frame
// asked for but never presented is an error, not a silence.
TEST(FrameOutput, LogsEveryFrameAndRefusesToWriteALastFrameItNeverHad) {
    const auto dir = std::filesystem::temp_directory_path() / "npr-frame-output-test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    NodeOptions o;
    o.presentLog = dir / "present.log";
    o.lastFrame = dir / "last.png";
    {
        FrameOutput out(o);
        TileConfig tile;
        EXPECT_FALSE(out.writeLast(tile, 0)); // nothing presented yet
        out.started(10, 0xaa);
        out.drawn(12, 0xbb); // 11 did not change the tile
        out.presented(12, {});
        out.drawn(13, 0xcc);
        out.drawn(14, 0xdd); // 13 overtaken before its swap
        out.presented(14, {});
        out.ended(16); // 15 and 16 unchanged
    }
    std::ifstream in(o.presentLog);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    ASSERT_EQ(lines.size(), 6u);
    EXPECT_EQ(lines[0], "11 aa 0");
    EXPECT_EQ(lines[1].substr(0, 6), "12 bb ");
    EXPECT_NE(lines[1], "12 bb 0");
    EXPECT_EQ(lines[2], "13 cc 0");
    EXPECT_EQ(lines[3].substr(0, 6), "14 dd ");
    EXPECT_EQ(lines[4], "15 dd 0");
    EXPECT_EQ(lines[5], "16 dd 0");
    std::filesystem::remove_all(dir);
}

TEST(TileOperator, AThumbnailFitsItsSideAndKeepsThePicture) {
    Image frame;
    frame.width = 400, frame.height = 200, frame.channels = 4;
    frame.pixels.assign(size_t(400) * 200 * 4, 0.0f);
    for (int y = 0; y < 200; ++y)
        for (int x = 200; x < 400; ++x)
            frame.row(y)[x * 4 + 0] = 1.0f; // the right half red
    const ThumbnailMessage t = makeThumbnail(frame, 100);
    ASSERT_EQ(t.width, 100);
    ASSERT_EQ(t.height, 50);
    ASSERT_EQ(t.rgb.size(), 100u * 50u * 3u);
    const auto at = [&](int x, int y, int c) {
        return t.rgb[(size_t(y) * 100 + size_t(x)) * 3 + size_t(c)];
    };
    EXPECT_EQ(at(10, 25, 0), 0);
    EXPECT_EQ(at(90, 25, 0), 255);
    EXPECT_EQ(at(90, 25, 1), 0);
    const ThumbnailMessage small = makeThumbnail(frame, 4000); // never past the message's bound
    EXPECT_EQ(small.width, 400);
    const ThumbnailMessage tiny = makeThumbnail(frame, 1);
    EXPECT_EQ(tiny.width, 8);
}

} // namespace
} // namespace npr
