// Recording touch calibration targets: taps and wandering fingers are refused, other fingers
// ignored, the median of a resting finger taken.
#include "input/touch_points.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {

using namespace npr::input;

TouchFrame frame(double t, std::vector<TouchContact> contacts) {
    TouchFrame f;
    f.t = t;
    f.contacts = std::move(contacts);
    return f;
}
TouchContact at(uint32_t id, float nx, float ny, ContactState s) {
    TouchContact c;
    c.id = id, c.nx = nx, c.ny = ny, c.state = s;
    return c;
}

TEST(TouchPoints, GridTargetsSitOnThePatternsCrossings) {
    const auto t = gridTargets(3, 2, 2800, 2100);
    ASSERT_EQ(t.size(), 6u);
    EXPECT_DOUBLE_EQ(t[0].x, 300); // 10% of 2800 = 280, nearest crossing 300
    EXPECT_DOUBLE_EQ(t[1].x, 1400);
    EXPECT_DOUBLE_EQ(t[2].x, 2500);
    EXPECT_DOUBLE_EQ(t[3].y, 1900);
}

TEST(TouchPoints, TapsWanderingAndOtherFingersAreNotAims) {
    TouchPointRecorder r({{100, 100}, {500, 100}}, {0.15, 0.02});
    std::string message;
    // A tap.
    EXPECT_EQ(r.feed(frame(0.0, {at(1, 0.1f, 0.1f, ContactState::Down)}), message),
              TouchPointRecorder::Result::None);
    EXPECT_EQ(r.feed(frame(0.05, {at(1, 0.1f, 0.1f, ContactState::Up)}), message),
              TouchPointRecorder::Result::Rejected);
    EXPECT_NE(message.find("a tap of 0.05 s"), std::string::npos);
    // A finger that slides.
    r.feed(frame(1.0, {at(2, 0.1f, 0.1f, ContactState::Down)}), message);
    r.feed(frame(1.1, {at(2, 0.15f, 0.1f, ContactState::Move)}), message);
    EXPECT_EQ(r.feed(frame(1.3, {at(2, 0.15f, 0.1f, ContactState::Up)}), message),
              TouchPointRecorder::Result::Rejected);
    EXPECT_NE(message.find("hold it still"), std::string::npos);
    // A good aim, with a second hand on the table meanwhile; one sample off: the median holds.
    r.feed(frame(2.0, {at(3, 0.100f, 0.100f, ContactState::Down)}), message);
    r.feed(frame(2.1, {at(3, 0.101f, 0.100f, ContactState::Move),
                       at(4, 0.7f, 0.7f, ContactState::Down)}),
           message);
    r.feed(frame(2.2, {at(3, 0.115f, 0.100f, ContactState::Move)}), message);
    EXPECT_EQ(r.feed(frame(2.3, {at(3, 0.100f, 0.100f, ContactState::Up)}), message),
              TouchPointRecorder::Result::Recorded);
    EXPECT_EQ(r.feed(frame(2.4, {at(4, 0.7f, 0.7f, ContactState::Up)}), message),
              TouchPointRecorder::Result::None);
    EXPECT_EQ(r.recorded(), 1u);
    EXPECT_FALSE(r.done());
    EXPECT_DOUBLE_EQ(r.nextTarget().x, 500);
    const auto j = r.toJson();
    EXPECT_EQ(j["format"], "npr-touch-points");
    EXPECT_NEAR(j["points"][0]["sensor"][0].get<double>(), 0.1, 0.0015); // not pulled towards 0.115
    EXPECT_EQ(j["points"][0]["canvas"][0].get<double>(), 100);
}

} // namespace
