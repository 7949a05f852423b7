// Walls on separate network stacks: npr-wall --netns puts the master and every node in a
// Linux network namespace of its own, joined by a bridge, so each node receives over its own
// TCP connection exactly what the master's PUB socket filters for it. These tests play the
// figure1 session on sixteen tiles and measure what leaves the master, and cut and cap links
// (`ip link set down`, `tc tbf`) while a wall paints. They run as root (CI does too).
#include "wall/wall_harness.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace npr {
namespace {

using namespace std::chrono_literals;
using test::Process;

const std::filesystem::path kSource = NPR_SOURCE_DIR;

/// A config of the repository with this test's ports and paths that work from `dir`.
std::filesystem::path copyConfig(const std::filesystem::path& from,
                                 const std::filesystem::path& dir,
                                 const nlohmann::json& wallPatch = nlohmann::json::object()) {
    nlohmann::json c;
    std::ifstream(from) >> c;
    const auto ports = test::freePorts();
    c["wall"]["master"]["publishPort"] = ports.first;
    c["wall"]["master"]["controlPort"] = ports.second;
    c["wall"]["operator"] = {{"listen", "127.0.0.1:0"},
                             {"tokenFile", (dir / "operator.token").string()}};
    c["wall"].merge_patch(wallPatch);
    c["sourceImage"] = (from.parent_path() / c["sourceImage"].get<std::string>()).string();
    c["documentDir"] = (dir / "document").string();
    const auto file = dir / from.filename();
    std::ofstream(file) << c.dump(2);
    return file;
}

/// Runs a command (ip, tc) and says whether it succeeded.
bool run(const std::vector<std::string>& args) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (const auto& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/// A link of an npr-wall --netns run, at the bridge: `v-<role>` in `npr-<pid>-net`.
bool setLink(pid_t wall, const std::string& role, bool up) {
    return run({"ip", "-n", "npr-" + std::to_string(wall) + "-net", "link", "set", "v-" + role,
                up ? "up" : "down"});
}
bool capLink(pid_t wall, const std::string& role, const std::string& rate) {
    const std::string ns = "npr-" + std::to_string(wall) + "-net", dev = "v-" + role;
    if (rate.empty())
        return run({"ip", "netns", "exec", ns, "tc", "qdisc", "del", "dev", dev, "root"});
    return run({"ip", "netns", "exec", ns, "tc", "qdisc", "replace", "dev", dev, "root", "tbf",
                "rate", rate, "burst", "15000", "latency", "200ms"});
}

/// Namespaces left by a run: none may be.
int namespacesOf(pid_t wall) {
    int n = 0;
    const std::string prefix = "npr-" + std::to_string(wall) + "-";
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/run/netns", ec))
        n += e.path().filename().string().rfind(prefix, 0) == 0;
    return n;
}

nlohmann::json readJson(const std::filesystem::path& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in, nullptr, false);
}

struct WallRun {
    std::filesystem::path out;
    nlohmann::json stats;
    int code = 0;
};

WallRun playWall(const std::filesystem::path& config, const std::filesystem::path& dir,
                 const std::string& name) {
    WallRun r;
    r.out = dir / name;
    Process wall({test::wallBinary(), "--config", config.string(), "--session",
                  (kSource / "configs/sessions/figure1.json").string(), "--headless", "--netns",
                  "--trace", "--out", r.out.string(), "--start-delay", "60"},
                 dir / (name + ".log"));
    r.code = wall.wait(900s);
    EXPECT_EQ(r.code, 0) << wall.log();
    EXPECT_EQ(namespacesOf(wall.pid()), 0) << "a namespace of the run was left behind";
    r.stats = readJson(r.out / "master-stats.json");
    return r;
}

// The goal of the scale-out: sixteen tiles in sixteen namespaces play figure1, every tile has
// every frame with the master's hash of what it holds, and the master sends about what
// perfect filtering would, not sixteen copies.
TEST(NetnsWall, SixteenTilesPlayFigure1AndTheMasterSendsEachOnlyItsPart) {
    const auto dir = test::testDir("netns_4x4");
    const WallRun four = playWall(copyConfig(kSource / "configs/wall-4x4.json", dir), dir, "4x4");
    const auto one = copyConfig(kSource / "configs/wall-4x4.json", dir,
                                {{"tiles",
                                  {{{"id", 0},
                                    {"rect", {0, 0, 2800, 2100}},
                                    {"output", {{"width", 200}, {"height", 150}}}}}}});
    std::filesystem::rename(one, dir / "wall-1x1.json");
    const WallRun single = playWall(dir / "wall-1x1.json", dir, "1x1");
    ASSERT_TRUE(four.stats.is_object() && single.stats.is_object());

    // Every tile: every frame, with the master's hash of its regions.
    const auto masterLog = four.out / "master.hash";
    const uint64_t last = test::readHashLog(masterLog).rbegin()->first;
    uint64_t worstSpread = 0;
    std::map<uint64_t, std::vector<uint64_t>> shown; // frame -> present times
    for (int t = 0; t < 16; ++t) {
        const auto expected = test::readHashLog(masterLog, std::to_string(t));
        const auto log = test::readPresentLog(four.out / ("present-" + std::to_string(t) + ".log"));
        ASSERT_FALSE(log.empty()) << "tile " << t;
        EXPECT_EQ(log.back().frame, last) << "tile " << t;
        for (size_t i = 0; i < log.size(); ++i) {
            EXPECT_EQ(log[i].frame, log.front().frame + i) << "tile " << t << ": a frame missing";
            ASSERT_TRUE(expected.count(log[i].frame)) << "tile " << t;
            EXPECT_EQ(log[i].hash, expected.at(log[i].frame))
                << "tile " << t << " frame " << log[i].frame;
            if (log[i].micros)
                shown[log[i].frame].push_back(log[i].micros);
        }
    }
    size_t together = 0;
    for (const auto& [frame, times] : shown)
        if (times.size() > 1) {
            const auto [lo, hi] = std::minmax_element(times.begin(), times.end());
            worstSpread = std::max(worstSpread, *hi - *lo), ++together;
        }
    std::printf("swap skew: worst present spread %.1f ms over %zu frames shown by two tiles or "
                "more\n",
                double(worstSpread) / 1000.0, together);

    // Bytes, counted where they are sent, and received.
    const double egress = four.stats["egressBytes"].get<double>();
    const double singleEgress = single.stats["egressBytes"].get<double>();
    const double ratio = four.stats["idealEgressRatio"].get<double>();
    const double floor = ratio * four.stats["streamBytes"].get<double>();
    double maxNode = 0;
    for (const auto& n : four.stats["nodes"]) {
        maxNode = std::max(maxNode, n["bytesSent"].get<double>());
        EXPECT_EQ(n["bytesSent"], n["stats"]["bytesReceived"]) << n.dump();
    }
    std::printf("egress: 16 tiles %.0f B, one tile %.0f B (%.2fx); floor %.0f B (ideal ratio "
                "%.3f): %.2fx the floor; the busiest node %.0f B (%.2f of one tile's)\n",
                egress, singleEgress, egress / singleEgress, floor, ratio, egress / floor, maxNode,
                maxNode / singleEgress);
    EXPECT_LE(egress, 3.0 * singleEgress);
    EXPECT_LE(egress, 1.4 * floor);
    EXPECT_LE(maxNode, 0.25 * singleEgress);
    EXPECT_EQ(four.stats["barrierTimeouts"].get<int>(), 0);
}

/// A small wall in namespaces, painting for `frames` frames at 20 Hz.
struct NetnsWallRun {
    std::filesystem::path dir, out;
    std::unique_ptr<Process> wall;

    NetnsWallRun(const std::string& name, uint64_t frames,
                 const nlohmann::json& patch = nlohmann::json::object(),
                 const std::filesystem::path& session = test::sessionFile())
        : dir(test::testDir(name)), out(dir / "out") {
        const auto config = test::writeWallConfig(dir, test::freePorts(), patch);
        wall = std::make_unique<Process>(
            std::vector<std::string>{test::wallBinary(), "--config", config.string(), "--session",
                                     session.string(), "--headless", "--netns", "--trace",
                                     "--frames", std::to_string(frames), "--out", out.string()},
            dir / "wall.log");
    }
    /// Waits until the master has made `frames` frames.
    bool reached(uint64_t frames) {
        return test::eventually(
            [&] { return test::readHashLog(out / "master.hash").size() > frames; }, 120s);
    }
    nlohmann::json finish() {
        EXPECT_EQ(wall->wait(300s), 0) << wall->log();
        EXPECT_EQ(namespacesOf(wall->pid()), 0);
        return readJson(out / "master-stats.json");
    }
    /// The frames of tile `t` from `after` on equal the master's, to the end.
    void expectTileFollows(const std::string& t, uint64_t after) {
        const auto expected = test::readHashLog(out / "master.hash", t);
        const auto log = test::readPresentLog(out / ("present-" + t + ".log"));
        size_t checked = 0;
        for (const auto& p : log)
            if (p.frame > after) {
                ASSERT_TRUE(expected.count(p.frame)) << "tile " << t;
                EXPECT_EQ(p.hash, expected.at(p.frame)) << "tile " << t << " frame " << p.frame;
                ++checked;
            }
        EXPECT_GT(checked, 20u) << "tile " << t << " did not come back";
        ASSERT_FALSE(log.empty());
        EXPECT_EQ(log.back().frame, expected.rbegin()->first) << "tile " << t;
    }
};

// One node's link cut for three seconds: dropped, then back by itself with a snapshot of its
// regions; the others never wait longer than the barrier timeout.
TEST(NetnsWall, ANodeWhoseLinkIsCutRejoinsByItself) {
    NetnsWallRun run("netns_cut_node", 260);
    ASSERT_TRUE(run.reached(40)) << run.wall->log();
    const uint64_t cutAt = test::readHashLog(run.out / "master.hash").rbegin()->first;
    ASSERT_TRUE(setLink(run.wall->pid(), "2", false));
    std::this_thread::sleep_for(3s);
    ASSERT_TRUE(setLink(run.wall->pid(), "2", true));
    const nlohmann::json stats = run.finish();
    const std::string log = run.wall->log();
    EXPECT_NE(log.find("tile 2 silent"), std::string::npos) << log;
    EXPECT_NE(log.find("tile 2 is back"), std::string::npos) << log;
    run.expectTileFollows("2", cutAt + 60); // some seconds after the cut was restored
    for (const char* t : {"0", "1", "3"})
        run.expectTileFollows(t, 0);
    ASSERT_TRUE(stats.is_object());
    EXPECT_LT(stats["barrierWaitMs"]["max"].get<double>(), 400 + 150.0);
}

// The master's link cut for three seconds: the nodes keep their last frame, find the master
// again by themselves, and the canvas went on intact.
TEST(NetnsWall, TheMastersLinkCutAndRestoredLosesNothing) {
    NetnsWallRun run("netns_cut_master", 260);
    ASSERT_TRUE(run.reached(40)) << run.wall->log();
    ASSERT_TRUE(setLink(run.wall->pid(), "m", false));
    std::this_thread::sleep_for(3s);
    ASSERT_TRUE(setLink(run.wall->pid(), "m", true));
    const nlohmann::json stats = run.finish();
    for (const char* t : {"0", "1", "2", "3"})
        run.expectTileFollows(t, 200);
    ASSERT_TRUE(stats.is_object());
    EXPECT_EQ(stats["frames"].get<int>(), 260);
}

// One node's link capped at 1 Mbit while the wall paints: it falls behind (degraded), the
// wall keeps its rate, and it catches up once the cap is lifted.
TEST(NetnsWall, ACappedNodeDegradesAndCatchesUpWhenTheCapIsLifted) {
    NetnsWallRun run("netns_cap_node", 330, {{"barrierTimeoutMs", 150}, {"rate", 30}},
                     kSource / "tests/data/heavy_session.json");
    ASSERT_TRUE(run.reached(50)) << run.wall->log(); // the motion tool is sweeping
    ASSERT_TRUE(capLink(run.wall->pid(), "1", "1mbit"));
    std::this_thread::sleep_for(5s);
    ASSERT_TRUE(capLink(run.wall->pid(), "1", ""));
    const nlohmann::json stats = run.finish();
    const std::string log = run.wall->log();
    EXPECT_TRUE(log.find("tile 1 missed the wall's rate") != std::string::npos ||
                log.find("tile 1 missed the barrier") != std::string::npos)
        << "it never fell behind";
    run.expectTileFollows("1", 310);
    for (const char* t : {"0", "2", "3"})
        run.expectTileFollows(t, 0);
    ASSERT_TRUE(stats.is_object());
    // The wall kept its rate: no frame waited longer than the barrier timeout, and the frames
    // took about their period (330 at 30 Hz: 11 s) rather than the capped node's pace.
    EXPECT_LT(stats["barrierWaitMs"]["max"].get<double>(), 150 + 150.0);
    EXPECT_LT(stats["barrierWaitMs"]["mean"].get<double>(), 1000.0 / 30);
}

} // namespace
} // namespace npr
