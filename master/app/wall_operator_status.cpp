// The status the wall master publishes to its status page (the schema: docs/OPERATOR.md).
#include "app/touch_input.h"
#include "app/wall_operator.h"
#include "broadcast/broadcaster.h"
#include "canvas/canvas.h"
#include "journal/journal.h"

namespace npr {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

namespace {

json field(const json& stats, const char* key) {
    return stats.is_object() && stats.contains(key) ? stats[key] : json();
}

} // namespace

json WallOperator::tiles() {
    json tiles = p_.broadcaster.tileStatus();
    const auto now = Clock::now();
    for (json& t : tiles) {
        const int id = t["id"].get<int>();
        const json stats = t.contains("stats") ? t["stats"] : json();
        t.erase("stats");
        // The node's own numbers (once a second) beside what the master saw of it.
        for (const char* key : {"fps", "resyncs", "presented", "calibration", "swapSync",
                                "primitivesHeld", "regionsHeld", "malformed"})
            t[key] = field(stats, key);
        const json recent = field(stats, "renderMsRecent");
        t["renderMs"] =
            recent.is_number() && recent.get<double>() > 0 ? recent : field(stats, "renderMs");
        t["snapshots"] = field(stats, "snapshots");
        t["pattern"] = patterns_.count(id) && !patterns_[id].empty() ? json(patterns_[id])
                                                                     : field(stats, "pattern");
        if (t["state"] == "dropped" || t["state"] == "not joined")
            t["fps"] = 0.0;
        const uint64_t sent = t.value("bytesSent", uint64_t(0));
        auto& [before, at] = sent_[id];
        const double seconds = std::chrono::duration<double>(now - at).count();
        if (at != Clock::time_point{} && seconds >= 0.9) {
            bytesPerSecond_[id] = double(sent >= before ? sent - before : 0) / seconds;
            before = sent, at = now;
        } else if (at == Clock::time_point{}) {
            before = sent, at = now;
        }
        t["bytesPerSecond"] = bytesPerSecond_.count(id) ? json(bytesPerSecond_[id]) : json();
    }
    return tiles;
}

json WallOperator::journalStatus() {
    if (!p_.journal)
        return nullptr;
    const fs::path& dir = p_.journal->dir();
    const auto now = Clock::now();
    if (now - journalMeasured_ > std::chrono::seconds(10)) { // a walk of the folder: not often
        journalUsed_ = 0;
        std::error_code ec;
        for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
             it.increment(ec))
            if (it->is_regular_file(ec))
                journalUsed_ += it->file_size(ec);
        journalMeasured_ = now;
    }
    std::error_code ec;
    const fs::space_info space = fs::space(dir, ec);
    return {{"dir", dir.string()},
            {"lastCheckpointAgeSeconds", p_.journal->secondsSinceCheckpoint()},
            {"usedBytes", journalUsed_},
            {"freeBytes", ec ? json() : json(space.available)}};
}

json WallOperator::status() {
    size_t primitives = 0;
    for (const auto& layer : p_.canvas.layers())
        primitives += layer->primitives.liveCount();
    const json master = {
        {"frame", p_.canvas.frame()},
        {"rate", p_.wall.rate},
        {"fps", paused_ ? 0.0 : fps_},
        {"stepMs", stepMs_},
        {"primitives", primitives},
        {"layers", p_.canvas.layers().size()},
        {"uptimeSeconds", std::chrono::duration<double>(Clock::now() - started_).count()},
        {"paused", paused_},
        {"barrierTimeouts", p_.broadcaster.barrierTimeouts()},
        {"snapshots", p_.broadcaster.snapshotsSent()},
        {"liveNodes", p_.broadcaster.liveNodes()}};
    const json latency = p_.broadcaster.latencyJson(600); // the last 600 frames with input
    json input = {
        {"sources", p_.touch.statsJson()["sources"]},
        {"contacts", p_.touch.contactsJson()},
        {"inputToPresentMs",
         {{"p50", latency["p50"]}, {"p99", latency["p99"]}, {"frames", latency["frames"]}}}};
    json actions = json::array();
    for (const json& a : actions_)
        actions.push_back(a);
    return {{"version", NPR_VERSION},
            {"time", utcNow()},
            {"frame", p_.canvas.frame()},
            {"paused", paused_},
            {"canvas", {{"width", p_.wall.canvasWidth}, {"height", p_.wall.canvasHeight}}},
            {"tiles", tiles()},
            {"master", master},
            {"input", input},
            {"journal", journalStatus()},
            {"actions", actions}};
}

} // namespace npr
