// Where HID reports come from: a transport interface with a real device through hidapi
// (hidraw) and the replay of a hid-recorder file (`R:` descriptor, `N:` name, `I:` bus vid pid,
// `E:` timed reports), at the recorded pace or as fast as possible.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace npr::input {

class HidTransport {
  public:
    virtual ~HidTransport() = default;
    virtual const std::vector<uint8_t>& descriptor() const = 0;
    virtual std::string name() const = 0; ///< for logs and errors: the device or the file
    /// One input report into `buffer`: its size, 0 when none came within `timeoutMs`, -1 at
    /// the end (a replay finished). `seconds` is when it was read (a replay: its recorded time), or
    /// the source's clock now when nothing came. Throws InputError when the device is gone.
    virtual int read(std::span<uint8_t> buffer, int timeoutMs, double& seconds) = 0;
    /// GET_FEATURE: `buffer[0]` is the report id; the size read, or -1 when not available.
    virtual int getFeature(std::span<uint8_t> buffer) = 0;
    /// SET_FEATURE; false when it failed or is not available.
    virtual bool setFeature(std::span<const uint8_t> report) = 0;
};

// ---- recordings ----

struct HidRecording {
    std::string file;
    std::string name;
    uint16_t bus = 0, vendor = 0, product = 0;
    std::vector<uint8_t> descriptor;
    struct Event {
        double seconds;
        uint32_t offset, size; ///< into `bytes`
        uint32_t line;
    };
    std::vector<Event> events;
    std::vector<uint8_t> bytes;

    std::span<const uint8_t> report(const Event& e) const {
        return {bytes.data() + e.offset, e.size};
    }
};

/// Parses hid-recorder text; every malformed line is named (all of them, at once).
HidRecording parseHidRecording(const std::string& text, const std::string& file);
HidRecording readHidRecording(const std::string& file);

enum class ReplayPace : uint8_t { Recorded, Fast };

std::unique_ptr<HidTransport> openReplay(HidRecording recording, ReplayPace pace,
                                         bool loop = false);

// ---- devices ----

struct HidDeviceInfo {
    std::string path; ///< /dev/hidrawN
    uint16_t vendor = 0, product = 0, usagePage = 0, usage = 0;
    int interfaceNumber = -1;
    std::string manufacturer, productName, serial;
};

/// Touch screens and touch pads (usage page 0x0D, usage 0x04 or 0x05) hidapi sees.
std::vector<HidDeviceInfo> listTouchDevices();

/// "VID:PID" in hex, or a /dev/hidrawN path. Throws InputError naming the device and what to
/// check (permissions: docs/INPUT.md's udev rule) when it cannot be opened.
std::unique_ptr<HidTransport> openDevice(const std::string& spec);

/// The descriptor of a hidraw node from sysfs (hidapi 0.13 has no call for it):
/// <sysRoot>/class/hidraw/<node>/device/report_descriptor.
std::vector<uint8_t> readSysfsDescriptor(const std::string& hidrawPath,
                                         const std::string& sysRoot = "/sys");

} // namespace npr::input
