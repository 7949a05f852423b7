// What a multitouch digitizer's reports hold (found in its parsed descriptor the way the
// Microsoft touchscreen requirements lay it out: finger collections of Tip Switch, Contact Id,
// X, Y, ... in the input reports of a Touch Screen or Touch Pad application, Contact Count and
// Scan Time beside them, Contact Count Maximum and Input Mode as features), and the decoder of
// one report into its contact slots.
#pragma once

#include "input/hid_descriptor.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace npr::input {

/// Indices into HidDescriptor::fields; -1: the slot has no such field.
struct TouchSlotLayout {
    int tip = -1, inRange = -1, confidence = -1, contactId = -1, x = -1, y = -1;
    int width = -1, height = -1, pressure = -1, azimuth = -1;
};

struct TouchReportLayout {
    uint8_t id = 0;
    uint32_t bytes = 0; ///< as read from the device, the id byte included when ids are used
    std::vector<TouchSlotLayout> slots;
    int contactCount = -1, scanTime = -1;
};

struct TouchLayout {
    uint32_t application = 0; ///< usages::kTouchScreen or kTouchPad
    bool usesReportIds = false;
    std::vector<TouchReportLayout> reports;
    int contactCountMaximum = -1; ///< feature field (its logical max is only an upper bound)
    int inputMode = -1;           ///< feature field of the Device Configuration collection
    /// The sensor's logical ranges, from the first slot's X and Y.
    int64_t xMin = 0, xMax = 1, yMin = 0, yMax = 1;
    int64_t pressureMax = 0; ///< 0: no Tip Pressure
    /// Scan Time: units per second (10000 for the specified 100 us) and where it wraps.
    double scanTimePerSecond = 10000;
    uint64_t scanTimeModulo = 0; ///< 0: no scan time

    const TouchReportLayout* report(uint8_t id) const;
    size_t slotsPerReport() const { return reports.empty() ? 0 : reports.front().slots.size(); }
};

/// Finds the touch layout of a descriptor. Throws InputError(source, ...) when it has no touch
/// screen or touch pad application with X and Y in its input reports.
TouchLayout findTouchLayout(const HidDescriptor& d, const std::string& source);

/// One slot of one report as the device wrote it; values are logical, not clamped (a device may
/// send ids past the Contact Id's logical maximum).
struct RawContact {
    uint32_t id = 0;
    int64_t x = 0, y = 0;
    int64_t width = -1, height = -1; ///< -1: not reported
    int64_t pressure = -1;           ///< -1: not reported
    bool tip = false, inRange = false, confidence = true;
    bool hasTip = false, hasInRange = false, hasConfidence = false;
    bool positionNull = false; ///< X or Y out of its logical range with the Null State flag set
};

struct RawReport {
    uint8_t id = 0;
    std::vector<RawContact>
        slots; ///< every slot of the report, in order (reused: no allocation per report)
    int64_t contactCount = -1; ///< -1: the report has no Contact Count
    int64_t scanTime = -1;     ///< -1: no Scan Time
};

/// Decodes one input report (the bytes as hid_read gives them). False, with the reason, for a
/// report of another collection (a mouse report id), or one shorter than its layout.
bool decodeTouchReport(const HidDescriptor& d, const TouchLayout& layout,
                       std::span<const uint8_t> bytes, RawReport& out, std::string& error);

/// A field's value from a report's data (after the id byte), sign-extended when the field is
/// signed.
int64_t extractField(const HidField& f, std::span<const uint8_t> data);

/// The JSON a `npr-input dump --hid-descriptor` prints: collections, reports, fields, the touch
/// layout.
nlohmann::json describeLayout(const HidDescriptor& d, const std::string& source);

} // namespace npr::input
