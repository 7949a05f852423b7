// Fuzz target: OSC packets (liblo's parser) into the TUIO decoder, as if they came over UDP.
#include "input/tuio.h"

#include <memory>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace npr::input;
    static auto receiver =
        std::make_unique<TuioReceiver>(0); // any free port; nothing is sent to it
    receiver->dispatch(std::span(data, size), [](const TouchFrame& f) {
        for (const TouchContact& c : f.contacts)
            if (!(c.nx >= 0 && c.nx <= 1 && c.ny >= 0 && c.ny <= 1))
                std::abort();
    });
    return 0;
}
