// A touch frame: what every input source (HID digitizer, TUIO, a window's mouse) hands the
// master, and what `npr-input dump` prints as one JSON line.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <vector>

namespace npr::input {

enum class ContactState : uint8_t { Down, Move, Up };
const char* toString(ContactState state);

/// A finger (HID contacts, TUIO cursors and pointers), a tangible object (TUIO 2Dobj, tok) or
/// an untracked blob (TUIO 2Dblb, bnd).
enum class ContactKind : uint8_t { Finger, Object, Blob };
const char* toString(ContactKind kind);

struct TouchContact {
    uint32_t id = 0;       ///< stable for one touch, never reused by its source
    uint32_t deviceId = 0; ///< what the device called it (devices reuse ids)
    double x = 0, y = 0;   ///< the device's logical units (TUIO: 0..1)
    float nx = 0, ny = 0;  ///< 0..1 across the sensor, y down
    ContactState state = ContactState::Move;
    bool confidence = true; ///< false: the device thinks it is a palm
    float pressure = -1;    ///< 0..1; negative: not reported
    ContactKind kind = ContactKind::Finger;
};

struct TouchFrame {
    double t = 0;            ///< seconds on the source's clock (a recording's own time)
    uint64_t readMicros = 0; ///< when it was read, the master's monotonic clock in microseconds
    std::vector<TouchContact> contacts;
};

/// {"t": seconds, "contacts": [{"id", "x", "y", "nx", "ny", "state", "confidence", "pressure",
/// "deviceId", "kind"}]}
nlohmann::ordered_json toJson(const TouchFrame& frame);

/// The monotonic clock every stamp uses (CLOCK_MONOTONIC: the same for every process of a machine).
uint64_t monotonicMicros();

} // namespace npr::input
