// A HID digitizer as a source of touch frames: transport -> descriptor -> report decoder ->
// frame assembler -> contact tracker. Set up as Windows does a touch screen: Contact Count
// Maximum read with GET_FEATURE, Input Mode set to multi-input when the device has it.
#pragma once

#include "input/hid_frames.h"
#include "input/hid_transport.h"

#include <functional>
#include <memory>

namespace npr::input {

struct HidSourceOptions {
    TrackerOptions tracker;
    bool setInputMode = true;
};

class HidTouchReader {
  public:
    /// Throws InputError naming the device or file when its descriptor is not a digitizer's.
    HidTouchReader(std::unique_ptr<HidTransport> transport, HidSourceOptions options);

    using OnFrame = std::function<void(const TouchFrame&)>;
    /// Reads what is there within `timeoutMs` and hands on every finished touch frame (frames
    /// with no contact are not handed on). False once the source has ended (every contact
    /// still down is released first).
    bool poll(int timeoutMs, const OnFrame& onFrame);

    const HidDescriptor& descriptor() const { return descriptor_; }
    const TouchLayout& layout() const { return layout_; }
    HidTransport& transport() { return *transport_; }
    /// From GET_FEATURE, else the descriptor's logical maximum (only an upper bound); -1: none.
    int contactCountMaximum() const { return contactCountMaximum_; }
    uint64_t reports() const { return reports_; }
    uint64_t rejected() const { return rejected_; } ///< short or foreign reports

  private:
    void emit(const OnFrame& onFrame, const TouchFrame& frame);
    void setUp();

    std::unique_ptr<HidTransport> transport_;
    HidDescriptor descriptor_;
    TouchLayout layout_;
    FrameAssembler assembler_;
    ContactTracker tracker_;
    HidSourceOptions options_;
    RawReport report_;
    TouchFrame frame_;
    std::vector<uint8_t> buffer_;
    int contactCountMaximum_ = -1;
    uint64_t reports_ = 0, rejected_ = 0;
    uint64_t readMicros_ = 0;
    double lastSeconds_ = 0;
    bool ended_ = false;
};

} // namespace npr::input
