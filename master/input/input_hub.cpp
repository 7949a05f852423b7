// The input hub's source threads.
#include "input/input_hub.h"

#include "core/error.h"
#include "input/hid_source.h"
#include "input/tuio.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace npr::input {

struct InputHub::Source {
    SourceConfig config;
    uint32_t tag = 0; ///< the top byte of its keys
    std::string name;
    std::thread thread;
    std::atomic<uint64_t> frames{0}, contacts{0}, failures{0};
    std::atomic<bool> running{false};
    std::vector<CanvasTouch> down; ///< its contacts down now (under the hub's mutex)
};

glm::vec2 InputHub::map(const std::array<double, 9>& h, double nx, double ny) {
    const double x = h[0] * nx + h[1] * ny + h[2], y = h[3] * nx + h[4] * ny + h[5],
                 w = h[6] * nx + h[7] * ny + h[8];
    if (!(std::abs(w) > 1e-12))
        return {float(x), float(y)};
    return {float(x / w), float(y / w)};
}

InputHub::InputHub(const InputConfig& config) {
    uint32_t tag = 1;
    for (const SourceConfig& c : config.sources) {
        auto s = std::make_unique<Source>();
        s->config = c;
        s->tag = tag++;
        s->name = std::string(toString(c.type)) + " " +
                  (c.type == SourceType::Tuio  ? "UDP port " + std::to_string(c.port)
                   : c.type == SourceType::Hid ? c.device
                                               : c.file.string());
        sources_.push_back(std::move(s));
    }
    for (auto& s : sources_)
        s->thread = std::thread([this, src = s.get()] { run(*src); });
}

InputHub::~InputHub() {
    stop_ = true;
    for (auto& s : sources_)
        if (s->thread.joinable())
            s->thread.join();
}

void InputHub::push(Source& s, const TouchFrame& frame) {
    ++s.frames;
    std::lock_guard lock(mutex_);
    for (const TouchContact& c : frame.contacts) {
        if (c.kind != ContactKind::Finger && !s.config.objects)
            continue;
        ++s.contacts;
        const CanvasTouch t{s.tag << 24 | (c.id & 0xffffffu), c.state,
                            map(s.config.toCanvas, c.nx, c.ny), s.config.user, frame.readMicros};
        queue_.push_back(t);
        auto it = std::find_if(s.down.begin(), s.down.end(),
                               [&](const CanvasTouch& d) { return d.key == t.key; });
        if (t.state == ContactState::Up) {
            if (it != s.down.end())
                s.down.erase(it);
        } else if (it == s.down.end()) {
            s.down.push_back(t);
        } else {
            *it = t;
        }
    }
}

void InputHub::releaseAll(Source& s) {
    std::lock_guard lock(mutex_);
    for (CanvasTouch t :
         s.down) { // a source that failed mid-stroke: its strokes end where they were
        t.state = ContactState::Up;
        t.readMicros = monotonicMicros();
        queue_.push_back(t);
    }
    s.down.clear();
}

void InputHub::pushWindow(uint32_t tag, uint32_t contact, ContactState state, glm::vec2 position,
                          uint64_t readMicros) {
    std::lock_guard lock(mutex_);
    queue_.push_back({tag << 24 | (contact & 0xffffffu), state, position, 0, readMicros});
}

void InputHub::drain(std::vector<CanvasTouch>& out) {
    out.clear();
    std::lock_guard lock(mutex_);
    out.swap(queue_);
}

void InputHub::run(Source& s) {
    const auto onFrame = [&](const TouchFrame& f) { push(s, f); };
    bool reported = false;
    while (!stop_) {
        try {
            if (s.config.type == SourceType::Tuio) {
                TuioReceiver receiver(s.config.port);
                spdlog::info("input: {} listening", s.name);
                s.running = true, reported = false;
                while (!stop_)
                    receiver.poll(20, onFrame);
            } else {
                HidSourceOptions o;
                o.setInputMode = s.config.setInputMode;
                o.tracker.filter = s.config.filter;
                o.tracker.dropPalms = !s.config.keepPalms;
                o.tracker.releaseTimeout = s.config.releaseTimeout;
                std::unique_ptr<HidTransport> t =
                    s.config.type == SourceType::Hid
                        ? openDevice(s.config.device)
                        : openReplay(readHidRecording(s.config.file.string()),
                                     s.config.fast ? ReplayPace::Fast : ReplayPace::Recorded,
                                     s.config.loop);
                HidTouchReader reader(std::move(t), o);
                spdlog::info("input: {} ({} contacts a report, mapped to the {})", s.name,
                             reader.layout().slotsPerReport(), s.config.mapName);
                s.running = true, reported = false;
                while (!stop_ && reader.poll(20, onFrame)) {
                }
                if (s.config.type == SourceType::HidReplay && !stop_) {
                    spdlog::info("input: {} played to its end", s.name);
                    s.running = false;
                    return;
                }
            }
        } catch (const std::exception& e) {
            ++s.failures;
            s.running = false;
            releaseAll(s);
            if (!reported)
                spdlog::error("input: {}: {} (trying again every 2 s)", s.name, e.what());
            reported = true;
            for (int i = 0; i < 100 && !stop_; ++i)
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    s.running = false;
}

std::vector<InputHub::SourceStats> InputHub::stats() const {
    std::vector<SourceStats> out;
    for (const auto& s : sources_)
        out.push_back({s->name, s->frames, s->contacts, s->failures, s->running});
    return out;
}

} // namespace npr::input
