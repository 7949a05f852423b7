// The light on the table, simulated: each projector's framebuffer is carried back through its
// warp onto the canvas and the projectors' light is summed in linear light, black level
// included. How seams are measured without a camera.
#pragma once

#include "calibration/wall_calibration.h"
#include "image/image_io.h"

#include <vector>

namespace npr::calib {

struct ProjectionOptions {
    double blackLevel = 0; ///< each projector's light at signal 0, relative to its white
    int step = 1;          ///< simulate every step-th canvas pixel (pictures for people)
};

/// `framebuffers[i]` is what tile i's projector shows (signal 0..1, RGB or RGBA, rows top
/// first) at its output size. Returns the canvas's light (RGB, linear) at canvas resolution
/// divided by `step`.
Image simulateProjection(const WallCalibration& calibration, const std::vector<Image>& framebuffers,
                         int canvasWidth, int canvasHeight, const ProjectionOptions& options = {});

/// The CPU twin of the render node's calibration pass, for tests and previews: the
/// framebuffer that tile `t` shows for `content` (its canvas rectangle's pixels at any size).
Image applyCalibration(const TileCalibration& t, const Image& content);

/// Light to signal for comparing with a canvas render: ((light - floor) / (1 - b))^(1/gamma).
Image lightToSignal(const Image& light, double floor, double blackLevel, double gamma);

/// Peak signal-to-noise ratio over RGB of two same-sized images in 0..1, dB.
double psnr(const Image& a, const Image& b, int border = 0);

} // namespace npr::calib
