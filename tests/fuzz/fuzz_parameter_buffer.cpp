// Fuzz target: the parameter buffer's binary decoder (broadcast to render nodes later).
#include "canvas/parameter_buffer.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    npr::ParameterBuffer p;
    std::string error;
    if (npr::ParameterBuffer::deserialize({data, size}, p, error)) {
        npr::ParameterBuffer q;
        if (!npr::ParameterBuffer::deserialize(p.serialize(), q, error) || !(q == p))
            std::abort();
    }
    return 0;
}
