// Fuzz target: mpcdi.xml alone, strict and lenient. Any bytes must give a document with its
// violations listed, or an InputError naming the problem, never a crash.
#include "calibration/mpcdi.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    for (bool strict : {true, false}) {
        try {
            const npr::calib::MpcdiDocument d =
                npr::calib::parseMpcdiXml(std::span(data, size), "fuzz.xml", strict);
            if (npr::calib::inspectJson(d).empty())
                std::abort();
        } catch (const npr::InputError&) {
        }
    }
    return 0;
}
