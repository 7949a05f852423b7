// HID report descriptors, parsed from the bytes as the HID 1.11 specification defines them
// (device class definition, section 6.2.2): main, global and local items, push and pop, report
// ids or none, collections, usage ranges, a last usage repeated for the rest of a report count,
// logical and physical ranges, units and exponents, null state and signed fields.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr::input {

enum class ReportType : uint8_t { Input, Output, Feature };
const char* toString(ReportType type);

/// A usage with its page: page << 16 | id.
constexpr uint32_t usage(uint16_t page, uint16_t id) {
    return uint32_t(page) << 16 | id;
}

namespace usages {
inline constexpr uint32_t kPointer = usage(0x01, 0x01), kX = usage(0x01, 0x30),
                          kY = usage(0x01, 0x31);
inline constexpr uint32_t kTouchScreen = usage(0x0d, 0x04), kTouchPad = usage(0x0d, 0x05);
inline constexpr uint32_t kDeviceConfiguration = usage(0x0d, 0x0e), kFinger = usage(0x0d, 0x22);
inline constexpr uint32_t kTipPressure = usage(0x0d, 0x30), kInRange = usage(0x0d, 0x32),
                          kTipSwitch = usage(0x0d, 0x42);
inline constexpr uint32_t kConfidence = usage(0x0d, 0x47), kWidth = usage(0x0d, 0x48),
                          kHeight = usage(0x0d, 0x49);
inline constexpr uint32_t kContactId = usage(0x0d, 0x51), kInputMode = usage(0x0d, 0x52),
                          kContactCount = usage(0x0d, 0x54);
inline constexpr uint32_t kContactCountMaximum = usage(0x0d, 0x55), kScanTime = usage(0x0d, 0x56),
                          kAzimuth = usage(0x0d, 0x3f);
} // namespace usages

/// Main item data bits (HID 1.11, 6.2.2.5).
enum HidFieldFlags : uint16_t {
    kConstant = 1 << 0,
    kVariable = 1 << 1, ///< clear: an array of usage indices
    kRelative = 1 << 2,
    kNullState = 1 << 6,
};

struct HidCollection {
    uint32_t usage = 0; ///< 0: a collection without a usage
    uint8_t kind = 0;   ///< 0 physical, 1 application, 2 logical, 3 report, ...
    int32_t parent = -1;
    int32_t application = -1; ///< the enclosing application collection (itself for one)
};

/// One value of a report: a main item of Report Count n gives n fields.
struct HidField {
    ReportType type = ReportType::Input;
    uint8_t reportId = 0;
    uint16_t flags = 0;
    uint32_t usage = 0;     ///< for an array: the first usage of its range
    uint32_t bitOffset = 0; ///< from the start of the report's data (after the report id byte)
    uint16_t bitSize = 0;   ///< 1..32
    int64_t logicalMin = 0,
            logicalMax = 0; ///< a maximum is unsigned unless the minimum is negative
    int64_t physicalMin = 0, physicalMax = 0; ///< both 0: the same as the logical range
    uint32_t unit = 0;
    int8_t unitExponent = 0;
    int32_t collection = -1; ///< innermost enclosing collection

    bool isSigned() const { return logicalMin < 0; }
    bool constant() const { return flags & kConstant; }
};

struct HidReport {
    ReportType type = ReportType::Input;
    uint8_t id = 0;
    uint32_t bits = 0; ///< data bits after the report id byte
    /// Bytes as the device sends it, the id byte included when the descriptor uses ids.
    uint32_t bytes(bool withId) const { return (bits + 7) / 8 + (withId ? 1 : 0); }
};

struct HidDescriptor {
    std::vector<HidCollection> collections;
    std::vector<HidField> fields;
    std::vector<HidReport> reports; ///< in order of first appearance
    bool usesReportIds = false;

    const HidReport* report(ReportType type, uint8_t id) const;
};

/// Parses a report descriptor. Throws InputError("<source>", "byte N: problem") on anything
/// the specification does not allow or that could not describe a real device (truncated items,
/// pop without push, unbalanced collections, a report over 4096 bytes, report id 0).
HidDescriptor parseHidDescriptor(std::span<const uint8_t> bytes, const std::string& source);

/// Reads a descriptor file: the fixtures' text form (`#` comments, then hex bytes) or the raw
/// bytes as sysfs holds them (/sys/class/hidraw/hidrawN/device/report_descriptor).
std::vector<uint8_t> readDescriptorFile(const std::string& file);

/// A usage's name ("X", "Tip Switch", "Touch Screen", or "page:id" in hex) for dumps.
std::string usageName(uint32_t usage);

} // namespace npr::input
