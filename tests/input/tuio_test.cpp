// TUIO: real bundles from another OSC implementation (the npm `osc` package, in a separate
// Node.js process) over loopback UDP, and bundles built with liblo for the ordering rules.
#include "input/tuio.h"

#include <gtest/gtest.h>
#include <lo/lo.h>

#include <chrono>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

extern char** environ;

namespace {

using namespace npr::input;
namespace fs = std::filesystem;

struct Seen {
    uint32_t id, deviceId;
    std::string state, kind;
    float nx, ny, pressure;
};

std::vector<Seen> flatten(const std::vector<TouchFrame>& frames) {
    std::vector<Seen> out;
    for (const TouchFrame& f : frames)
        for (const TouchContact& c : f.contacts)
            out.push_back(
                {c.id, c.deviceId, toString(c.state), toString(c.kind), c.nx, c.ny, c.pressure});
    return out;
}

TEST(Tuio, BundlesFromASeparateProcessOverLoopback) {
    const fs::path script = fs::path(NPR_SOURCE_DIR) / "tests/tuio/send_tuio.js";
    ASSERT_TRUE(fs::exists(script.parent_path() / "node_modules/osc"))
        << "the npm osc package is missing: scripts/setup installs it (npm ci in tests/tuio)";
    TuioReceiver receiver(0);
    const std::string port = std::to_string(receiver.port());
    const std::string scriptPath = script.string();
    std::vector<char*> argv{const_cast<char*>("node"), const_cast<char*>(scriptPath.c_str()),
                            const_cast<char*>(port.c_str()), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(posix_spawnp(&pid, "node", nullptr, nullptr, argv.data(), environ), 0)
        << "node (Node.js) is not on PATH: scripts/setup installs it";
    std::vector<TouchFrame> frames;
    const auto collect = [&](const TouchFrame& f) { frames.push_back(f); };
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (waitpid(pid, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < deadline)
        receiver.poll(20, collect);
    for (int i = 0; i < 10; ++i)
        receiver.poll(20, collect); // what is still in the socket
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the sender failed";
    const std::vector<Seen> got = flatten(frames);
    // 13 bundles: 12 frames, one late one dropped (fseq 2 after 3: its positions never show).
    EXPECT_EQ(receiver.stats().bundles, 13u);
    EXPECT_EQ(receiver.stats().lateFrames, 1u);
    EXPECT_EQ(receiver.stats().malformed, 0u);
    const std::vector<std::tuple<uint32_t, const char*, const char*>> want = {
        {10, "down", "finger"}, {10, "move", "finger"}, {10, "move", "finger"},
        {11, "down", "finger"}, {10, "up", "finger"},   {11, "move", "finger"},
        {11, "up", "finger"},   {20, "down", "object"}, {20, "up", "object"},
        {30, "down", "blob"},   {30, "up", "blob"},     {40, "down", "finger"},
        {40, "move", "finger"}, {40, "up", "finger"}};
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(got[i].deviceId, std::get<0>(want[i])) << i;
        EXPECT_EQ(got[i].state, std::get<1>(want[i])) << i;
        EXPECT_EQ(got[i].kind, std::get<2>(want[i])) << i;
        EXPECT_LT(got[i].nx, 0.85f) << "the late frame's 0.9 showed through at " << i;
    }
    EXPECT_FLOAT_EQ(got[0].nx, 0.2f);
    EXPECT_FLOAT_EQ(got[0].ny, 0.3f);
    EXPECT_FLOAT_EQ(got[5].nx, 0.65f);
    EXPECT_NE(got[0].id, got[3].id); // two fingers, two ids
    EXPECT_EQ(got[0].id, got[4].id);
    EXPECT_FLOAT_EQ(got[11].pressure, 0.7f);
    EXPECT_FLOAT_EQ(got[12].pressure, 0.8f);
    EXPECT_LT(got[0].pressure, 0.0f); // TUIO 1.1 cursors carry none
}

/// A TUIO 1.1 cursor bundle serialised by liblo.
std::vector<uint8_t> cursorBundle(int fseq, const std::vector<int>& alive,
                                  const std::vector<std::tuple<int, float, float>>& sets) {
    lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
    lo_message a = lo_message_new();
    lo_message_add_string(a, "alive");
    for (int s : alive)
        lo_message_add_int32(a, s);
    lo_bundle_add_message(b, "/tuio/2Dcur", a);
    for (auto [s, x, y] : sets) {
        lo_message m = lo_message_new();
        lo_message_add_string(m, "set");
        lo_message_add_int32(m, s);
        lo_message_add_float(m, x), lo_message_add_float(m, y);
        lo_message_add_float(m, 0), lo_message_add_float(m, 0), lo_message_add_float(m, 0);
        lo_bundle_add_message(b, "/tuio/2Dcur", m);
    }
    lo_message f = lo_message_new();
    lo_message_add_string(f, "fseq");
    lo_message_add_int32(f, fseq);
    lo_bundle_add_message(b, "/tuio/2Dcur", f);
    size_t size = 0;
    void* bytes = lo_bundle_serialise(b, nullptr, &size);
    std::vector<uint8_t> out(static_cast<uint8_t*>(bytes), static_cast<uint8_t*>(bytes) + size);
    free(bytes);
    lo_bundle_free_recursive(b);
    return out;
}

TEST(Tuio, LateFramesAreDroppedAndARestartedTrackerIsTaken) {
    TuioReceiver r(0);
    std::vector<TouchFrame> frames;
    const auto collect = [&](const TouchFrame& f) { frames.push_back(f); };
    r.dispatch(cursorBundle(500, {1}, {{1, 0.1f, 0.1f}}), collect);
    r.dispatch(cursorBundle(499, {1}, {{1, 0.9f, 0.9f}}), collect); // late: dropped
    r.dispatch(cursorBundle(501, {1}, {{1, 0.2f, 0.2f}}), collect);
    r.dispatch(cursorBundle(3, {1}, {{1, 0.3f, 0.3f}}),
               collect); // back by more than 100: a restarted tracker
    r.dispatch(cursorBundle(-1, {1}, {{1, 0.4f, 0.4f}}),
               collect); // -1: a sender that does not count
    r.dispatch(cursorBundle(4, {}, {}), collect);
    const auto got = flatten(frames);
    ASSERT_EQ(got.size(), 5u);
    EXPECT_EQ(got[0].state, "down");
    EXPECT_FLOAT_EQ(got[1].nx, 0.2f);
    EXPECT_FLOAT_EQ(got[2].nx, 0.3f);
    EXPECT_FLOAT_EQ(got[3].nx, 0.4f);
    EXPECT_EQ(got[4].state, "up");
    EXPECT_EQ(r.stats().lateFrames, 1u);
}

TEST(Tuio, MalformedPacketsLoseNothing) {
    TuioReceiver r(0);
    std::vector<TouchFrame> frames;
    const auto collect = [&](const TouchFrame& f) { frames.push_back(f); };
    r.dispatch(cursorBundle(1, {7}, {{7, 0.5f, 0.5f}}), collect);
    std::vector<uint8_t> cut = cursorBundle(2, {7}, {{7, 0.6f, 0.6f}});
    cut.resize(cut.size() / 2);
    r.dispatch(cut, collect);                                      // cut short
    r.dispatch(std::vector<uint8_t>{'#', 'b', 'u', 'n'}, collect); // nonsense
    // "set" with a string for the session id: dropped and counted, the frame goes on.
    lo_bundle b = lo_bundle_new(LO_TT_IMMEDIATE);
    lo_message m = lo_message_new();
    lo_message_add_string(m, "set"), lo_message_add_string(m, "seven");
    lo_bundle_add_message(b, "/tuio/2Dcur", m);
    size_t size = 0;
    void* bytes = lo_bundle_serialise(b, nullptr, &size);
    r.dispatch(std::span(static_cast<const uint8_t*>(bytes), size), collect);
    free(bytes);
    lo_bundle_free_recursive(b);
    EXPECT_GE(r.stats().malformed, 1u);
    r.dispatch(cursorBundle(3, {7}, {{7, 0.7f, 0.7f}}), collect);
    const auto got = flatten(frames);
    ASSERT_GE(got.size(), 2u);
    EXPECT_EQ(got.front().state, "down");
    EXPECT_EQ(got.back().state, "move");
    EXPECT_FLOAT_EQ(got.back().nx, 0.7f);
    EXPECT_EQ(got.front().id, got.back().id); // the contact survived the bad packets
}

} // namespace
