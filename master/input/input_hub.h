// The master's touch input: one thread per configured source (a HID digitizer, a recording,
// a TUIO port) reads touch frames, maps them to canvas pixels and queues them; the master's
// loop drains the queue once a frame. Windows (the master's own, and tiles' forwarded by
// their render nodes) push their mouse into the same queue. A source that fails (unplugged,
// port taken) is logged and opened again every two seconds; the others go on.
#pragma once

#include "input/input_config.h"
#include "input/touch_frame.h"

#include <glm/vec2.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace npr::input {

/// One contact event in canvas pixels. `key` is unique over every source and never reused.
struct CanvasTouch {
    uint32_t key = 0;
    ContactState state = ContactState::Move;
    glm::vec2 position{0};
    int user = 0;
    uint64_t readMicros = 0; ///< when its source read it (monotonic microseconds)
};

/// Where window contacts' keys start: 0x80 + tile (kMasterWindow for the master's own window).
inline constexpr uint32_t kWindowTag = 0x80, kMasterWindow = 0x7f;

class InputHub {
  public:
    explicit InputHub(const InputConfig& config);
    ~InputHub();
    InputHub(const InputHub&) = delete;
    InputHub& operator=(const InputHub&) = delete;

    /// A window's pointer, already in canvas pixels (`tag`: kWindowTag + tile, kMasterWindow).
    void pushWindow(uint32_t tag, uint32_t contact, ContactState state, glm::vec2 position,
                    uint64_t readMicros);
    /// Everything queued since the last call, in the order it was read (`out` is reused).
    void drain(std::vector<CanvasTouch>& out);

    struct SourceStats {
        std::string name;
        uint64_t frames = 0, contacts = 0, failures = 0;
        bool running = false;
    };
    std::vector<SourceStats> stats() const;

    /// Sensor (0..1) to canvas through a source's 3x3 map.
    static glm::vec2 map(const std::array<double, 9>& h, double nx, double ny);

  private:
    struct Source;
    void run(Source& s);
    void push(Source& s, const TouchFrame& frame);
    void releaseAll(Source& s);

    std::vector<std::unique_ptr<Source>> sources_;
    mutable std::mutex mutex_;
    std::vector<CanvasTouch> queue_;
    std::atomic<bool> stop_{false};
};

} // namespace npr::input
