// Recording touch calibration targets: the technician touches crosses at known canvas points
// one after another (the render nodes' grid pattern shows them); each touch's sensor position
// (the median while the finger rests) is paired with its target, and the pairs are written as
// an npr-touch-points file for `npr-calibrate touch`.
#pragma once

#include "input/touch_frame.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace npr::input {

struct TouchTarget {
    double x = 0, y = 0; ///< canvas pixels
};

/// cols x rows targets from `margin` to 1 - margin of the canvas, each moved to the nearest
/// crossing of the grid pattern's lines (every `snap` canvas pixels).
std::vector<TouchTarget> gridTargets(int cols, int rows, int canvasWidth, int canvasHeight,
                                     double margin = 0.1, int snap = 100);

class TouchPointRecorder {
  public:
    struct Options {
        double minSeconds = 0.15; ///< shorter touches are taken for brushes, not aims
        double maxTravel = 0.02;  ///< sensor units a resting finger may wander
    };
    TouchPointRecorder(std::vector<TouchTarget> targets, Options options);

    enum class Result { None, Recorded, Rejected };
    /// Follows the first finger down; at its release, records it or says why not (`message`).
    Result feed(const TouchFrame& frame, std::string& message);
    bool done() const { return points_.size() == targets_.size(); }
    size_t recorded() const { return points_.size(); }
    const TouchTarget& nextTarget() const { return targets_[points_.size()]; }
    size_t count() const { return targets_.size(); }
    /// {"format": "npr-touch-points", "points": [{"sensor": [nx, ny], "canvas": [x, y]}, ...]}
    nlohmann::ordered_json toJson() const;

  private:
    std::vector<TouchTarget> targets_;
    Options options_;
    std::vector<std::pair<double, double>> points_;
    bool tracking_ = false;
    uint32_t id_ = 0;
    double start_ = 0;
    std::vector<float> xs_, ys_;
};

} // namespace npr::input
