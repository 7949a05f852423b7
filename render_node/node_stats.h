// What a node counts of its frames for its stats message (once a second to the master, which
// shows them on the status page and writes them into master-stats.json): frames presented and
// their rate, render time, input-to-present latency, the join time.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

namespace npr {

class NodeCounters {
  public:
    void rendered(double ms) { renderMs_ += ms, ++renders_; }
    /// Frame `frame` was presented at `nowMicros`; `inputMicros` (0: none) is when the master
    /// read the input it first shows.
    void presented(uint64_t frame, uint64_t inputMicros, uint64_t nowMicros) {
        if (inputMicros && nowMicros > inputMicros && latency_.size() < 600)
            latency_.push_back({frame, nowMicros - inputMicros});
        ++presented_;
        lastPresented_ = frame;
    }
    void joined(double ms) {
        if (joinMs_ < 0)
            joinMs_ = ms;
    }
    uint64_t presentedCount() const { return presented_; }

    /// The counters as JSON (with the latency pairs since the last call, then forgotten), the
    /// rate of presents and the mean render time since the last call.
    nlohmann::json take() {
        const auto now = std::chrono::steady_clock::now();
        const double seconds = std::chrono::duration<double>(now - lastTake_).count();
        nlohmann::json j = {
            {"presented", presented_},
            {"lastPresented", lastPresented_},
            {"renderMs", renders_ ? renderMs_ / double(renders_) : 0.0},
            {"fps", seconds > 0 ? double(presented_ - presentedAtTake_) / seconds : 0.0},
            {"renderMsRecent", renders_ > rendersAtTake_ ? (renderMs_ - renderMsAtTake_) /
                                                               double(renders_ - rendersAtTake_)
                                                         : 0.0},
            {"joinMs", joinMs_}};
        j["presentLatency"] = latency_; // [frame, microseconds from input read to present]
        latency_.clear();
        lastTake_ = now, presentedAtTake_ = presented_;
        rendersAtTake_ = renders_, renderMsAtTake_ = renderMs_;
        return j;
    }

  private:
    uint64_t presented_ = 0, lastPresented_ = 0, renders_ = 0;
    double renderMs_ = 0, joinMs_ = -1;
    std::vector<std::array<uint64_t, 2>> latency_;
    std::chrono::steady_clock::time_point lastTake_ = std::chrono::steady_clock::now();
    uint64_t presentedAtTake_ = 0, rendersAtTake_ = 0;
    double renderMsAtTake_ = 0;
};

} // namespace npr
