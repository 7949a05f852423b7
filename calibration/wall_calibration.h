// A wall's calibration, tile by tile: the warp from the projector's framebuffer to its canvas
// rectangle, its alpha and beta maps and its response. Made from the layout (identity warps,
// Bourke blends), from an MPCDI file, or by camera capture; written back as MPCDI.
#pragma once

#include "calibration/blend.h"
#include "calibration/mpcdi.h"
#include "calibration/response.h"
#include "calibration/warp.h"
#include "wall/wall_config.h"

#include <optional>
#include <string>
#include <vector>

namespace npr::calib {

struct TileCalibration {
    int tile = 0;
    std::string region;
    CanvasRect rect; ///< the canvas rectangle the tile renders
    int outputWidth = 0, outputHeight = 0;
    TileWarp warp;
    Map alpha, beta; ///< empty beta: no lift
    Response response = Response::gamma(2.2);
    double contentGamma = 2.2;
};

struct WallCalibration {
    std::string source; ///< "layout" or the MPCDI file
    std::vector<TileCalibration> tiles;
    const TileCalibration* tile(int id) const;
};

/// Blend maps from the layout, through the given warps (identity for tiles not listed);
/// maps at the config's mapScale of each output.
WallCalibration layoutCalibration(const WallConfig& wall,
                                  const std::vector<std::pair<int, TileWarp>>& warps = {});

/// The calibration a config asks for: its MPCDI file, or the layout. Throws InputError naming
/// the file and listing every problem.
WallCalibration loadWallCalibration(const WallConfig& wall);

/// Checks an MPCDI document against the wall (a 2d warp for every tile's region, at the
/// tile's output resolution, over its canvas rectangle) and converts it. `rectsFromFile`:
/// the tiles take the regions' rectangles (an import) instead of requiring them to match.
/// Every problem at once in one InputError naming `source`.
WallCalibration fromMpcdi(const MpcdiDocument& document, const WallConfig& wall,
                          const std::string& source, bool rectsFromFile = false);

/// A conformant 2d MPCDI document: buffer = canvas, a region per tile, warps as meshes with
/// a node every `meshStep` output pixels, 16-bit alpha (gamma 2.2 embedded) and beta maps.
MpcdiDocument toMpcdi(const WallCalibration& calibration, const WallConfig& wall,
                      int meshStep = 32);

/// The canvas rectangle a region covers, in canvas pixels.
CanvasRect regionRect(const MpcdiRegion& region, int canvasWidth, int canvasHeight);

} // namespace npr::calib
