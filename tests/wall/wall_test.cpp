// The wall, end to end: npr-master, npr-render-node and npr-wall as real processes on
// loopback, headless. Frames are compared by the state hash each node logs for every frame it
// presents (equal to the master's hash of that frame) and, for the seams, by pixels.
#include "protocol/message.h"
#include "wall/wall_harness.h"

#include <gtest/gtest.h>
#include <zmq.hpp>

#include <algorithm>
#include <climits>
#include <csignal>
#include <fstream>
#include <random>
#include <set>

namespace npr {
namespace {

using namespace std::chrono_literals;
using test::Process;

struct Wall {
    std::filesystem::path dir, config;
    std::unique_ptr<Process> master;
    std::vector<std::unique_ptr<Process>> nodes;

    Wall(const std::string& name, const nlohmann::json& extra = nlohmann::json::object())
        : dir(test::testDir(name)), config(test::writeWallConfig(dir, test::freePorts(), extra)) {}

    void startMaster(uint64_t frames, std::vector<std::string> more = {}) {
        std::vector<std::string> args{test::masterBinary(),
                                      "--config",
                                      config.string(),
                                      "--session",
                                      test::sessionFile().string(),
                                      "--frames",
                                      std::to_string(frames),
                                      "--hash-log",
                                      (dir / "master.hash").string(),
                                      "--stats-json",
                                      (dir / "master-stats.json").string()};
        args.insert(args.end(), more.begin(), more.end());
        master = std::make_unique<Process>(args, dir / "master.log");
    }
    /// `env`: NAME=value entries for the node, e.g. its test hooks (render_node/test_hooks.h).
    Process& startNode(const std::string& tile, std::vector<std::string> more = {},
                       std::vector<std::string> env = {}) {
        std::vector<std::string> args{
            test::nodeBinary(), "--config",      config.string(),          "--tile", tile,
            "--headless",       "--present-log", presentLog(tile).string()};
        args.insert(args.end(), more.begin(), more.end());
        nodes.push_back(std::make_unique<Process>(args, dir / ("node-" + tile + ".log"), env));
        return *nodes.back();
    }
    std::filesystem::path presentLog(const std::string& tile) const {
        return dir / ("present-" + tile + ".log");
    }
    /// The master's hash of each frame: of the whole state, or of what a tile holds.
    std::map<uint64_t, uint64_t> masterHashes(const std::string& tile = "") const {
        return test::readHashLog(dir / "master.hash", tile);
    }
    int waitMaster(std::chrono::milliseconds timeout = 120s) { return master->wait(timeout); }
};

/// Every presented frame's state equals the master's state of that frame.
void expectFramesMatchMaster(const std::vector<test::Presented>& presented,
                             const std::map<uint64_t, uint64_t>& master, const std::string& who) {
    ASSERT_FALSE(presented.empty()) << who << " presented nothing";
    size_t checked = 0;
    for (const auto& p : presented) {
        auto it = master.find(p.frame);
        ASSERT_NE(it, master.end())
            << who << " presented frame " << p.frame << " the master never made";
        EXPECT_EQ(p.hash, it->second) << who << " frame " << p.frame;
        ++checked;
    }
    EXPECT_GT(checked, 0u);
}

// 1. The four tiles of a frame equal a single full-canvas render of the same frame, the
// palette lying across all four seams included.
TEST(Wall, TilesEqualTheWholeCanvasRenderBitExact) {
    const auto dir = test::testDir("tiles_exact");
    // Small regions: each tile holds only the primitives near it, and must still draw its
    // rectangle exactly as the whole canvas does.
    const auto config =
        test::writeWallConfig(dir, test::freePorts(), {{"regions", {{"margin", 48}}}});
    // The wall session with a palette at the canvas's centre, half size, turned 20 degrees.
    const auto session =
        std::filesystem::path(NPR_SOURCE_DIR) / "tests/data/wall_palette_session.json";
    Process wall({test::wallBinary(), "--config", config.string(), "--session", session.string(),
                  "--headless", "--out", (dir / "out").string(), "--reference"},
                 dir / "wall.log");
    ASSERT_EQ(wall.wait(180s), 0) << wall.log();
    std::ifstream statsFile(dir / "out/master-stats.json");
    const nlohmann::json stats = nlohmann::json::parse(statsFile, nullptr, false);
    ASSERT_TRUE(stats.is_object() && stats.contains("nodes")) << wall.log();
    size_t whole = 0, most = 0;
    for (const auto& n : stats["nodes"]) {
        const size_t held = n["stats"].value("primitivesHeld", size_t(0));
        (n["tile"] == 1023 ? whole : most) = std::max(n["tile"] == 1023 ? whole : most, held);
    }
    EXPECT_GT(whole, 0u);
    EXPECT_LT(most, whole) << "a tile held the whole canvas";
    const Image reference = readImage(dir / "out/reference.png");
    ASSERT_EQ(reference.width, 640);
    uint64_t referenceFrame = 0;
    {
        std::ifstream in(dir / "out/reference.json");
        referenceFrame = nlohmann::json::parse(in)["frame"].get<uint64_t>();
    }
    struct Rect {
        int x, y, w, h;
    };
    const Rect tiles[] = {
        {0, 0, 336, 252}, {304, 0, 336, 252}, {0, 228, 336, 252}, {304, 228, 336, 252}};
    size_t compared = 0;
    for (int t = 0; t < 4; ++t) {
        std::ifstream in(dir / ("out/tile-" + std::to_string(t) + ".json"));
        EXPECT_EQ(nlohmann::json::parse(in)["frame"].get<uint64_t>(), referenceFrame)
            << "tile " << t;
        const Image tile = readImage(dir / ("out/tile-" + std::to_string(t) + ".png"));
        ASSERT_EQ(tile.width, tiles[t].w);
        ASSERT_EQ(tile.height, tiles[t].h);
        size_t differ = 0;
        for (int y = 0; y < tile.height; ++y)
            for (int x = 0; x < tile.width; ++x) {
                const int cx = tiles[t].x + x, cy = tiles[t].y + y;
                const bool overlap = (cx >= 304 && cx < 336) || (cy >= 228 && cy < 252);
                if (overlap)
                    continue; // blending is the calibration's business
                for (int c = 0; c < tile.channels; ++c)
                    differ +=
                        tile.row(y)[size_t(x) * size_t(tile.channels) + size_t(c)] !=
                        reference.row(cy)[size_t(cx) * size_t(reference.channels) + size_t(c)];
                ++compared;
            }
        EXPECT_EQ(differ, 0u) << "tile " << t << " differs from the whole-canvas render";
    }
    EXPECT_GT(compared, 250000u);
    // The palette is on the wall: its rim (palette (0, 212), turned 20 degrees, half size) is
    // drawn over the painting in the rim's brown.
    const float* rim = reference.row(340) + size_t(284) * size_t(reference.channels);
    EXPECT_NEAR(rim[0], 0.52f, 0.02f);
    EXPECT_NEAR(rim[1], 0.38f, 0.02f);
    EXPECT_NEAR(rim[2], 0.25f, 0.02f);
    // And wall.png, the tiles composited, is the whole canvas.
    const Image composite = readImage(dir / "out/wall.png");
    const ImageDifference d = compareImages(composite, reference, 0.0f);
    EXPECT_FALSE(d.sizeMismatch);
    EXPECT_EQ(d.maxError, 0.0);
}

// 2. Every tile presents the same frame numbers: zero skew over at least 300 frames.
TEST(Wall, EveryTilePresentsTheSameFramesOver300Frames) {
    Wall wall("zero_skew", {{"rate", 30}, {"barrierTimeoutMs", 5000}});
    wall.startMaster(320, {"--start-delay", "30"});
    for (const char* t : {"0", "1", "2", "3"})
        wall.startNode(t);
    ASSERT_EQ(wall.waitMaster(), 0) << wall.master->log();
    for (auto& n : wall.nodes)
        n->wait(10s);
    ASSERT_EQ(wall.masterHashes().size(), 321u); // the starting state, then every frame
    std::vector<std::vector<test::Presented>> logs;
    for (const char* t : {"0", "1", "2", "3"})
        logs.push_back(test::readPresentLog(wall.presentLog(t)));
    for (size_t t = 0; t < logs.size(); ++t) {
        ASSERT_EQ(logs[t].size(), 320u)
            << "tile " << t << " logged " << logs[t].size() << " frames";
        for (size_t i = 0; i < 320; ++i)
            EXPECT_EQ(logs[t][i].frame, logs[0][i].frame) << "tile " << t << " frame " << i;
        expectFramesMatchMaster(logs[t], wall.masterHashes(std::to_string(t)),
                                "tile " + std::to_string(t));
    }
    // How far apart the tiles that a frame changed showed it (the same machine's clock):
    // reported, and bounded loosely (a frame is 33 ms).
    uint64_t worst = 0;
    size_t together = 0;
    for (size_t i = 0; i < 320; ++i) {
        uint64_t lo = UINT64_MAX, hi = 0;
        int showing = 0;
        for (const auto& log : logs)
            if (log[i].micros)
                lo = std::min(lo, log[i].micros), hi = std::max(hi, log[i].micros), ++showing;
        if (showing >= 2)
            worst = std::max(worst, hi - lo), ++together;
    }
    EXPECT_GT(together, 40u) << "frames that changed two tiles or more";
    std::printf("worst present spread across tiles: %.1f ms\n", double(worst) / 1000.0);
    EXPECT_LT(worst, 1000000u);
    // wall.swapSync "auto" (the default) on headless nodes: the software barrier, reported
    // in every node's stats and said in its log.
    std::ifstream statsFile(wall.dir / "master-stats.json");
    const nlohmann::json stats = nlohmann::json::parse(statsFile, nullptr, false);
    ASSERT_TRUE(stats.is_object() && stats.contains("nodes")) << stats.dump();
    ASSERT_EQ(stats["nodes"].size(), 4u);
    for (const auto& n : stats["nodes"])
        EXPECT_EQ(n["stats"].value("swapSync", ""), "software") << n.dump();
    for (auto& n : wall.nodes)
        EXPECT_NE(n->log().find("swap sync: software"), std::string::npos) << n->log();
}

// wall.swapSync "hardware" where there is no swap group (headless here; Mesa has none in a
// window either) stops the node at start with the reason.
TEST(Wall, HardwareSwapSyncWithoutASwapGroupIsAClearErrorAtStart) {
    Wall wall("hardware_swap", {{"swapSync", "hardware"}});
    Process& node = wall.startNode("0");
    EXPECT_EQ(node.wait(60s), 1) << node.log();
    EXPECT_NE(
        node.log().find("wall.swapSync is \"hardware\" but tile 0 has no hardware swap group"),
        std::string::npos)
        << node.log();
    EXPECT_NE(node.log().find("headless"), std::string::npos) << node.log();
}

// 3. kill -9 a render node mid-session: npr-wall restarts it and within a second of coming
// back its frames equal the master's again; the others never wait longer than the barrier.
TEST(Wall, AKilledNodeIsRestartedAndTheOthersGoOn) {
    const auto dir = test::testDir("kill_node");
    const int barrierMs = 300;
    const auto config = test::writeWallConfig(
        dir, test::freePorts(), {{"barrierTimeoutMs", barrierMs}, {"heartbeatTimeoutMs", 1000}});
    Process wall({test::wallBinary(), "--config", config.string(), "--session",
                  test::sessionFile().string(), "--headless", "--frames", "260", "--out",
                  (dir / "out").string(), "--trace"},
                 dir / "wall.log");
    const auto present1 = dir / "out/present-1.log";
    ASSERT_TRUE(test::eventually([&] { return test::readPresentLog(present1).size() > 40; }, 60s))
        << wall.log();
    // The node process of tile 1: a child of npr-wall whose command line names tile 1.
    pid_t victim = -1;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
        std::ifstream in(entry.path() / "cmdline");
        std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (cmd.find("npr-render-node") != std::string::npos &&
            cmd.find(config.string()) != std::string::npos &&
            cmd.find(std::string("--tile") + '\0' + "1" + '\0') != std::string::npos)
            victim = pid_t(std::stoi(entry.path().filename().string()));
    }
    ASSERT_GT(victim, 0);
    const uint64_t killedAt = test::nowMicros();
    ASSERT_EQ(::kill(victim, SIGKILL), 0);
    ASSERT_EQ(wall.wait(180s), 0) << wall.log();
    EXPECT_NE(wall.log().find("tile 1 died"), std::string::npos);
    const auto log1 = test::readPresentLog(present1);
    expectFramesMatchMaster(log1, test::readHashLog(dir / "out/master.hash", "1"), "tile 1");
    // Back within a second of its restart: the first present after the kill.
    auto back = std::find_if(log1.begin(), log1.end(),
                             [&](const test::Presented& p) { return p.micros > killedAt; });
    ASSERT_NE(back, log1.end()) << "tile 1 never came back";
    const double downMs = double(back->micros - killedAt) / 1000.0;
    std::printf("tile 1 showed the wall's frame again %.0f ms after kill -9 (restart included)\n",
                downMs);
    // Process start, EGL and the shaders take most of it (under 1 s in a release build, about
    // 3 s under the sanitizers); the first frame it shows is already the wall's.
    EXPECT_LT(downMs, 6000.0);
    for (const char* t : {"0", "2", "3"}) {
        const auto all = test::readPresentLog(dir / (std::string("out/present-") + t + ".log"));
        expectFramesMatchMaster(all, test::readHashLog(dir / "out/master.hash", t),
                                std::string("tile ") + t);
        // It went on through the outage: frames presented while tile 1 was away.
        const auto log = test::presentedOnly(all);
        EXPECT_TRUE(std::any_of(log.begin(), log.end(),
                                [&](const test::Presented& p) {
                                    return p.micros > killedAt && p.micros < back->micros;
                                }) ||
                    back->micros - killedAt < 500000)
            << "tile " << t << " stood still while tile 1 was away";
    }
    // No frame waited at the barrier longer than its timeout (and a scheduling slice).
    std::ifstream statsFile(dir / "out/master-stats.json");
    const nlohmann::json stats = nlohmann::json::parse(statsFile, nullptr, false);
    ASSERT_TRUE(stats.is_object()) << wall.log();
    const double waited = stats["barrierWaitMs"]["max"].get<double>();
    std::printf("longest barrier wait %.0f ms (timeout %d ms)\n", waited, barrierMs);
    EXPECT_LT(waited, barrierMs + 150.0);
}

// 4. A node started five seconds late converges to the same frames.
TEST(Wall, ANodeStartedFiveSecondsLateConverges) {
    Wall wall("late_node");
    wall.startMaster(220, {"--start-delay", "2"}); // goes on with three tiles
    for (const char* t : {"0", "1", "2"})
        wall.startNode(t);
    // Five seconds, and well into the session however slowly this machine runs it.
    std::this_thread::sleep_for(5s);
    ASSERT_TRUE(test::eventually([&] { return wall.masterHashes().size() > 40; }, 60s))
        << wall.master->log();
    wall.startNode("3");
    ASSERT_EQ(wall.waitMaster(), 0) << wall.master->log();
    for (auto& n : wall.nodes)
        n->wait(10s);
    const auto late = test::readPresentLog(wall.presentLog("3"));
    ASSERT_GT(late.size(), 30u) << wall.nodes.back()->log();
    EXPECT_GT(late.front().frame, 20u); // it really was late
    expectFramesMatchMaster(late, wall.masterHashes("3"), "the late tile");
    // From its first frame on it kept up: the same frames as an early tile.
    const auto early = test::readPresentLog(wall.presentLog("0"));
    std::set<uint64_t> earlyFrames;
    for (const auto& p : early)
        earlyFrames.insert(p.frame);
    for (const auto& p : late)
        EXPECT_TRUE(earlyFrames.count(p.frame)) << p.frame;
    EXPECT_EQ(late.back().frame, early.back().frame);
}

// 5. A dropped delta makes the node resynchronise from a snapshot.
TEST(Wall, ADroppedDeltaIsRepairedByASnapshot) {
    Wall wall("dropped_delta");
    wall.startMaster(120, {"--start-delay", "20"});
    for (const char* t : {"0", "1", "2"})
        wall.startNode(t);
    Process& lossy = wall.startNode("3", {}, {"NPR_NODE_TEST_HOOKS=drop-delta=30"});
    ASSERT_EQ(wall.waitMaster(), 0) << wall.master->log();
    lossy.wait(10s);
    EXPECT_NE(lossy.log().find("dropping the delta of frame 30"), std::string::npos) << lossy.log();
    EXPECT_NE(lossy.log().find("resynchronising from a snapshot"), std::string::npos)
        << lossy.log();
    EXPECT_NE(lossy.log().find("1 resynchronisations"), std::string::npos) << lossy.log();
    const auto log = test::readPresentLog(wall.presentLog("3"));
    expectFramesMatchMaster(log, wall.masterHashes("3"), "the lossy tile");
    EXPECT_GT(log.back().frame, 100u);
}

// 6. A node with a wrong CURVE key is refused; one with the right key is served.
TEST(Wall, ANodeWithAWrongKeyIsRefused) {
    const auto dir = test::testDir("curve");
    Process keysA({test::masterBinary(), "--gen-keys", (dir / "a").string()}, dir / "keys-a.log");
    Process keysB({test::masterBinary(), "--gen-keys", (dir / "b").string()}, dir / "keys-b.log");
    ASSERT_EQ(keysA.wait(30s), 0) << keysA.log();
    ASSERT_EQ(keysB.wait(30s), 0) << keysB.log();
    const auto ports = test::freePorts();
    const auto good = test::writeWallConfig(
        dir, ports, {{"security", {{"masterKeys", "a/master.keys"}, {"nodeKeys", "a/node.keys"}}}});
    std::filesystem::create_directories(dir / "bad");
    const auto bad = test::writeWallConfig(
        dir / "bad", ports,
        {{"security", {{"masterKeys", "../a/master.keys"}, {"nodeKeys", "../b/node.keys"}}}});
    // A node that knows the master's public key but whose own key the master does not list.
    std::filesystem::create_directories(dir / "c/stranger");
    {
        auto a = nlohmann::json::parse(std::ifstream(dir / "a/node.keys")),
             b = nlohmann::json::parse(std::ifstream(dir / "b/node.keys"));
        b["masterPublicKey"] = a["masterPublicKey"];
        std::ofstream(dir / "c/node.keys") << b.dump(2);
    }
    const auto stranger = test::writeWallConfig(
        dir / "c/stranger", ports,
        {{"security", {{"masterKeys", "../../a/master.keys"}, {"nodeKeys", "../node.keys"}}}});
    Process master({test::masterBinary(), "--config", good.string(), "--session",
                    test::sessionFile().string(), "--frames", "60", "--start-delay", "3"},
                   dir / "master.log");
    Process right({test::nodeBinary(), "--config", good.string(), "--tile", "0", "--headless",
                   "--present-log", (dir / "right.log").string()},
                  dir / "node-right.log");
    Process wrong({test::nodeBinary(), "--config", bad.string(), "--tile", "1", "--headless",
                   "--present-log", (dir / "wrong.log").string()},
                  dir / "node-wrong.log");
    Process unlisted({test::nodeBinary(), "--config", stranger.string(), "--tile", "2",
                      "--headless", "--present-log", (dir / "unlisted.log").string()},
                     dir / "node-unlisted.log");
    ASSERT_EQ(master.wait(120s), 0) << master.log();
    right.wait(10s);
    for (Process* p : {&wrong, &unlisted}) {
        p->kill(SIGTERM);
        EXPECT_EQ(p->wait(10s), 0) << p->log();
    }
    EXPECT_TRUE(test::readPresentLog(dir / "unlisted.log").empty()) << unlisted.log();
    EXPECT_NE(master.log().find("is not in the master's key file"), std::string::npos)
        << master.log();
    EXPECT_GT(test::readPresentLog(dir / "right.log").size(), 30u) << right.log();
    EXPECT_TRUE(test::readPresentLog(dir / "wrong.log").empty()) << wrong.log();
    EXPECT_NE(wrong.log().find("presented 0 frames"), std::string::npos) << wrong.log();
    EXPECT_NE(master.log().find("refused"), std::string::npos) << master.log();
}

// 7. Malformed and random messages sent to the master's and a node's sockets crash nothing.
TEST(Wall, MalformedAndRandomMessagesCrashNothing) {
    // The real master, fed garbage on its control socket while a node renders.
    Wall wall("malformed");
    wall.startMaster(100, {"--start-delay", "10"});
    Process& node = wall.startNode("0");
    ASSERT_TRUE(test::eventually(
        [&] { return test::readPresentLog(wall.presentLog("0")).size() > 5; }, 60s))
        << node.log();
    const auto config = nlohmann::json::parse(std::ifstream(wall.config));
    const int publishPort = config["wall"]["master"]["publishPort"],
              controlPort = config["wall"]["master"]["controlPort"];
    zmq::context_t context;
    std::mt19937 rng(1);
    {
        zmq::socket_t dealer(context, zmq::socket_type::dealer);
        dealer.connect("tcp://127.0.0.1:" + std::to_string(controlPort));
        for (int i = 0; i < 300; ++i) {
            std::vector<uint8_t> bytes(rng() % 64);
            for (auto& b : bytes)
                b = uint8_t(rng());
            if (i % 3 == 1 && bytes.size() >= kWireHeaderSize) { // well framed, nonsense inside
                bytes = frameMessage(MessageType(1 + rng() % 9),
                                     std::span(bytes).subspan(kWireHeaderSize));
            }
            dealer.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
        }
        std::this_thread::sleep_for(500ms);
    }
    ASSERT_EQ(wall.waitMaster(), 0) << wall.master->log();
    EXPECT_TRUE(wall.master->log().find("dropped a control message") != std::string::npos);
    node.wait(10s);
    EXPECT_GT(test::readPresentLog(wall.presentLog("0")).back().frame, 90u) << node.log();

    // A node fed garbage by a fake master on the same ports: it must not crash, and it keeps
    // asking for a snapshot.
    zmq::socket_t pub(context, zmq::socket_type::pub), router(context, zmq::socket_type::router);
    pub.bind("tcp://127.0.0.1:" + std::to_string(publishPort));
    router.bind("tcp://127.0.0.1:" + std::to_string(controlPort));
    Process victim(
        {test::nodeBinary(), "--config", wall.config.string(), "--tile", "1", "--headless"},
        wall.dir / "victim.log");
    int requests = 0;
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < until) {
        std::vector<uint8_t> bytes(rng() % 200);
        for (auto& b : bytes)
            b = uint8_t(rng());
        // Any type but bye, which would rightly stop the node.
        const auto typed = frameMessage(MessageType(1 + rng() % 8), bytes);
        pub.send(zmq::buffer(rng() % 2 ? typed : bytes), zmq::send_flags::dontwait);
        zmq::message_t id, body;
        if (router.recv(id, zmq::recv_flags::dontwait)) {
            if (router.recv(body, zmq::recv_flags::dontwait))
                ++requests;
            router.send(id, zmq::send_flags::sndmore);
            router.send(zmq::buffer(rng() % 2 ? typed : bytes), zmq::send_flags::dontwait);
        }
        std::this_thread::sleep_for(2ms);
    }
    EXPECT_TRUE(victim.running()) << victim.log();
    EXPECT_GT(requests, 1);
    victim.kill(SIGTERM);
    EXPECT_EQ(victim.wait(10s), 0) << victim.log();
    EXPECT_NE(victim.log().find("dropped a message"), std::string::npos);
}

// 8. kill -9 the master, then --resume: the same state hash, and the wall picks up.
TEST(Wall, AKilledMasterResumesFromItsJournal) {
    Wall wall("resume", {{"journal", {{"dir", "journal"}, {"checkpointSeconds", 1.0}}},
                         {"heartbeatTimeoutMs", 5000}});
    wall.startMaster(2000, {"--start-delay", "3"});
    Process& a = wall.startNode("0");
    Process& b = wall.startNode("3");
    ASSERT_TRUE(test::eventually([&] { return wall.masterHashes().size() > 90; }, 90s))
        << wall.master->log();
    wall.master->kill(SIGKILL);
    wall.master->wait(10s);
    const auto before = wall.masterHashes();
    uint64_t lastShown = 0; // the last frame a projector showed before the crash
    for (const char* t : {"0", "3"})
        for (const auto& p : test::readPresentLog(wall.presentLog(t)))
            lastShown = std::max(lastShown, p.frame);

    Process resumed({test::masterBinary(), "--config", wall.config.string(), "--resume",
                     (wall.dir / "journal").string(), "--frames", "60", "--hash-log",
                     (wall.dir / "resumed.hash").string(), "--start-delay", "3"},
                    wall.dir / "resumed.log");
    ASSERT_EQ(resumed.wait(120s), 0) << resumed.log();
    const auto after = test::readHashLog(wall.dir / "resumed.hash");
    const auto resumedHashes = [&](const char* tile) {
        return test::readHashLog(wall.dir / "resumed.hash", tile);
    };
    ASSERT_FALSE(after.empty());
    const auto [frame, hash] = *after.begin();
    std::printf("killed after frame %llu was shown; resumed at frame %llu\n",
                (unsigned long long)lastShown, (unsigned long long)frame);
    // Nothing that reached the wall is lost: the step is journaled before it is broadcast.
    EXPECT_GE(frame, lastShown);
    EXPECT_GT(lastShown, 80u);
    ASSERT_TRUE(before.count(frame)) << "resumed at a frame the first master never made";
    EXPECT_EQ(hash, before.at(frame)) << "the resumed canvas differs from the one that was killed";
    // The nodes resynchronised by themselves and show the resumed master's frames.
    for (Process* p : {&a, &b})
        EXPECT_EQ(p->wait(20s), 0) << p->log();
    for (const char* t : {"0", "3"}) {
        const auto log = test::readPresentLog(wall.presentLog(t));
        std::vector<test::Presented> later;
        for (const auto& p : log)
            if (p.frame > frame)
                later.push_back(p);
        ASSERT_GT(later.size(), 30u) << "tile " << t;
        expectFramesMatchMaster(later, resumedHashes(t),
                                std::string("tile ") + t + " after the resume");
    }
}

} // namespace
} // namespace npr
