// TouchInput: hub events to contact tools.
#include "app/touch_input.h"

#include "canvas/canvas.h"

#include <nlohmann/json.hpp>

namespace npr {

TouchInput::TouchInput(Canvas& canvas, const input::InputConfig& config)
    : contacts_(canvas), config_(config) {}

void TouchInput::start() {
    if (!hub_)
        hub_ = std::make_unique<input::InputHub>(config_);
}

void TouchInput::fromWindow(const InputMessage& m) {
    if (!hub_)
        return; // before the first frame
    ++windowEvents_;
    const auto state = m.state == InputMessage::State::Down ? input::ContactState::Down
                       : m.state == InputMessage::State::Up ? input::ContactState::Up
                                                            : input::ContactState::Move;
    hub_->pushWindow(input::kWindowTag + (m.node & 0x7f), m.contact, state, {m.x, m.y},
                     input::monotonicMicros());
}

uint64_t TouchInput::apply(bool paused) {
    start();
    hub_->drain(events_);
    uint64_t first = 0;
    for (const input::CanvasTouch& e : events_) {
        const bool up = e.state == input::ContactState::Up;
        if (paused && !(up && down_.count(e.key))) { // frozen: only gestures going on end
            ++ignored_;
            continue;
        }
        if (up)
            down_.erase(e.key);
        else
            down_[e.key] = e.position;
        first = oldest(first, e.readMicros);
        ++applied_;
        switch (e.state) {
        case input::ContactState::Down:
            ui::routeDown(ui_, contacts_, kSource, e.key, e.position, e.user);
            if (recorder_)
                recorder_->contactDown(kSource, e.key, e.position, e.user);
            break;
        case input::ContactState::Move:
            ui::routeMove(ui_, contacts_, kSource, e.key, e.position);
            if (recorder_)
                recorder_->contactMove(kSource, e.key, e.position);
            break;
        case input::ContactState::Up:
            ui::routeUp(ui_, contacts_, kSource, e.key);
            if (recorder_)
                recorder_->contactUp(kSource, e.key);
            break;
        }
    }
    return first;
}

nlohmann::json TouchInput::statsJson() const {
    nlohmann::json sources = nlohmann::json::array();
    if (hub_)
        for (const auto& s : hub_->stats())
            sources.push_back({{"name", s.name},
                               {"frames", s.frames},
                               {"contacts", s.contacts},
                               {"failures", s.failures},
                               {"running", s.running}});
    return {{"events", applied_},
            {"windowEvents", windowEvents_},
            {"ignoredWhilePaused", ignored_},
            {"activeContacts", contacts_.activeContacts()},
            {"sources", sources}};
}

} // namespace npr

namespace npr {

nlohmann::json TouchInput::contactsJson() const {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [key, p] : down_)
        out.push_back({{"id", key & 0xffffff}, {"source", key >> 24}, {"x", p.x}, {"y", p.y}});
    return out;
}

} // namespace npr
