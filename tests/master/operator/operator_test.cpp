// The status page's server, token, request bodies, board and metrics (master/operator/): a
// real server on loopback, a thread standing in for the wall master's frame loop, and raw
// sockets for requests no well-behaved client would send.
#include "core/error.h"
#include "operator/operator_api.h"
#include "operator/operator_board.h"
#include "operator/operator_server.h"
#include "operator/operator_token.h"
#include "wall/wall_config.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <spdlog/spdlog.h>

#include <arpa/inet.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <sys/socket.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace npr::op {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path scratch(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("npr-operator-test-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

TEST(Token, WrittenOnceReadableByItsUserOnly) {
    const fs::path dir = scratch("token");
    const fs::path file = dir / "sub" / "operator.token";
    bool created = false;
    const std::string token = loadOrCreateToken(file, created);
    EXPECT_TRUE(created);
    EXPECT_EQ(token.size(), 64u);
    struct stat st {};
    ASSERT_EQ(::stat(file.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    EXPECT_EQ(loadOrCreateToken(file, created), token);
    EXPECT_FALSE(created);
    fs::remove_all(dir);
}

TEST(Token, BadFilesAreRefusedByName) {
    const fs::path dir = scratch("badtoken");
    const fs::path shortFile = dir / "short.token";
    { std::ofstream(shortFile) << "abc\n"; }
    fs::permissions(shortFile, fs::perms::owner_read | fs::perms::owner_write);
    bool created = false;
    try {
        loadOrCreateToken(shortFile, created);
        FAIL() << "a 3-character token was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("short.token"), std::string::npos) << e.what();
    }
    const fs::path open = dir / "open.token";
    { std::ofstream(open) << "0123456789abcdef0123\n"; }
    fs::permissions(open, fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
    EXPECT_THROW(loadOrCreateToken(open, created), InputError);
    EXPECT_TRUE(tokenMatches("0123456789abcdef", "0123456789abcdef"));
    EXPECT_FALSE(tokenMatches("0123456789abcdeF", "0123456789abcdef"));
    EXPECT_FALSE(tokenMatches("0123456789abcde", "0123456789abcdef"));
    EXPECT_FALSE(tokenMatches("", ""));
    fs::remove_all(dir);
}

TEST(Config, TheStatusPageListensOnThisMachineOnlyUnlessConfigured) {
    nlohmann::json doc = {{"canvas", {{"width", 800}, {"height", 600}}},
                          {"wall", {{"tiles", {{{"id", 0}, {"rect", {0, 0, 800, 600}}}}}}}};
    std::vector<std::string> problems;
    const WallConfig plain = parseWallConfig(doc, "wall.json", problems);
    ASSERT_TRUE(problems.empty()) << problems.front();
    EXPECT_TRUE(plain.operatorPage.enabled);
    EXPECT_EQ(plain.operatorPage.host, "127.0.0.1");
    EXPECT_EQ(plain.operatorPage.port, 8470);
    doc["wall"]["operator"] = {{"listen", "0.0.0.0:9000"}, {"tokenFile", "/var/lib/t"}};
    const WallConfig open = parseWallConfig(doc, "wall.json", problems);
    EXPECT_EQ(open.operatorPage.host, "0.0.0.0");
    EXPECT_EQ(open.operatorPage.port, 9000);
    EXPECT_EQ(open.operatorPage.tokenFile, "/var/lib/t");
    doc["wall"]["operator"] = {{"listen", ""}};
    EXPECT_FALSE(parseWallConfig(doc, "wall.json", problems).operatorPage.enabled);
    ASSERT_TRUE(problems.empty());
    doc["wall"]["operator"] = {{"listen", "localhost"}, {"maxStreams", 0}, {"colour", "red"}};
    parseWallConfig(doc, "wall.json", problems);
    ASSERT_EQ(problems.size(), 3u) << "every problem at once";
}

TEST(Body, EachActionTakesWhatItNeeds) {
    Request r;
    std::string error;
    r.action = Action::Pattern;
    EXPECT_TRUE(parseBody(R"({"pattern": "gray:40"})", r, error)) << error;
    EXPECT_EQ(r.pattern, "gray:40");
    EXPECT_TRUE(parseBody(R"({"pattern": "off"})", r, error));
    EXPECT_FALSE(parseBody(R"({"pattern": "gray:256"})", r, error));
    EXPECT_FALSE(parseBody(R"({"pattern": "grid", "tile": 3})", r, error));
    EXPECT_NE(error.find("tile"), std::string::npos) << error;
    EXPECT_FALSE(parseBody(R"({"pattern": 7})", r, error));
    EXPECT_FALSE(parseBody(R"(["grid"])", r, error));
    EXPECT_FALSE(parseBody(R"({"pattern": "grid")", r, error));
    r.action = Action::Clear;
    EXPECT_FALSE(parseBody("{}", r, error)) << "a clear without its confirmation";
    EXPECT_TRUE(parseBody(R"({"confirm": true, "history": true})", r, error)) << error;
    EXPECT_TRUE(r.history);
    r.action = Action::Pause;
    EXPECT_TRUE(parseBody("", r, error));
    EXPECT_TRUE(parseBody(" {} ", r, error));
    EXPECT_FALSE(parseBody(R"({"now": true})", r, error));
    EXPECT_FALSE(parseBody(std::string(kMaxBody + 1, ' '), r, error));
    int tile = 0;
    EXPECT_TRUE(parseTile("all", true, tile, error));
    EXPECT_EQ(tile, kAllTiles);
    EXPECT_FALSE(parseTile("all", false, tile, error));
    EXPECT_TRUE(parseTile("1023", false, tile, error));
    for (const char* bad : {"1024", "-1", "2x", "", " 2", "99999999999"})
        EXPECT_FALSE(parseTile(bad, true, tile, error)) << bad;
}

TEST(Metrics, PrometheusTextWithHelpAndType) {
    const nlohmann::json status = {
        {"frame", 12},
        {"paused", false},
        {"master", {{"frame", 12}, {"stepMs", 2.5}, {"primitives", 300}, {"layers", 2}}},
        {"input",
         {{"contacts", nlohmann::json::array()},
          {"inputToPresentMs", {{"p50", 11.5}, {"p99", nullptr}}}}},
        {"journal", {{"lastCheckpointAgeSeconds", 3.0}, {"freeBytes", 1000}, {"usedBytes", 10}}},
        {"tiles",
         {{{"id", 0},
           {"state", "live"},
           {"presented", 40},
           {"degradedCount", 1},
           {"renderMs", 4.0},
           {"barrierWaitMs", 1.5},
           {"bytesSent", 900}},
          {{"id", 3}, {"state", "dropped"}, {"presented", 2}}}}};
    const std::string text = metricsText(status);
    std::istringstream lines(text);
    std::string line, family;
    std::set<std::string> typed;
    while (std::getline(lines, line)) {
        if (line.rfind("# HELP ", 0) == 0)
            continue;
        if (line.rfind("# TYPE ", 0) == 0) {
            typed.insert(line.substr(7, line.find(' ', 7) - 7));
            continue;
        }
        // name{label="value"} number
        const size_t space = line.rfind(' ');
        ASSERT_NE(space, std::string::npos) << line;
        const std::string name = line.substr(0, std::min(line.find('{'), space));
        EXPECT_EQ(name.rfind("npr_", 0), 0u) << line;
        EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"),
                  std::string::npos)
            << line;
        char* end = nullptr;
        const std::string value = line.substr(space + 1);
        std::strtod(value.c_str(), &end);
        EXPECT_TRUE(end && *end == 0 && !value.empty()) << line;
        EXPECT_TRUE(typed.count(name)) << name << " has no # TYPE before it";
    }
    EXPECT_NE(text.find("npr_master_frame 12\n"), std::string::npos) << text;
    EXPECT_NE(text.find("npr_tile_presented_frames_total{tile=\"3\"} 2\n"), std::string::npos);
    EXPECT_NE(text.find("npr_tile_up{tile=\"3\"} 0\n"), std::string::npos);
    EXPECT_NE(text.find("npr_input_to_present_ms{quantile=\"0.5\"} 11.5\n"), std::string::npos);
    EXPECT_EQ(text.find("quantile=\"0.99\""), std::string::npos) << "an unknown p99 has no sample";
}

TEST(Board, ARequestTheLoopNeverTakesIsWithdrawn) {
    OperatorBoard board;
    Request r;
    r.action = Action::Clear;
    const Reply reply = board.call(r, 50ms);
    EXPECT_EQ(reply.status, 503);
    EXPECT_TRUE(board.take().empty()) << "a withdrawn request must never run";
}

/// A server on a free loopback port and a thread answering for the frame loop.
class Server : public ::testing::Test {
  protected:
    static constexpr const char* kToken = "the-tests-token-0123456789abcdef";

    void start(int maxStreams = 4) {
        OperatorConfig c;
        c.port = 0;
        c.maxStreams = maxStreams;
        c.webDir = fs::path(NPR_SOURCE_DIR) / "web" / "operator";
        server_ = std::make_unique<OperatorServer>(c, kToken, board_, ring_);
        board_.publish({{"frame", 1}, {"tiles", nlohmann::json::array()}});
        loop_ = std::thread([this] {
            while (!stop_) {
                for (const Request& r : board_.take()) {
                    {
                        std::lock_guard<std::mutex> lock(mutex_);
                        seen_.push_back(r);
                    }
                    board_.answer(r.id, {200, {{"ok", true}}});
                }
                board_.publish({{"frame", ++frame_}, {"tiles", nlohmann::json::array()}});
                std::this_thread::sleep_for(20ms);
            }
        });
    }
    void TearDown() override {
        stop_ = true;
        if (loop_.joinable())
            loop_.join();
        server_.reset();
    }
    size_t seen() {
        std::lock_guard<std::mutex> lock(mutex_);
        return seen_.size();
    }
    httplib::Client client() {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(5, 0);
        return c;
    }
    httplib::Headers auth(const std::string& token = kToken) {
        return {{"Authorization", "Bearer " + token}};
    }
    /// Sends `text` as it is and returns everything the server answers.
    /// The server's answer to `text` sent on a connection of its own; with `halfClose` the
    /// client's side is shut after it (httplib then often sees a closed peer and answers
    /// nothing), else the request should say Connection: close.
    std::string raw(const std::string& text, bool halfClose = true) {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(uint16_t(server_->port()));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
            ::close(fd);
            return "";
        }
        ::send(fd, text.data(), text.size(), 0);
        if (halfClose)
            ::shutdown(fd, SHUT_WR);
        timeval tv{5, 0};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        std::string out;
        char buf[4096];
        for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
            out.append(buf, size_t(n));
        ::close(fd);
        return out;
    }

    OperatorBoard board_;
    std::shared_ptr<LogRing> ring_ = std::make_shared<LogRing>(3);
    std::unique_ptr<OperatorServer> server_;
    std::thread loop_;
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::vector<Request> seen_;
    int frame_ = 1;
};

TEST_F(Server, WithoutTheTokenNothingIsAnsweredAndNothingRuns) {
    start();
    auto c = client();
    for (const char* path :
         {"/api/pause", "/api/clear", "/api/tiles/2/pattern", "/api/checkpoint"}) {
        auto none = c.Post(path, "{}", "application/json");
        ASSERT_TRUE(none);
        EXPECT_EQ(none->status, 401) << path;
        auto wrong =
            c.Post(path, auth("the-tests-token-0123456789abcdeX"), "{}", "application/json");
        ASSERT_TRUE(wrong);
        EXPECT_EQ(wrong->status, 401) << path;
    }
    for (const char* path :
         {"/api/status", "/api/events", "/metrics", "/api/tiles/0/thumbnail.jpg", "/api/log"}) {
        auto r = c.Get(path);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 401) << path;
    }
    // A cookie is never a credential.
    auto cookie = c.Post("/api/pause", {{"Cookie", std::string("token=") + kToken}}, "{}",
                         "application/json");
    ASSERT_TRUE(cookie);
    EXPECT_EQ(cookie->status, 401);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(seen(), 0u);
}

TEST_F(Server, ARequestWithTheTokenReachesTheLoop) {
    start();
    auto c = client();
    auto status = c.Get("/api/status", auth());
    ASSERT_TRUE(status);
    EXPECT_EQ(status->status, 200);
    EXPECT_TRUE(nlohmann::json::parse(status->body).contains("frame"));
    auto r = c.Post("/api/tiles/2/pattern", auth(), R"({"pattern": "grid"})", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    ASSERT_EQ(seen(), 1u);
    EXPECT_EQ(seen_[0].action, Action::Pattern);
    EXPECT_EQ(seen_[0].tile, 2);
    EXPECT_EQ(seen_[0].pattern, "grid");
    EXPECT_EQ(seen_[0].client, "127.0.0.1");
    auto all =
        c.Post("/api/tiles/all/pattern", auth(), R"({"pattern": "off"})", "application/json");
    ASSERT_TRUE(all);
    EXPECT_EQ(all->status, 200);
    EXPECT_EQ(seen_.back().tile, kAllTiles);
    auto metrics = c.Get("/metrics", auth());
    ASSERT_TRUE(metrics);
    EXPECT_EQ(metrics->status, 200);
    EXPECT_NE(metrics->body.find("# TYPE npr_master_frame counter"), std::string::npos);
}

TEST_F(Server, BadRequestsAreRefusedAndChangeNothing) {
    start();
    auto c = client();
    const std::pair<const char*, const char*> bad[] = {
        {"/api/tiles/2/pattern", R"({"pattern": "checkerboard"})"},
        {"/api/tiles/2/pattern", R"({"pattern": "grid")"},
        {"/api/tiles/two/pattern", R"({"pattern": "grid"})"},
        {"/api/tiles/all/restart", "{}"},
        {"/api/clear", "{}"},
        {"/api/pause", R"({"pause": "now"})"},
    };
    for (const auto& [path, body] : bad) {
        auto r = c.Post(path, auth(), body, "application/json");
        ASSERT_TRUE(r);
        EXPECT_TRUE(r->status == 400 || r->status == 404)
            << path << " " << body << ": " << r->status;
        EXPECT_TRUE(nlohmann::json::parse(r->body, nullptr, false).contains("error")) << r->body;
    }
    auto big =
        c.Post("/api/checkpoint", auth(), std::string(kMaxBody + 100, 'x'), "application/json");
    ASSERT_TRUE(big);
    EXPECT_EQ(big->status, 413);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(seen(), 0u);
}

TEST_F(Server, MalformedRequestsAndTraversalGetNothing) {
    start();
    const std::string token = std::string("Authorization: Bearer ") + kToken + "\r\n";
    for (const std::string& line :
         {std::string("GARBAGE\r\n\r\n"),
          std::string("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: -5\r\n\r\n"),
          std::string("POST /api/pause HTTP/1.1\r\nHost: x\r\n") + token +
              "Content-Length: 99999999999999999999\r\n\r\n{}"}) {
        const std::string answer = raw(line);
        EXPECT_TRUE(answer.empty() || answer.rfind("HTTP/1.1 4", 0) == 0)
            << line << " -> " << answer.substr(0, 80);
    }
    // A GET whose Content-Length is no number, on a connection left open so the server answers
    // (httplib reads no body of a GET: it served the page until the length was checked).
    for (const char* length : {"-5", "12abc", "0x10", "+7"}) {
        const std::string answer = raw(std::string("GET / HTTP/1.1\r\nHost: x\r\nConnection: "
                                                   "close\r\nContent-Length: ") +
                                           length + "\r\n\r\n",
                                       false);
        EXPECT_EQ(answer.rfind("HTTP/1.1 400", 0), 0u)
            << "Content-Length: " << length << " -> " << answer.substr(0, 80);
    }
    for (const char* path :
         {"/../../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2f..%2fetc%2fpasswd",
          "/app.js/../../../../etc/passwd", "/./index.html/..", "//etc/passwd", "/.."}) {
        const std::string answer =
            raw(std::string("GET ") + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
        EXPECT_EQ(answer.rfind("HTTP/1.1 200", 0), std::string::npos)
            << path << " -> " << answer.substr(0, 80);
        EXPECT_EQ(answer.find("root:"), std::string::npos) << path;
    }
    EXPECT_EQ(seen(), 0u);
    auto page = client().Get("/");
    ASSERT_TRUE(page) << "the server stopped answering after bad requests";
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
              std::string::npos);
    EXPECT_NE(page->body.find("<form id=\"login\""), std::string::npos)
        << "the page without a token shows the login form";
    auto script = client().Get("/app.js");
    ASSERT_TRUE(script);
    EXPECT_EQ(script->status, 200);
}

TEST_F(Server, TheLogIsTheLastLinesAndBytesThatAreNotUtf8DoNotBreakIt) {
    start();
    spdlog::logger logger("test", ring_);
    logger.warn("first");
    logger.info("a file name in Latin-1: caf\xe9.png");
    logger.info("third");
    logger.error("fourth");
    auto r = client().Get("/api/log", auth());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const auto lines = nlohmann::json::parse(r->body)["lines"];
    ASSERT_EQ(lines.size(), 3u) << "the ring keeps its last lines";
    EXPECT_EQ(lines[0]["seq"], 2);
    EXPECT_NE(lines[0]["text"].get<std::string>().find("caf"), std::string::npos);
    EXPECT_EQ(lines[2]["level"], "error");
}

TEST_F(Server, ListensOnLoopbackOnly) {
    start();
    std::ifstream tcp("/proc/net/tcp");
    std::string line;
    char port[8];
    std::snprintf(port, sizeof port, ":%04X", server_->port());
    int listening = 0;
    while (std::getline(tcp, line)) {
        std::istringstream fields(line);
        std::string slot, local, remote, state;
        fields >> slot >> local >> remote >> state;
        if (state != "0A" || local.size() < 5 || local.substr(local.size() - 5) != port)
            continue; // not our listening socket
        ++listening;
        EXPECT_EQ(local.substr(0, 8), "0100007F") << "listens on " << local;
    }
    EXPECT_EQ(listening, 1);
}

TEST_F(Server, ASecondServerCannotTakeTheSamePort) {
    start();
    OperatorConfig c;
    c.port = server_->port();
    OperatorBoard other;
    EXPECT_THROW(OperatorServer(c, kToken, other, nullptr), InputError)
        << "two masters must not share one port (SO_REUSEPORT)";
    auto r = client().Get("/api/status", auth());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
}

TEST_F(Server, EventsStreamTheStatusAndViewersAreLimited) {
    start(1);
    std::atomic<int> statusEvents{0};
    std::atomic<bool> done{false};
    std::thread viewer([&] {
        auto c = client();
        c.Get("/api/events", auth(), [&](const char* data, size_t n) {
            if (std::string(data, n).find("event: status") != std::string::npos)
                ++statusEvents;
            return !done.load();
        });
    });
    for (int i = 0; i < 100 && statusEvents < 2; ++i)
        std::this_thread::sleep_for(50ms);
    EXPECT_GE(statusEvents.load(), 2) << "the stream must go on sending the status";
    auto second = client().Get("/api/events", auth());
    ASSERT_TRUE(second);
    EXPECT_EQ(second->status, 503) << "one viewer allowed";
    auto api = client().Get("/api/status", auth());
    ASSERT_TRUE(api);
    EXPECT_EQ(api->status, 200) << "the API answers while the streams are all taken";
    done = true;
    viewer.join();
}

} // namespace
} // namespace npr::op
