// Camera-based calibration with structured light: Gray-code stripes (each with its inverse,
// so thresholds need no knowledge of the surface or the camera's vignetting) locate a camera
// pixel to a half period of a sinusoid; eight phase shifts of that sinusoid locate it to a
// fraction of a projector pixel. Then each projector's pixels are mapped to the canvas.
#pragma once

#include "calibration/homography.h"
#include "calibration/response.h"
#include "calibration/warp.h"
#include "image/image_io.h"

#include <functional>
#include <string>
#include <vector>

namespace npr::calib {

struct PatternSequence {
    int width = 0, height = 0; ///< the projector's pixels
    int period = 16;           ///< of the sinusoid, projector pixels
    int shifts = 8;            ///< phase steps per axis
    int bitsX = 0, bitsY = 0;  ///< Gray-code bits per axis (stripes of period / 2 at the finest)

    static PatternSequence make(int width, int height, int period = 16, int shifts = 8);
    /// white, black, then per axis (x, y): Gray bits coarse to fine each followed by its
    /// inverse, then the phase shifts.
    int count() const { return 2 + 2 * (bitsX + bitsY) + 2 * shifts; }
    std::string name(int index) const;
    /// Pattern `index` as the light it should make (0..1), one channel.
    Image light(int index) const;
    /// The same as signals for a projector with `response` (so the light is the sinusoid).
    Image signal(int index, const Response& response) const;
};

/// Per camera pixel: where in the projector it looks (projector pixels, x right, y down;
/// pixel i spans i..i+1), NaN where the projector does not reach or the code is unreadable.
struct Decoded {
    int width = 0, height = 0; ///< the camera's pixels
    std::vector<glm::vec2> projector;
    size_t valid = 0;
};

struct DecodeOptions {
    float minContrast = 0.08f; ///< white - black below this: not lit by the projector
};
/// `captures[k]` is the camera's picture of pattern k (any channels; luminance is used).
/// Throws InputError naming the capture that is missing or of another size.
Decoded decodeCaptures(const PatternSequence& sequence, const std::vector<Image>& captures,
                       const DecodeOptions& options = {});

struct ProjectorMapping {
    Homography global; ///< projector pixels -> canvas pixels, the best single homography
    WarpMesh mesh;     ///< framebuffer (0..1) -> canvas pixels (not region) at its nodes
    size_t correspondences = 0, inliers = 0;
    double rmsResidual = 0; ///< canvas pixels, of the mesh against the correspondences
};

/// From decoded camera pixels and the camera-to-canvas homography (from fiducials the
/// technician marks), each projector pixel's canvas position: a RANSAC homography plus a mesh
/// (a node every `meshStep` projector pixels) that takes up what the homography cannot (lens
/// distortion). Throws DegenerateError when too few camera pixels decode.
ProjectorMapping mapProjector(const Decoded& decoded, const Homography& cameraToCanvas,
                              int projectorWidth, int projectorHeight, int meshStep = 32);

/// Turns a canvas-pixel mesh into the tile's warp (region coordinates of its rectangle).
TileWarp regionWarp(const WarpMesh& canvasMesh, double x, double y, double width, double height);

} // namespace npr::calib
