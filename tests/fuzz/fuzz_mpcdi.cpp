// Fuzz target: whole .mpcdi containers (zip, XML, PFM and PNG members), strict and lenient,
// and what reads is checked against a wall. Refusals are InputErrors naming the problem.
#include "calibration/mpcdi.h"
#include "calibration/wall_calibration.h"
#include "core/error.h"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace npr::calib;
    for (bool strict : {true, false}) {
        try {
            MpcdiReadOptions o;
            o.strict = strict;
            const MpcdiDocument d =
                readMpcdi(std::vector<uint8_t>(data, data + size), "fuzz.mpcdi", o);
            (void)inspectJson(d);
            npr::WallConfig wall;
            wall.canvasWidth = 2800, wall.canvasHeight = 2100;
            npr::TileConfig t;
            t.region = d.buffers.empty() || d.buffers[0].regions.empty()
                           ? "tile0"
                           : d.buffers[0].regions[0].id;
            t.width = t.outputWidth = 1600, t.height = t.outputHeight = 1200;
            wall.tiles.push_back(t);
            const WallCalibration cal = fromMpcdi(d, wall, "fuzz.mpcdi", true);
            for (const auto& tc : cal.tiles)
                (void)tc.warp.map({0.5f, 0.5f});
        } catch (const npr::InputError&) {
        }
    }
    return 0;
}
