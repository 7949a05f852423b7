// npr-calibrate capture: drives the render nodes through the structured-light sequence
// (npr-calibrate stands in for the master on the wall's ports), photographs every pattern
// with a camera command, decodes, maps each projector to the canvas through the technician's
// fiducials, and writes the wall's calibration as MPCDI.
#pragma once

#include "calibration/homography.h"
#include "calibration/structured_light.h"
#include "wall/wall_config.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace npr::calib {

struct CaptureOptions {
    std::filesystem::path captures;    ///< pictures: tile-<id>/NN-<pattern>.<pictureFormat>
    std::string pictureFormat = "png"; ///< the camera's file type (jpg, png, tif, pfm, ...)
    std::string cameraCommand; ///< shell command with {file} (and {tile}, {index}); empty: use the
                               ///< pictures already there
    std::filesystem::path
        fiducials;             ///< npr-fiducials JSON: canvas points and where the camera sees them
    std::filesystem::path out; ///< the .mpcdi to write
    std::vector<int> tiles;    ///< empty: every tile
    std::string masterHost = "*"; ///< where to bind the wall's ports
    int settleMs = 100;           ///< after every node showed a pattern, before the shot
    int waitSeconds = 60;         ///< for the nodes to connect
    int period = 16, shifts = 8;
    std::function<void(const std::string&)> progress; ///< one line per step (defaults to the log)
};

/// Canvas pixels from camera pixels, fitted to the fiducials (at least four; RANSAC when
/// more). Throws InputError naming the file.
Homography loadFiducials(const std::filesystem::path& file);

struct CaptureResult {
    struct Tile {
        int tile = 0;
        size_t decoded = 0, inliers = 0;
        double rmsResidual = 0;
        double uncovered = 0; ///< fraction of the tile's rectangle no projector pixel reaches
    };
    std::vector<Tile> tiles;
};

/// Everything above; throws InputError (or DegenerateError) saying what failed. Writes
/// nothing when a step fails.
CaptureResult runCapture(const WallConfig& wall, const CaptureOptions& options);

} // namespace npr::calib
