// The status page's HTTP server (cpp-httplib) in the master: the page's files, the JSON API,
// the event stream and /metrics (docs/OPERATOR.md). Its threads never touch the canvas:
// everything goes through the OperatorBoard, whose requests the frame loop carries out.
#pragma once

#include "operator/log_ring.h"
#include "operator/operator_board.h"
#include "wall/wall_config.h"

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

namespace httplib {
class Server;
struct Request;
struct Response;
} // namespace httplib

namespace npr::op {

/// Where the page's files are: the config's webDir, else installed beside the programs
/// (bin/../share/npr-wall/web), else the source tree's web/operator.
std::filesystem::path findWebDir(const OperatorConfig& config);

class OperatorServer {
  public:
    /// Binds `config.host:config.port` (port 0: any free one) and starts serving. InputError
    /// when the address cannot be bound; the token must not be empty.
    OperatorServer(const OperatorConfig& config, std::string token, OperatorBoard& board,
                   std::shared_ptr<LogRing> log);
    ~OperatorServer(); ///< stops the server and its threads
    OperatorServer(const OperatorServer&) = delete;
    OperatorServer& operator=(const OperatorServer&) = delete;

    int port() const { return port_; }
    /// http://host:port/ (the address a browser on this machine opens).
    std::string url() const;

  private:
    struct File {
        std::string type, bytes;
    };
    void loadFiles(const std::filesystem::path& dir);
    void routes();
    void controlRoutes();
    bool authorised(const httplib::Request& req) const;
    void serveFile(const httplib::Request& req, httplib::Response& res) const;
    void serveEvents(const httplib::Request& req, httplib::Response& res);
    void serveThumbnail(const httplib::Request& req, httplib::Response& res);
    void control(Action action, const httplib::Request& req, httplib::Response& res);

    OperatorConfig config_;
    std::string token_;
    OperatorBoard& board_;
    std::shared_ptr<LogRing> log_;
    std::unique_ptr<httplib::Server> server_;
    std::map<std::string, File> files_; ///< by request path: nothing else is served
    std::atomic<int> streams_{0};
    int port_ = 0;
    std::thread thread_;
};

} // namespace npr::op
