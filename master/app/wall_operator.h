// The status page in the wall master (docs/OPERATOR.md): the HTTP server of master/operator,
// the status the frame loop publishes to it four times a second (tiles, master, input,
// journal, the operator's last actions) and the requests it carries out between frames: set-up
// patterns, calibration reload, checkpoint, save, clear, pause and resume, a node's restart,
// thumbnails. Every action is logged and journaled (operator.jsonl in the journal folder).
#pragma once

#include "operator/log_ring.h"
#include "operator/operator_board.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace npr {

class Canvas;
class Journal;
class TouchInput;
class WallBroadcaster;
struct DesktopConfig;
struct WallConfig;
namespace ui {
class Interface;
}
namespace op {
class OperatorServer;
}

/// The wall clock in UTC, ISO 8601 by default (the status's and the operator log's times).
std::string utcNow(const char* format = "%Y-%m-%dT%H:%M:%SZ");

class WallOperator {
  public:
    struct Parts {
        const WallConfig& wall;
        const DesktopConfig& desktop; ///< the fresh canvas a clear starts
        Canvas& canvas;
        WallBroadcaster& broadcaster;
        TouchInput& touch;
        Journal* journal; ///< nullptr without one
    };
    /// Starts the server unless wall.operator is off. An address that cannot be bound is
    /// logged and the wall runs without its page; a bad token file is an InputError.
    WallOperator(Parts parts, std::shared_ptr<op::LogRing> log);
    ~WallOperator();

    /// Between frames: carries out the requests that came, publishes the status when due.
    void serve();
    /// The frame loop's measures, for the status: one step took `stepMs`.
    void stepped(double stepMs);
    bool paused() const { return paused_; }

  private:
    op::Reply carryOut(const op::Request& r);
    op::Reply toTiles(const op::Request& r);
    op::Reply save(const char* why, bool history, nlohmann::json& saved);
    op::Reply clear(const op::Request& r);
    void record(const op::Request& r, const op::Reply& reply);
    nlohmann::json status();
    nlohmann::json tiles();
    nlohmann::json journalStatus();

    Parts p_;
    std::shared_ptr<op::LogRing> log_;
    op::OperatorBoard board_;
    std::unique_ptr<op::OperatorServer> server_;
    bool paused_ = false;
    std::chrono::steady_clock::time_point started_, lastStatus_{};
    std::chrono::steady_clock::time_point rateFrom_;
    uint64_t rateFrames_ = 0, stepped_ = 0;
    double stepMs_ = 0, fps_ = 0;
    /// Per tile: bytes sent at the last status and when, for bytes per second.
    std::map<int, std::pair<uint64_t, std::chrono::steady_clock::time_point>> sent_;
    std::map<int, double> bytesPerSecond_;
    std::map<int, std::string> patterns_; ///< what the page last asked each tile to show
    std::deque<nlohmann::json> actions_;  ///< the last 20
    uint64_t journalUsed_ = 0;
    std::chrono::steady_clock::time_point journalMeasured_{};
};

} // namespace npr
