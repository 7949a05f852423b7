// The status page's HTTP server.
#include "operator/operator_server.h"

#include "core/error.h"
#include "image/image_io.h"
#include "operator/operator_api.h"
#include "operator/operator_token.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace npr::op {

namespace fs = std::filesystem;

namespace {

constexpr auto kCallTimeout = std::chrono::seconds(5);
constexpr auto kThumbnailTimeout = std::chrono::seconds(3);

/// Log lines may hold bytes that are not UTF-8 (a file name): replaced, never a throw.
std::string text(const nlohmann::json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void jsonReply(httplib::Response& res, int status, const nlohmann::json& body) {
    res.status = status;
    res.set_content(text(body), "application/json");
}

std::string typeOf(const fs::path& file) {
    const std::string ext = file.extension().string();
    if (ext == ".html")
        return "text/html; charset=utf-8";
    if (ext == ".js")
        return "text/javascript; charset=utf-8";
    if (ext == ".css")
        return "text/css; charset=utf-8";
    if (ext == ".svg")
        return "image/svg+xml";
    if (ext == ".png")
        return "image/png";
    if (ext == ".ico")
        return "image/x-icon";
    return "";
}

nlohmann::json logJson(const std::vector<LogLine>& lines) {
    nlohmann::json out = nlohmann::json::array();
    for (const LogLine& l : lines)
        out.push_back({{"seq", l.seq}, {"time", l.time}, {"level", l.level}, {"text", l.text}});
    return {{"lines", out}};
}

std::string event(const char* name, const nlohmann::json& data) {
    return std::string("event: ") + name + "\ndata: " + text(data) + "\n\n";
}

/// Whether a Content-Length value is what HTTP allows: one or more decimal digits.
bool decimalLength(const std::string& value) {
    return !value.empty() &&
           std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
}

} // namespace

fs::path findWebDir(const OperatorConfig& config) {
    if (!config.webDir.empty())
        return config.webDir;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "npr-wall" / "web";
        if (fs::exists(installed / "index.html", ec))
            return installed;
    }
#ifdef NPR_WEB_SOURCE_DIR
    return NPR_WEB_SOURCE_DIR;
#else
    return {};
#endif
}

OperatorServer::OperatorServer(const OperatorConfig& config, std::string token,
                               OperatorBoard& board, std::shared_ptr<LogRing> log)
    : config_(config), token_(std::move(token)), board_(board), log_(std::move(log)),
      server_(std::make_unique<httplib::Server>()) {
    if (token_.empty())
        throw InputError(config.tokenFile, "the status page needs a token");
    loadFiles(findWebDir(config));
    // Every event stream holds a thread: the pool has room for all of them and the API.
    const size_t threads = size_t(config.maxStreams) + 8;
    server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    server_->set_payload_max_length(kMaxBody);
    // SO_REUSEADDR only: httplib's default SO_REUSEPORT would let a second master bind the same
    // port and the kernel share the connections between the two.
    server_->set_socket_options([](socket_t sock) {
        int yes = 1;
        ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    server_->set_read_timeout(std::chrono::seconds(5));
    server_->set_write_timeout(std::chrono::seconds(5));
    routes();
    controlRoutes();
    const std::string where = config.host + ":" + std::to_string(config.port);
    port_ = config.port == 0 ? server_->bind_to_any_port(config.host)
                             : (server_->bind_to_port(config.host, config.port) ? config.port : -1);
    if (port_ <= 0)
        throw InputError(where, "the status page cannot listen there (in use, or not an address "
                                "of this machine): set wall.operator.listen");
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    // Until it listens, httplib's stop() would not stop it (and the destructor's join hang).
    for (int i = 0; i < 5000 && !server_->is_running(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

OperatorServer::~OperatorServer() {
    board_.stop();
    server_->stop();
    if (thread_.joinable())
        thread_.join();
}

std::string OperatorServer::url() const {
    const bool v6 = config_.host.find(':') != std::string::npos;
    return "http://" + (v6 ? "[" + config_.host + "]" : config_.host) + ":" +
           std::to_string(port_) + "/";
}

void OperatorServer::loadFiles(const fs::path& dir) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string type = typeOf(entry.path());
        if (!entry.is_regular_file() || type.empty())
            continue;
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream bytes;
        bytes << in.rdbuf();
        files_["/" + entry.path().filename().string()] = {type, bytes.str()};
    }
    if (files_.count("/index.html"))
        files_["/"] = files_["/index.html"];
    if (files_.count("/favicon.svg"))
        files_["/favicon.ico"] = files_["/favicon.svg"];
    else
        spdlog::error("the status page's files are not in {} (wall.operator.webDir): the API "
                      "works, the page does not",
                      dir.string());
}

bool OperatorServer::authorised(const httplib::Request& req) const {
    const std::string header = req.get_header_value("Authorization");
    constexpr std::string_view kBearer = "Bearer ";
    return header.size() > kBearer.size() && header.compare(0, kBearer.size(), kBearer) == 0 &&
           tokenMatches(std::string_view(header).substr(kBearer.size()), token_);
}

void OperatorServer::serveFile(const httplib::Request& req, httplib::Response& res) const {
    const auto it = files_.find(req.path);
    if (it == files_.end())
        return jsonReply(res, 404, {{"error", "no such page"}});
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' blob:; style-src 'self'; script-src "
                   "'self'; connect-src 'self'; frame-ancestors 'none'");
    res.set_content(it->second.bytes, it->second.type.c_str());
}

void OperatorServer::routes() {
    server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_header("Referrer-Policy", "no-referrer");
        res.set_header("Cache-Control", "no-store");
        // httplib reads no body of a GET and would serve it whatever its Content-Length says.
        if (req.has_header("Content-Length") &&
            !decimalLength(req.get_header_value("Content-Length"))) {
            jsonReply(res, 400, {{"error", "a malformed request: Content-Length is not a number"}});
            return httplib::Server::HandlerResponse::Handled;
        }
        const bool api = req.path.rfind("/api/", 0) == 0 || req.path == "/metrics";
        if (!api || authorised(req))
            return httplib::Server::HandlerResponse::Unhandled;
        res.set_header("WWW-Authenticate", "Bearer realm=\"npr-wall\"");
        jsonReply(res, 401,
                  {{"error", "this needs the status page's token "
                             "(Authorization: Bearer TOKEN)"}});
        return httplib::Server::HandlerResponse::Handled;
    });
    server_->set_error_handler([](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty())
            return;
        const char* why = res.status == 413   ? "the request body is too large"
                          : res.status == 400 ? "a malformed request"
                          : res.status == 404 ? "no such page"
                                              : "the request was refused";
        jsonReply(res, res.status, nlohmann::json{{"error", why}});
    });
    server_->set_exception_handler(
        [](const httplib::Request& req, httplib::Response& res, std::exception_ptr e) {
            std::string what = "unknown error";
            try {
                std::rethrow_exception(e);
            } catch (const std::exception& x) {
                what = x.what();
            }
            spdlog::warn("status page: {} {}: {}", req.method, req.path, what);
            jsonReply(res, 500, {{"error", what}});
        });
    server_->Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
        const auto status = board_.status();
        if (!status)
            return jsonReply(res, 503, {{"error", "the master has not published its status yet"}});
        jsonReply(res, 200, *status);
    });
    server_->Get("/api/log", [this](const httplib::Request&, httplib::Response& res) {
        jsonReply(res, 200, logJson(log_ ? log_->since(0) : std::vector<LogLine>{}));
    });
    server_->Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
        const auto status = board_.status();
        res.set_content(metricsText(status ? *status : nlohmann::json::object()),
                        "text/plain; version=0.0.4; charset=utf-8");
    });
    server_->Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
        serveEvents(req, res);
    });
    server_->Get(
        R"(/api/tiles/([^/]+)/thumbnail\.jpg)",
        [this](const httplib::Request& req, httplib::Response& res) { serveThumbnail(req, res); });
    // Last: the page's files (only those loaded at the start; no path reaches anything else).
    server_->Get(R"(/[A-Za-z0-9_.-]*)", [this](const httplib::Request& req,
                                               httplib::Response& res) { serveFile(req, res); });
}

void OperatorServer::serveEvents(const httplib::Request& req, httplib::Response& res) {
    if (++streams_ > config_.maxStreams) {
        --streams_;
        spdlog::warn("status page: {} refused an event stream: {} are open (wall.operator."
                     "maxStreams)",
                     req.remote_addr, config_.maxStreams);
        return jsonReply(res, 503, {{"error", "too many viewers: try again later"}});
    }
    struct Cursor {
        uint64_t version = 0, logSeq = 0;
        bool first = true;
    };
    auto cursor = std::make_shared<Cursor>();
    res.set_header("X-Accel-Buffering", "no"); // a reverse proxy must not hold events back
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, cursor](size_t, httplib::DataSink& sink) {
            if (!cursor->first)
                board_.waitStatus(cursor->version, std::chrono::milliseconds(1000));
            cursor->first = false;
            uint64_t version = 0;
            const auto status = board_.status(&version);
            std::string out;
            if (status && version != cursor->version)
                out += event("status", *status), cursor->version = version;
            const std::vector<LogLine> lines =
                log_ ? log_->since(cursor->logSeq) : std::vector<LogLine>{};
            if (!lines.empty())
                out += event("log", logJson(lines)), cursor->logSeq = lines.back().seq;
            if (out.empty())
                out = ": still here\n\n";
            return !board_.stopped() && sink.write(out.data(), out.size());
        },
        [this](bool) { --streams_; });
}

void OperatorServer::serveThumbnail(const httplib::Request& req, httplib::Response& res) {
    Request r;
    r.action = Action::Thumbnail;
    r.client = req.remote_addr;
    std::string error;
    if (!parseTile(req.matches[1].str(), false, r.tile, error))
        return jsonReply(res, 404, {{"error", error}});
    const Reply asked = board_.call(r, kCallTimeout);
    if (asked.status != 200)
        return jsonReply(res, asked.status, asked.body);
    ThumbnailMessage t;
    if (!board_.waitThumbnail(r.tile, asked.body.value("request", uint64_t(0)), kThumbnailTimeout,
                              t))
        return jsonReply(
            res, 504, {{"error", "tile " + std::to_string(r.tile) + " sent no thumbnail in time"}});
    Image image;
    image.width = t.width, image.height = t.height, image.channels = 3;
    image.pixels.resize(t.rgb.size());
    for (size_t i = 0; i < t.rgb.size(); ++i)
        image.pixels[i] = float(t.rgb[i]) / 255.0f;
    const std::vector<uint8_t> jpeg = encodeImage(image, "thumbnail.jpg");
    res.set_content(std::string(jpeg.begin(), jpeg.end()), "image/jpeg");
}

void OperatorServer::control(Action action, const httplib::Request& req, httplib::Response& res) {
    Request r;
    r.action = action;
    r.client = req.remote_addr;
    std::string error;
    const auto refuse = [&](int status) {
        spdlog::warn("status page: refused {} {} from {}: {}", req.method, req.path,
                     req.remote_addr, error);
        jsonReply(res, status, {{"error", error}});
    };
    if (req.matches.size() > 1 &&
        !parseTile(req.matches[1].str(), action == Action::Pattern, r.tile, error))
        return refuse(404);
    if (!parseBody(req.body, r, error))
        return refuse(400);
    const Reply reply = board_.call(std::move(r), kCallTimeout);
    jsonReply(res, reply.status, reply.body);
}

void OperatorServer::controlRoutes() {
    const auto route = [this](const char* path, Action action) {
        server_->Post(path, [this, action](const httplib::Request& req, httplib::Response& res) {
            control(action, req, res);
        });
    };
    route(R"(/api/tiles/([^/]+)/pattern)", Action::Pattern);
    route(R"(/api/tiles/([^/]+)/restart)", Action::Restart);
    route("/api/calibration/reload", Action::ReloadCalibration);
    route("/api/checkpoint", Action::Checkpoint);
    route("/api/save", Action::Save);
    route("/api/clear", Action::Clear);
    route("/api/pause", Action::Pause);
    route("/api/resume", Action::Resume);
}

} // namespace npr::op
