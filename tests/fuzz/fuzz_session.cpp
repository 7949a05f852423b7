// Fuzz target: session JSON validation. Anything but a Session or an InputError is a bug.
#include "core/error.h"
#include "session/session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const npr::Session s = npr::parseSession(
            std::string(reinterpret_cast<const char*>(data), size), "fuzz/session.json");
        (void)s;
    } catch (const npr::InputError&) {
    }
    return 0;
}
