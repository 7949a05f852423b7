// Fuzz target: the binary line table decoder (saved documents' lines).
#include "primitives/line_table.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<npr::Line> out;
    std::string error;
    const bool ok = npr::decodeLineTable({data, size}, out, error);
    if (!ok && (!out.empty() || error.empty()))
        std::abort(); // a failed decode says why and leaves nothing behind
    if (ok) {
        // What decodes must encode back to the same bytes.
        const auto again = npr::encodeLineTable(out);
        if (again.size() != size || !std::equal(again.begin(), again.end(), data))
            std::abort();
    }
    return 0;
}
