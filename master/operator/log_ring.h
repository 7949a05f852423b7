// The last lines of the master's log, for the status page: an spdlog sink beside the console's
// that keeps them numbered in a ring.
#pragma once

#include <spdlog/sinks/base_sink.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace npr::op {

struct LogLine {
    uint64_t seq = 0;  ///< from 1, in the order logged
    std::string time;  ///< local time of day, HH:MM:SS.mmm
    std::string level; ///< trace, debug, info, warning, error, critical
    std::string text;
};

class LogRing final : public spdlog::sinks::base_sink<std::mutex> {
  public:
    explicit LogRing(size_t capacity = 200) : capacity_(capacity) {}
    /// The lines after `seq` still held (all of them for 0), oldest first.
    std::vector<LogLine> since(uint64_t seq);

  protected:
    void sink_it_(const spdlog::details::log_msg& msg) override;
    void flush_() override {}

  private:
    size_t capacity_;
    uint64_t next_ = 1;
    std::deque<LogLine> lines_;
};

/// A ring added to the default logger's sinks (the master's whole log goes into it).
std::shared_ptr<LogRing> attachLogRing(size_t capacity = 200);

} // namespace npr::op
