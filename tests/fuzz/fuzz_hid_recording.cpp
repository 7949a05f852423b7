// Fuzz target: hid-recorder text (R:, N:, I:, E: lines), replayed as fast as it goes through
// the whole reader when it parses.
#include "core/error.h"
#include "input/hid_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace npr::input;
    try {
        HidRecording r =
            parseHidRecording(std::string(reinterpret_cast<const char*>(data), size), "fuzz.hid");
        for (const auto& e : r.events)
            if (size_t(e.offset) + e.size > r.bytes.size())
                std::abort();
        HidTouchReader reader(openReplay(std::move(r), ReplayPace::Fast), {});
        int frames = 0;
        while (reader.poll(0, [&](const TouchFrame&) { ++frames; })) {
        }
    } catch (const npr::InputError&) {
    }
    return 0;
}
