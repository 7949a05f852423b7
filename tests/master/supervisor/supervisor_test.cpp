// The wall's supervisor with real child processes (/bin/sh): a child that dies is restarted,
// one that exits cleanly is not, one that ignores the stop is killed at its deadline, and a
// stop request reaches the leader.
#include "supervisor/supervisor.h"
#include "supervisor/wall_picture.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sys/wait.h>

namespace npr {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> sh(const std::string& script) {
    return {"/bin/sh", "-c", script};
}

size_t linesOf(const std::filesystem::path& file) {
    std::ifstream in(file);
    size_t n = 0;
    for (std::string line; std::getline(in, line);)
        ++n;
    return n;
}

TEST(Supervisor, AChildThatDiesIsRestartedWhileTheLeaderRuns) {
    test::TempDir dir;
    const auto runs = dir / "runs";
    Supervisor s(2s);
    const size_t leader = s.start("leader", sh("sleep 1.5"), false);
    const size_t node =
        s.start("node", sh("echo run >> " + runs.string() + "; sleep 0.2; exit 3"), true);
    const int status = s.run(leader, [] { return false; });
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_GE(s.restarts(node), 2);
    EXPECT_EQ(linesOf(runs), size_t(s.restarts(node)) + 1); // the first run and every restart
    EXPECT_EQ(s.totalRestarts(), s.restarts(node));
}

TEST(Supervisor, AChildThatExitsCleanlyIsNotRestarted) {
    test::TempDir dir;
    const auto runs = dir / "runs";
    Supervisor s(2s);
    const size_t leader = s.start("leader", sh("sleep 1"), false);
    const size_t node = s.start("node", sh("echo run >> " + runs.string()), true);
    s.run(leader, [] { return false; });
    EXPECT_EQ(s.restarts(node), 0);
    EXPECT_EQ(linesOf(runs), 1u);
}

TEST(Supervisor, AChildThatDoesNotStopIsKilledAfterItsDeadline) {
    Supervisor s(300ms);
    const size_t leader = s.start("leader", sh("exit 4"), false);
    // Ignores SIGTERM and would sleep a minute: only SIGKILL at the deadline ends it.
    const size_t ignoresTerm = s.start("ignoresTerm", sh("trap '' TERM; exec sleep 60"), true);
    const pid_t pid = s.pid(ignoresTerm);
    const auto t0 = std::chrono::steady_clock::now();
    const int status = s.run(leader, [] { return false; });
    const auto took = std::chrono::steady_clock::now() - t0;
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 4);
    EXPECT_LT(took, 30s);   // long before its sleep would have ended
    EXPECT_GE(took, 300ms); // not before the deadline
    EXPECT_EQ(s.pid(ignoresTerm), -1);
    EXPECT_NE(::kill(pid, 0), 0);          // reaped: gone
    EXPECT_EQ(s.restarts(ignoresTerm), 0); // killed at the end, not restarted
}

TEST(Supervisor, AStopRequestReachesTheLeaderAndNothingIsRestartedAfter) {
    Supervisor s(2s);
    const size_t leader = s.start("leader", sh("exec sleep 60"), false);
    const size_t node = s.start("node", sh("exec sleep 60"), true);
    const auto t0 = std::chrono::steady_clock::now();
    int polls = 0;
    // The node is killed from outside once the stop is asked for: the supervisor must not
    // bring it back (the wall is stopping), and must kill it at the deadline otherwise.
    const int status = s.run(leader, [&] {
        if (++polls == 5)
            ::kill(s.pid(node), SIGKILL);
        return polls >= 5;
    });
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s);
    EXPECT_EQ(s.restarts(node), 0);
}

TEST(Supervisor, AProgramThatCannotStartIsAnError) {
    Supervisor s;
    EXPECT_THROW(s.start("nothing", {"/no/such/program"}, true), std::runtime_error);
}

TEST(WallPicture, TilesArePlacedAtTheirRectangles) {
    WallConfig wall;
    wall.canvasWidth = 4, wall.canvasHeight = 2;
    TileConfig left, right;
    left.id = 0, left.x = 0, left.y = 0, left.width = 2, left.height = 2;
    right.id = 1, right.x = 2, right.y = 0, right.width = 2, right.height = 2;
    wall.tiles = {left, right};
    Image red, blue;
    for (Image* im : {&red, &blue})
        im->width = 2, im->height = 2, im->channels = 3;
    red.pixels = std::vector<float>(12, 0.0f), blue.pixels = std::vector<float>(12, 0.0f);
    for (int p = 0; p < 4; ++p)
        red.pixels[size_t(p) * 3] = 1.0f, blue.pixels[size_t(p) * 3 + 2] = 1.0f;
    const Image wallPicture = placeTiles(wall, {red, blue});
    ASSERT_EQ(wallPicture.width, 4);
    EXPECT_EQ(wallPicture.row(1)[0], 1.0f);         // red at x 0
    EXPECT_EQ(wallPicture.row(1)[3 * 4 + 2], 1.0f); // blue at x 3
    EXPECT_EQ(wallPicture.row(1)[3 * 4 + 0], 0.0f);
    EXPECT_EQ(wallPicture.row(0)[3 * 4 + 3], 1.0f); // opaque where a tile without alpha lies
}

} // namespace
} // namespace npr
