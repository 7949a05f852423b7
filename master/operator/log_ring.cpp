// The log ring.
#include "operator/log_ring.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>

namespace npr::op {

namespace {

const char* levelName(spdlog::level::level_enum level) {
    switch (level) {
    case spdlog::level::trace:
        return "trace";
    case spdlog::level::debug:
        return "debug";
    case spdlog::level::warn:
        return "warning";
    case spdlog::level::err:
        return "error";
    case spdlog::level::critical:
        return "critical";
    default:
        return "info";
    }
}

std::string timeOfDay(spdlog::log_clock::time_point t) {
    const std::time_t seconds = spdlog::log_clock::to_time_t(t);
    std::tm local{};
    localtime_r(&seconds, &local);
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
    char text[16];
    std::snprintf(text, sizeof text, "%02d:%02d:%02d.%03d", local.tm_hour, local.tm_min,
                  local.tm_sec, int(ms));
    return text;
}

} // namespace

void LogRing::sink_it_(const spdlog::details::log_msg& msg) {
    LogLine line;
    line.seq = next_++;
    line.time = timeOfDay(msg.time);
    line.level = levelName(msg.level);
    line.text.assign(msg.payload.data(), msg.payload.size());
    lines_.push_back(std::move(line));
    while (lines_.size() > capacity_)
        lines_.pop_front();
}

std::vector<LogLine> LogRing::since(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<LogLine> out;
    for (const LogLine& l : lines_)
        if (l.seq > seq)
            out.push_back(l);
    return out;
}

std::shared_ptr<LogRing> attachLogRing(size_t capacity) {
    auto ring = std::make_shared<LogRing>(capacity);
    spdlog::default_logger()->sinks().push_back(ring);
    return ring;
}

} // namespace npr::op
