// Bodies, paths and metrics of the status page's API.
#include "operator/operator_api.h"

#include "protocol/operator_messages.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

namespace npr::op {

using nlohmann::json;

bool parseTile(std::string_view text, bool allowAll, int& tile, std::string& error) {
    if (allowAll && text == "all") {
        tile = kAllTiles;
        return true;
    }
    int id = -1;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty() || id < 0 ||
        id > 1023) {
        error = std::string("\"") + std::string(text.substr(0, 20)) + "\" is not a tile id" +
                (allowAll ? " or all" : "");
        return false;
    }
    tile = id;
    return true;
}

namespace {

bool onlyKeys(const json& body, std::initializer_list<const char*> keys, std::string& error) {
    for (const auto& [key, value] : body.items()) {
        bool known = false;
        for (const char* k : keys)
            known = known || key == k;
        if (!known) {
            error = "unknown key \"" + key.substr(0, 40) + "\" in the request";
            return false;
        }
    }
    return true;
}

bool patternBody(const json& body, Request& r, std::string& error) {
    if (!onlyKeys(body, {"pattern"}, error))
        return false;
    if (!body.contains("pattern") || !body["pattern"].is_string())
        return error = "the request needs {\"pattern\": \"grid\"} (or white, ramps, gray:N, off)",
               false;
    r.pattern = body["pattern"].get<std::string>();
    return r.pattern == "off" || checkSetupPattern(r.pattern, error);
}

bool clearBody(const json& body, Request& r, std::string& error) {
    if (!onlyKeys(body, {"confirm", "history"}, error))
        return false;
    if (!body.contains("confirm") || body["confirm"] != true)
        return error = "clearing the canvas needs {\"confirm\": true}", false;
    if (body.contains("history") && !body["history"].is_boolean())
        return error = "history must be true or false", false;
    r.history = body.value("history", false);
    return true;
}

} // namespace

bool parseBody(std::string_view text, Request& r, std::string& error) {
    if (text.size() > kMaxBody)
        return error = "the request body is larger than " + std::to_string(kMaxBody) + " bytes",
               false;
    json body = json::object();
    if (text.find_first_not_of(" \t\r\n") != std::string_view::npos) {
        body = json::parse(text.begin(), text.end(), nullptr, false);
        if (body.is_discarded())
            return error = "the request body is not JSON", false;
    }
    if (!body.is_object())
        return error = "the request body must be a JSON object", false;
    switch (r.action) {
    case Action::Pattern:
        return patternBody(body, r, error);
    case Action::Clear:
        return clearBody(body, r, error);
    default:
        return onlyKeys(body, {}, error);
    }
}

namespace {

/// One metric family: HELP, TYPE and its samples.
class Family {
  public:
    Family(std::ostringstream& out, const char* name, const char* type, const char* help)
        : out_(out), name_(name) {
        out_ << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
    }
    void sample(const json& value, const std::string& labels = {}) {
        if (!value.is_number() && !value.is_boolean())
            return; // unknown yet: no sample
        const double v = value.is_boolean() ? double(value.get<bool>()) : value.get<double>();
        if (!std::isfinite(v))
            return;
        out_ << name_ << (labels.empty() ? "" : "{" + labels + "}") << " " << v << "\n";
    }

  private:
    std::ostringstream& out_;
    const char* name_;
};

const json& at(const json& j, const char* key) {
    static const json null;
    return j.is_object() && j.contains(key) ? j[key] : null;
}

void tileMetrics(std::ostringstream& out, const json& tiles) {
    struct Metric {
        const char *name, *type, *help, *key;
    };
    static const Metric metrics[] = {
        {"npr_tile_presented_frames_total", "counter", "Frames the tile presented.", "presented"},
        {"npr_tile_degraded_total", "counter", "Times the tile was degraded (left the barrier).",
         "degradedCount"},
        {"npr_tile_render_ms", "gauge", "The tile's mean render time, milliseconds.", "renderMs"},
        {"npr_tile_barrier_wait_ms", "gauge",
         "Time from the master's publish to the tile's READY, milliseconds.", "barrierWaitMs"},
        {"npr_tile_bytes_total", "counter", "Bytes the master sent the tile.", "bytesSent"},
        {"npr_tile_fps", "gauge", "Frames the tile presented per second.", "fps"},
        {"npr_tile_resyncs_total", "counter", "Times the tile resynchronised.", "resyncs"},
    };
    for (const Metric& m : metrics) {
        Family f(out, m.name, m.type, m.help);
        for (const json& t : tiles)
            f.sample(at(t, m.key), "tile=\"" + std::to_string(at(t, "id").get<int>()) + "\"");
    }
    Family up(out, "npr_tile_up", "gauge", "1 when the tile is live or degraded, else 0.");
    for (const json& t : tiles) {
        const std::string state =
            at(t, "state").is_string() ? at(t, "state").get<std::string>() : "";
        up.sample(state == "live" || state == "degraded",
                  "tile=\"" + std::to_string(at(t, "id").get<int>()) + "\"");
    }
}

} // namespace

std::string metricsText(const json& status) {
    std::ostringstream out;
    out.precision(10);
    const json& master = at(status, "master");
    Family(out, "npr_master_frame", "counter", "The canvas's frame.").sample(at(master, "frame"));
    Family(out, "npr_master_step_ms", "gauge", "The canvas step's time, milliseconds.")
        .sample(at(master, "stepMs"));
    Family(out, "npr_master_fps", "gauge", "Frames the master stepped per second.")
        .sample(at(master, "fps"));
    Family(out, "npr_master_primitives", "gauge", "Primitives on the canvas.")
        .sample(at(master, "primitives"));
    Family(out, "npr_master_layers", "gauge", "Layers on the canvas.").sample(at(master, "layers"));
    Family(out, "npr_master_paused", "gauge", "1 while the canvas is paused.")
        .sample(at(status, "paused"));
    Family(out, "npr_master_barrier_timeouts_total", "counter", "Barriers that timed out.")
        .sample(at(master, "barrierTimeouts"));
    const json& latency = at(at(status, "input"), "inputToPresentMs");
    Family q(out, "npr_input_to_present_ms", "gauge",
             "Input read to present on the slowest tile, milliseconds, over recent frames.");
    q.sample(at(latency, "p50"), "quantile=\"0.5\"");
    q.sample(at(latency, "p99"), "quantile=\"0.99\"");
    Family(out, "npr_input_contacts", "gauge", "Contacts down on the canvas now.")
        .sample(json(at(at(status, "input"), "contacts").size()));
    const json& journal = at(status, "journal");
    Family(out, "npr_journal_checkpoint_age_seconds", "gauge",
           "Age of the journal's last checkpoint.")
        .sample(at(journal, "lastCheckpointAgeSeconds"));
    Family(out, "npr_journal_free_bytes", "gauge", "Free space on the journal's disk.")
        .sample(at(journal, "freeBytes"));
    Family(out, "npr_journal_used_bytes", "gauge", "Bytes the journal's folder holds.")
        .sample(at(journal, "usedBytes"));
    tileMetrics(out, at(status, "tiles").is_array() ? at(status, "tiles") : json::array());
    return out.str();
}

} // namespace npr::op
