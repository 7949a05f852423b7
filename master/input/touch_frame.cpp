// Touch frames as JSON lines.
#include "input/touch_frame.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>

namespace npr::input {

const char* toString(ContactState state) {
    switch (state) {
    case ContactState::Down:
        return "down";
    case ContactState::Move:
        return "move";
    case ContactState::Up:
        return "up";
    }
    return "?";
}

const char* toString(ContactKind kind) {
    switch (kind) {
    case ContactKind::Finger:
        return "finger";
    case ContactKind::Object:
        return "object";
    case ContactKind::Blob:
        return "blob";
    }
    return "?";
}

nlohmann::ordered_json toJson(const TouchFrame& frame) {
    using json = nlohmann::ordered_json;
    json contacts = json::array();
    // Rounded so that a line reads well and two runs print the same text.
    const auto round = [](double v, double scale) { return std::round(v * scale) / scale; };
    // Logical units of a digitizer are integers and print as such.
    const auto number = [&](double v) {
        return v == std::floor(v) && std::abs(v) < 9e15 ? json(int64_t(v)) : json(round(v, 1e6));
    };
    for (const TouchContact& c : frame.contacts) {
        json j = {{"id", c.id},
                  {"x", number(c.x)},
                  {"y", number(c.y)},
                  {"nx", round(c.nx, 1e6)},
                  {"ny", round(c.ny, 1e6)},
                  {"state", toString(c.state)},
                  {"confidence", c.confidence ? 1 : 0}};
        j["pressure"] = c.pressure >= 0 ? json(round(c.pressure, 1e4)) : json(nullptr);
        j["deviceId"] = c.deviceId;
        j["kind"] = toString(c.kind);
        contacts.push_back(std::move(j));
    }
    return {{"t", round(frame.t, 1e6)}, {"contacts", std::move(contacts)}};
}

uint64_t monotonicMicros() {
    return uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count());
}

} // namespace npr::input
