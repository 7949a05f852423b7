// Fuzz target: PFM warps in both row orders. What reads must write back and read the same.
#include "calibration/pfm.h"
#include "core/error.h"

#include <cmath>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace npr::calib;
    for (RowOrder order : {RowOrder::BottomToTop, RowOrder::TopToBottom}) {
        try {
            const FloatMap m = readPfm(std::span(data, size), "fuzz.pfm", order, size_t(1) << 22);
            if (m.values.size() != size_t(m.width) * size_t(m.height) * size_t(m.channels))
                std::abort();
            const FloatMap back = readPfm(writePfm(m, order), "again.pfm", order, size_t(1) << 22);
            if (back.values.size() != m.values.size() ||
                std::memcmp(back.values.data(), m.values.data(), m.values.size() * 4) != 0)
                std::abort();
        } catch (const npr::InputError&) {
        }
    }
    return 0;
}
