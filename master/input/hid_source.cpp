// The HID touch reader.
#include "input/hid_source.h"

#include "core/error.h"

#include <spdlog/spdlog.h>

#include <limits>

namespace npr::input {

namespace {

HidDescriptor parseFrom(const HidTransport& t) {
    return parseHidDescriptor(t.descriptor(), t.name());
}

/// Writes `value` into a field of a report buffer (data after the id byte).
void storeField(const HidField& f, std::span<uint8_t> data, uint32_t value) {
    for (uint32_t bit = 0; bit < f.bitSize && bit < 32; ++bit) {
        const uint32_t at = f.bitOffset + bit;
        if (at / 8 >= data.size())
            return;
        uint8_t& b = data[at / 8];
        b = uint8_t((b & ~(1u << (at % 8))) | (((value >> bit) & 1u) << (at % 8)));
    }
}

} // namespace

HidTouchReader::HidTouchReader(std::unique_ptr<HidTransport> transport, HidSourceOptions options)
    : transport_(std::move(transport)), descriptor_(parseFrom(*transport_)),
      layout_(findTouchLayout(descriptor_, transport_->name())), assembler_(layout_),
      tracker_(layout_, options.tracker), options_(options) {
    uint32_t largest = 64;
    for (const HidReport& r : descriptor_.reports)
        largest = std::max(largest, r.bytes(descriptor_.usesReportIds));
    buffer_.resize(largest);
    setUp();
}

void HidTouchReader::setUp() {
    if (layout_.contactCountMaximum >= 0) {
        const HidField& f = descriptor_.fields[size_t(layout_.contactCountMaximum)];
        contactCountMaximum_ = int(std::min<int64_t>(f.logicalMax, 255));
        const HidReport* r = descriptor_.report(ReportType::Feature, f.reportId);
        std::vector<uint8_t> feature(r ? r->bytes(true) : 2, 0);
        feature[0] = f.reportId;
        const int n = transport_->getFeature(feature);
        if (n > 0) {
            // hidapi returns the report id in byte 0 either way.
            const int64_t v =
                extractField(f, std::span<const uint8_t>(feature).subspan(1, size_t(n) - 1));
            if (v > 0)
                contactCountMaximum_ = int(v);
        }
        spdlog::info("{}: up to {} contacts{}", transport_->name(), contactCountMaximum_,
                     n > 0 ? " (Contact Count Maximum from the device)"
                           : " (the descriptor's bound; the device did not answer GET_FEATURE)");
    }
    if (options_.setInputMode && layout_.inputMode >= 0) {
        const HidField& f = descriptor_.fields[size_t(layout_.inputMode)];
        const HidReport* r = descriptor_.report(ReportType::Feature, f.reportId);
        std::vector<uint8_t> feature(r ? r->bytes(true) : 2, 0);
        feature[0] = f.reportId;
        // Keep the other fields of the report (Device Index) as the device has them.
        if (transport_->getFeature(feature) <= 0)
            std::fill(feature.begin() + 1, feature.end(), uint8_t(0)), feature[0] = f.reportId;
        storeField(f, std::span<uint8_t>(feature).subspan(1),
                   2); // 2: multiple-input (touch screen) mode
        if (!transport_->setFeature(feature))
            spdlog::warn("{}: setting Input Mode to multi-input failed (it may already be set)",
                         transport_->name());
    }
}

void HidTouchReader::emit(const OnFrame& onFrame, const TouchFrame& frame) {
    if (frame.contacts.empty())
        return;
    frame_.readMicros = readMicros_;
    onFrame(frame);
}

bool HidTouchReader::poll(int timeoutMs, const OnFrame& onFrame) {
    if (ended_)
        return false;
    double seconds = 0;
    const int n = transport_->read(buffer_, timeoutMs, seconds);
    const auto deliver = [&](const AssembledFrame& f) {
        tracker_.update(f, frame_);
        emit(onFrame, frame_);
    };
    if (n <= 0) {
        assembler_.flush(deliver);
        if (n < 0) {
            ended_ = true;
            readMicros_ = monotonicMicros();
            if (tracker_.expire(std::numeric_limits<double>::infinity(), frame_))
                frame_.t = lastSeconds_, emit(onFrame, frame_);
            return false;
        }
        // Silence: contacts whose release never came are lifted after the timeout.
        readMicros_ = monotonicMicros();
        if (tracker_.expire(std::max(seconds, lastSeconds_), frame_))
            emit(onFrame, frame_);
        return true;
    }
    readMicros_ = monotonicMicros();
    lastSeconds_ = seconds;
    ++reports_;
    std::string error;
    if (!decodeTouchReport(descriptor_, layout_,
                           std::span<const uint8_t>(buffer_.data(), size_t(n)), report_, error)) {
        // Reports of the device's other collections (its mouse) are expected; short ones are not.
        if (error.find("not a touch report") == std::string::npos && rejected_ < 20)
            spdlog::warn("{}: {}", transport_->name(), error);
        ++rejected_;
        return true;
    }
    assembler_.add(report_, seconds, deliver);
    return true;
}

} // namespace npr::input
