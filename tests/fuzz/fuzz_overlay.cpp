// Fuzz target: the overlay decoder (the interface's shapes and labels, carried by deltas and
// snapshots). What decodes must encode to the same bytes and decode to the same overlay.
#include "protocol/overlay.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    npr::Overlay overlay, again;
    std::string error;
    if (!npr::decodeOverlay(std::span(data, size), overlay, error)) {
        if (error.empty())
            std::abort();
        return 0;
    }
    std::vector<uint8_t> bytes;
    npr::encodeOverlay(overlay, bytes);
    if (bytes.size() != size || !std::equal(bytes.begin(), bytes.end(), data))
        std::abort();
    if (!npr::decodeOverlay(bytes, again, error) || !(again == overlay))
        std::abort();
    return 0;
}
