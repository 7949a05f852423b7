// The status page on a real wall master (ctest names operator.*): pause and resume, checkpoint,
// save and clear through the HTTP API, each journaled, and a resume after kill -9 that rebuilds
// the cleared canvas exactly. The browser's side is tests/operator/browser_test.mjs.
#include "wall/wall_harness.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <csignal>
#include <fstream>
#include <sys/stat.h>

namespace npr {
namespace {

using namespace std::chrono_literals;
using test::Process;
namespace fs = std::filesystem;

constexpr const char* kToken = "operator-wall-test-token-0123456789";

class Api {
  public:
    explicit Api(int port) : client_("127.0.0.1", port) { client_.set_read_timeout(10, 0); }
    nlohmann::json status() {
        auto r = client_.Get("/api/status", {{"Authorization", std::string("Bearer ") + kToken}});
        if (!r || r->status != 200)
            return nullptr;
        return nlohmann::json::parse(r->body, nullptr, false);
    }
    std::pair<int, nlohmann::json> post(const std::string& path, const std::string& body = "{}") {
        auto r = client_.Post(path, {{"Authorization", std::string("Bearer ") + kToken}}, body,
                              "application/json");
        if (!r)
            return {0, nullptr};
        return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
    }

  private:
    httplib::Client client_;
};

uint64_t frameOf(const nlohmann::json& s) {
    return s.is_object() ? s.value("frame", uint64_t(0)) : 0;
}

TEST(Controls, PauseCheckpointSaveAndClearAreJournaledAndSurviveAResume) {
    const fs::path dir = test::testDir("operator-controls");
    const int port = test::freePorts().first;
    const fs::path tokenFile = dir / "operator.token";
    std::ofstream(tokenFile) << kToken << "\n";
    ::chmod(tokenFile.c_str(), 0600);
    const fs::path config = test::writeWallConfig(
        dir, test::freePorts(),
        {{"journal", {{"dir", "journal"}, {"checkpointSeconds", 60}}},
         {"heartbeatTimeoutMs", 5000},
         {"operator",
          {{"listen", "127.0.0.1:" + std::to_string(port)}, {"tokenFile", tokenFile.string()}}}});
    Process master({test::masterBinary(), "--config", config.string(), "--session",
                    test::sessionFile().string(), "--frames", "100000", "--hash-log",
                    (dir / "master.hash").string(), "--start-delay", "3", "--headless"},
                   dir / "master.log");
    Process node({test::nodeBinary(), "--config", config.string(), "--tile", "0", "--headless"},
                 dir / "node-0.log");
    Api api(port);
    // Past the session's last gesture (frame 119): the canvas only changes when asked to.
    ASSERT_TRUE(test::eventually([&] { return frameOf(api.status()) > 140; }, 120s))
        << master.log();
    const auto [paused, pauseBody] = api.post("/api/pause");
    ASSERT_EQ(paused, 200) << pauseBody;
    const uint64_t frozen = pauseBody["frame"].get<uint64_t>();
    std::this_thread::sleep_for(1500ms);
    nlohmann::json s = api.status();
    EXPECT_EQ(frameOf(s), frozen) << "a paused canvas steps no frame";
    EXPECT_TRUE(s["paused"].get<bool>());
    EXPECT_EQ(s["tiles"][0]["state"], "live") << "the tiles keep showing the last frame";
    ASSERT_EQ(api.post("/api/resume").first, 200);
    ASSERT_TRUE(test::eventually([&] { return frameOf(api.status()) > frozen + 5; }, 30s));

    const auto [checkpointed, checkpoint] = api.post("/api/checkpoint");
    ASSERT_EQ(checkpointed, 200) << checkpoint;
    const std::string name = "checkpoint-" + std::to_string(checkpoint["frame"].get<uint64_t>());
    EXPECT_TRUE(fs::exists(dir / "journal" / name / "COMPLETE")) << name;
    const auto [savedStatus, saved] = api.post("/api/save");
    ASSERT_EQ(savedStatus, 200) << saved;
    EXPECT_TRUE(
        fs::exists(fs::path(saved["path"].get<std::string>()) / "document" / "document.json"));

    const nlohmann::json before = api.status();
    const uint64_t primitives = before["master"]["primitives"].get<uint64_t>();
    ASSERT_GT(primitives, 0u) << "the session painted nothing to clear";
    EXPECT_EQ(api.post("/api/clear", "{}").first, 400) << "a clear needs its confirmation";
    EXPECT_EQ(api.status()["master"]["primitives"].get<uint64_t>(), primitives);
    const auto [clearedStatus, cleared] =
        api.post("/api/clear", R"({"confirm": true, "history": true})");
    ASSERT_EQ(clearedStatus, 200) << cleared;
    const fs::path keep = cleared["saved"].get<std::string>();
    EXPECT_TRUE(fs::exists(keep / "document" / "document.json")) << "the old canvas is kept";
    EXPECT_TRUE(fs::exists(keep / "history")) << "with its history";
    ASSERT_TRUE(test::eventually(
        [&] {
            const nlohmann::json now = api.status();
            return now.is_object() && now["master"]["primitives"] == 0 &&
                   now["master"]["layers"] == 1;
        },
        10s));
    const uint64_t clearedAt = cleared["frame"].get<uint64_t>();
    ASSERT_TRUE(test::eventually([&] { return frameOf(api.status()) > clearedAt + 20; }, 30s));

    // Every action is in the journal's operator log with its time.
    std::ifstream log(dir / "journal" / "operator.jsonl");
    std::vector<std::string> actions;
    for (std::string line; std::getline(log, line);) {
        const auto a = nlohmann::json::parse(line);
        EXPECT_TRUE(a.contains("time") && a.contains("frame")) << line;
        actions.push_back(a["action"].get<std::string>());
    }
    // (the clear without its confirmation was refused before it reached the master's loop)
    EXPECT_EQ(actions,
              (std::vector<std::string>{"pause", "resume", "checkpoint", "save", "clear"}));

    // A crash after the clear: the resume rebuilds the cleared canvas, not the old one.
    master.kill(SIGKILL);
    master.wait(10s);
    const auto hashes = test::readHashLog(dir / "master.hash");
    Process resumed({test::masterBinary(), "--config", config.string(), "--resume",
                     (dir / "journal").string(), "--frames", "5", "--hash-log",
                     (dir / "resumed.hash").string(), "--start-delay", "0", "--headless"},
                    dir / "resumed.log");
    ASSERT_EQ(resumed.wait(120s), 0) << resumed.log();
    const auto after = test::readHashLog(dir / "resumed.hash");
    ASSERT_FALSE(after.empty());
    const auto [frame, hash] = *after.begin();
    EXPECT_GT(frame, clearedAt);
    ASSERT_TRUE(hashes.count(frame)) << resumed.log();
    EXPECT_EQ(hash, hashes.at(frame)) << "the resumed canvas is not the cleared one";
    node.kill(SIGTERM);
    node.wait(20s);
}

} // namespace
} // namespace npr
