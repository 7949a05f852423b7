// Touch target recording.
#include "input/touch_points.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace npr::input {

std::vector<TouchTarget> gridTargets(int cols, int rows, int w, int h, double margin, int snap) {
    std::vector<TouchTarget> out;
    const auto place = [&](int i, int n, int size) {
        const double f = n == 1 ? 0.5 : margin + (1 - 2 * margin) * double(i) / double(n - 1);
        double v = f * size;
        if (snap > 0)
            v = std::clamp(std::round(v / snap) * snap, double(snap), double(size - snap));
        return v;
    };
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
            out.push_back({place(c, cols, w), place(r, rows, h)});
    return out;
}

TouchPointRecorder::TouchPointRecorder(std::vector<TouchTarget> targets, Options options)
    : targets_(std::move(targets)), options_(options) {}

TouchPointRecorder::Result TouchPointRecorder::feed(const TouchFrame& frame, std::string& message) {
    if (done())
        return Result::None;
    for (const TouchContact& c : frame.contacts) {
        if (!tracking_ && c.state == ContactState::Down) {
            tracking_ = true, id_ = c.id, start_ = frame.t;
            xs_.assign(1, c.nx), ys_.assign(1, c.ny);
            continue;
        }
        if (!tracking_ || c.id != id_)
            continue; // other fingers while one aims: ignored
        xs_.push_back(c.nx), ys_.push_back(c.ny);
        if (c.state != ContactState::Up)
            continue;
        tracking_ = false;
        const auto [xmin, xmax] = std::minmax_element(xs_.begin(), xs_.end());
        const auto [ymin, ymax] = std::minmax_element(ys_.begin(), ys_.end());
        const double travel = std::max(*xmax - *xmin, *ymax - *ymin), held = frame.t - start_;
        char text[160];
        if (held < options_.minSeconds) {
            std::snprintf(text, sizeof text,
                          "a tap of %.2f s: rest the finger on the target a little longer", held);
            message = text;
            return Result::Rejected;
        }
        if (travel > options_.maxTravel) {
            std::snprintf(text, sizeof text,
                          "the finger moved %.3f of the sensor: hold it still on the target",
                          travel);
            message = text;
            return Result::Rejected;
        }
        const auto median = [](std::vector<float> v) {
            std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
            return double(v[v.size() / 2]);
        };
        points_.emplace_back(median(xs_), median(ys_));
        std::snprintf(text, sizeof text, "sensor (%.4f, %.4f)", points_.back().first,
                      points_.back().second);
        message = text;
        return Result::Recorded;
    }
    return Result::None;
}

nlohmann::ordered_json TouchPointRecorder::toJson() const {
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (size_t i = 0; i < points_.size(); ++i)
        points.push_back({{"sensor", {points_[i].first, points_[i].second}},
                          {"canvas", {targets_[i].x, targets_[i].y}}});
    return {{"format", "npr-touch-points"},
            {"description", "recorded by npr-input points"},
            {"points", points}};
}

} // namespace npr::input
