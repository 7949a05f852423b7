// Touch on the wall, end to end: npr-master reading a digitizer's recording (hid-replay, at the
// recorded pace, over and over) and a TUIO port fed by a separate Node.js process, four
// headless render nodes; the touches paint (each contact its own tool, two sources and users
// at once), the tiles show what the master made, every input is journaled, and the stats say
// how long an input takes to reach the projectors.
#include "canvas/document.h"
#include "wall/wall_harness.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace npr {
namespace {

using namespace std::chrono_literals;
using test::Process;

/// A program on PATH (the harness starts programs by their full path).
std::string onPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    for (std::string d; std::getline(dirs, d, ':');)
        if (std::filesystem::exists(std::filesystem::path(d) / name))
            return (std::filesystem::path(d) / name).string();
    return name;
}

TEST(WallTouch, DigitizerAndTuioPaintOnTheWall) {
    const auto dir = test::testDir("touch");
    const auto config = test::writeWallConfig(dir, test::freePorts(),
                                              {{"journal", {{"dir", (dir / "journal").string()}}}});
    // The touch sources go beside the wall section.
    const int tuioPort = test::freePorts().first;
    nlohmann::json c;
    std::ifstream(config) >> c;
    const std::string replay =
        std::string(NPR_SOURCE_DIR) + "/tests/data/fixtures/hid/egalax_0eef_790a.synthetic.hid";
    c["input"] = {
        {"sources",
         {{{"type", "hid-replay"},
           {"file", replay},
           {"loop", true},
           {"user", 6},
           {"map", "canvas"}},
          {{"type", "tuio"}, {"port", tuioPort}, {"user", 7}, {"map", {0, 0, 640, 480}}}}}};
    std::ofstream(config) << c.dump(2);

    const std::string session = std::string(NPR_SOURCE_DIR) + "/tests/data/touch_session.json";
    Process master({test::masterBinary(), "--config", config.string(), "--session", session,
                    "--frames", "140", "--start-delay", "20", "--hash-log",
                    (dir / "master.hash").string(), "--stats-json", (dir / "stats.json").string(),
                    "--save", (dir / "doc").string()},
                   dir / "master.log");
    std::vector<std::unique_ptr<Process>> nodes;
    for (int t = 0; t < 4; ++t)
        nodes.push_back(std::make_unique<Process>(
            std::vector<std::string>{test::nodeBinary(), "--config", config.string(), "--tile",
                                     std::to_string(t), "--headless", "--present-log",
                                     (dir / ("present-" + std::to_string(t) + ".log")).string()},
            dir / ("node-" + std::to_string(t) + ".log")));
    // Once the wall runs, a second hand arrives over TUIO.
    ASSERT_TRUE(
        test::eventually([&] { return test::readHashLog(dir / "master.hash").size() > 30; }, 60s))
        << master.log();
    Process sender({onPath("node"), std::string(NPR_SOURCE_DIR) + "/tests/tuio/send_tuio.js",
                    std::to_string(tuioPort)},
                   dir / "sender.log");
    EXPECT_EQ(sender.wait(30s), 0) << sender.log();
    ASSERT_EQ(master.wait(120s), 0) << master.log();
    for (auto& n : nodes)
        EXPECT_EQ(n->wait(20s), 0) << n->log();

    nlohmann::json stats;
    std::ifstream(dir / "stats.json") >> stats;
    const auto& sources = stats["input"]["sources"];
    ASSERT_EQ(sources.size(), 2u) << stats.dump(2);
    EXPECT_GT(sources[0]["contacts"].get<int>(), 50) << "the digitizer's recording was not read";
    EXPECT_GE(sources[1]["contacts"].get<int>(), 10) << "the TUIO bundles were not read";
    EXPECT_EQ(sources[0]["failures"].get<int>(), 0);
    EXPECT_EQ(sources[1]["failures"].get<int>(), 0);
    // Input to present: measured on the frames that showed an input (the goal, two frame
    // periods, is measured by scripts/demo and the closing notes, not asserted here). A frame
    // whose input changed nothing (the looped recording over dots already made) changes no
    // tile, so it is not presented again and has no present to time.
    const auto& latency = stats["inputToPresentMs"];
    ASSERT_GE(latency["frames"].get<int>(), 2) << stats.dump(2);
    EXPECT_GT(latency["p50"].get<double>(), 0.0);
    EXPECT_GE(latency["p99"].get<double>(), latency["p50"].get<double>());

    // The touches painted: dots where the digitizer's fingers went, strokes from TUIO.
    const auto doc = loadDocument(dir / "doc");
    ASSERT_EQ(doc->layers().size(), 1u);
    size_t dots = 0, strokes = 0;
    doc->layers()[0]->primitives.forEach(
        [&](const Primitive& p) { (p.kind == PrimitiveKind::Dot ? dots : strokes)++; });
    EXPECT_GT(dots, 20u);
    EXPECT_GT(strokes, 3u);

    // Every presented frame is the master's frame (the tiles saw the painting as it was made).
    for (int t = 0; t < 4; ++t) {
        const auto hashes = test::readHashLog(dir / "master.hash", std::to_string(t));
        const auto presented =
            test::readPresentLog(dir / ("present-" + std::to_string(t) + ".log"));
        ASSERT_GT(presented.size(), 50u);
        for (const auto& p : presented) {
            ASSERT_TRUE(hashes.count(p.frame));
            EXPECT_EQ(p.hash, hashes.at(p.frame)) << "tile " << t << " frame " << p.frame;
        }
    }
    // Journaled as source 2, so a crash loses no touch.
    std::set<std::string> kinds;
    for (const auto& f : std::filesystem::directory_iterator(dir / "journal")) {
        if (f.path().extension() != ".jsonl")
            continue;
        std::ifstream in(f.path());
        for (std::string line; std::getline(in, line);) {
            const auto e = nlohmann::json::parse(line);
            if (e.contains("s") && e["s"] == 2)
                kinds.insert(e["e"].get<std::string>());
        }
    }
    EXPECT_TRUE(kinds.count("down") && kinds.count("move") && kinds.count("up"));
}

} // namespace
} // namespace npr
