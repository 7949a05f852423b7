// Fuzz target: HID report descriptors, then the rest of the input as reports of the layout
// they describe (through decoder, frame assembler and tracker). The first two bytes are the
// descriptor's length.
#include "core/error.h"
#include "input/hid_frames.h"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace npr::input;
    if (size < 2)
        return 0;
    const size_t length = std::min<size_t>(size - 2, size_t(data[0]) | size_t(data[1]) << 8);
    const std::span<const uint8_t> descriptor(data + 2, length),
        reports(data + 2 + length, size - 2 - length);
    try {
        const HidDescriptor d = parseHidDescriptor(descriptor, "fuzz");
        for (const HidField& f : d.fields)
            if (f.bitSize == 0 || f.bitSize > 256)
                std::abort();
        (void)describeLayout(d, "fuzz").dump();
        const TouchLayout layout = findTouchLayout(d, "fuzz");
        FrameAssembler assembler(layout);
        TrackerOptions options;
        options.filter = true;
        ContactTracker tracker(layout, options);
        RawReport r;
        TouchFrame out;
        std::string error;
        // Reports of the layout's first size, one after another.
        const size_t step = std::max<size_t>(1, layout.reports.front().bytes);
        double t = 0;
        for (size_t at = 0; at < reports.size(); at += step, t += 0.008) {
            if (!decodeTouchReport(
                    d, layout, reports.subspan(at, std::min(step, reports.size() - at)), r, error))
                continue;
            assembler.add(r, t, [&](const AssembledFrame& f) {
                tracker.update(f, out);
                for (const TouchContact& c : out.contacts)
                    if (!(c.nx >= 0 && c.nx <= 1 && c.ny >= 0 && c.ny <= 1))
                        std::abort();
            });
        }
        assembler.flush([&](const AssembledFrame& f) { tracker.update(f, out); });
        tracker.expire(1e9, out);
        if (tracker.active() != 0)
            std::abort();
    } catch (const npr::InputError&) {
    }
    return 0;
}
