// Fuzz target: the binary primitive table decoder (saved documents).
#include "primitives/primitive_table.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<npr::Primitive> out;
    std::string error;
    const bool ok = npr::decodePrimitiveTable({data, size}, out, error);
    if (!ok && !out.empty())
        std::abort(); // a failed decode must leave nothing behind
    if (ok) {
        // What decodes must encode back to the same bytes.
        const auto again = npr::encodePrimitiveTable(out);
        if (again.size() != size || !std::equal(again.begin(), again.end(), data))
            std::abort();
    }
    return 0;
}
