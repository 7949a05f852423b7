// The tools that process the buffers: blur lowers a buffer's variance and keeps its mean,
// sharpen raises it, smear drags a value along the path, "all" reaches every buffer, and undo
// of each gives the start's hash back.
#include "canvas/parameter_buffer.h"
#include "test_util.h"
#include "tools/contact_tools.h"
#include "tools/dab.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace npr {
namespace {

/// A checkerboard of 10 and 30 px sizes, 2 cells a square, on a 256x192 canvas at full scale.
std::unique_ptr<Canvas> checkered() {
    auto canvas = test::smallCanvas(256, 192, 1.0f);
    auto cells = canvas->activeStack().size.cells();
    for (int y = 0; y < 192; ++y)
        for (int x = 0; x < 256; ++x)
            cells[size_t(y) * 256 + size_t(x)] = ((x / 2 + y / 2) % 2) ? 30.0f : 10.0f;
    return canvas;
}

/// Mean and variance of the size buffer within `r` cells of (128, 96).
std::pair<double, double> stats(Canvas& c, int r) {
    double sum = 0, sq = 0;
    size_t n = 0;
    const auto cells = c.activeStack().size.cells();
    for (int y = 96 - r; y <= 96 + r; ++y)
        for (int x = 128 - r; x <= 128 + r; ++x)
            if ((x - 128) * (x - 128) + (y - 96) * (y - 96) <= r * r) {
                const double v = cells[size_t(y) * 256 + size_t(x)];
                sum += v, sq += v * v, ++n;
            }
    const double mean = sum / double(n);
    return {mean, sq / double(n) - mean * mean};
}

ToolSettings processing(ToolKind kind, ProcessBuffer buffer) {
    ToolSettings t;
    t.tool = kind;
    t.buffer = buffer;
    t.radius = 40;
    t.strength = 0.8f;
    t.falloff = 0;
    return t;
}

TEST(ProcessTools, BlurLowersTheVarianceAndKeepsTheMeanSharpenRaisesIt) {
    auto canvas = checkered();
    const auto [mean0, var0] = stats(*canvas, 20);
    for (int i = 0; i < 4; ++i)
        applyDab(canvas->activeStack(), processing(ToolKind::Blur, ProcessBuffer::Size),
                 {{128, 96}, {0, 0}, {0, 0}}, canvas->stencils());
    const auto [mean1, var1] = stats(*canvas, 20);
    EXPECT_LT(var1, 0.2 * var0);
    EXPECT_NEAR(mean1, mean0, 0.01 * mean0);
    auto sharp = checkered();
    applyDab(sharp->activeStack(), processing(ToolKind::Sharpen, ProcessBuffer::Size),
             {{128, 96}, {0, 0}, {0, 0}}, sharp->stencils());
    EXPECT_GT(stats(*sharp, 20).second, 1.2 * var0);
}

TEST(ProcessTools, SmearDragsAValueAlongThePath) {
    auto canvas = test::smallCanvas(256, 192, 1.0f);
    auto cells = canvas->activeStack().size.cells();
    for (int y = 90; y < 102; ++y)
        for (int x = 60; x < 72; ++x)
            cells[size_t(y) * 256 + size_t(x)] = 60.0f; // a spot on the default 16
    ToolSettings t = processing(ToolKind::Smear, ProcessBuffer::Size);
    t.radius = 12, t.strength = 1.0f;
    for (float x = 66; x < 160; x += 3) // a finger from the spot to the right, 3 px a frame
        applyDab(canvas->activeStack(), t, {{x, 96}, {1, 0}, {3, 0}}, canvas->stencils());
    // At full strength the finger carries the paint under it: the spot is now where the path
    // ended, and where it was holds what the finger dragged in from behind it.
    EXPECT_GT(cells[96 * 256 + 158], 50.0f) << "the spot's value carried to the path's end";
    EXPECT_LT(cells[96 * 256 + 66], 17.0f) << "the spot's first place";
    EXPECT_LT(cells[96 * 256 + 40], 17.0f) << "nothing upstream of the path";
    const ToolSettings still = t;
    const uint64_t before = canvas->activeStack().contentHash();
    applyDab(canvas->activeStack(), still, {{100, 96}, {0, 0}, {0, 0}}, canvas->stencils());
    EXPECT_EQ(canvas->activeStack().contentHash(), before) << "a finger at rest smears nothing";
}

/// What one dab of `kind` should leave in `buffer`, computed out of place from a copy of the
/// cells as they were (edges repeated): the in-place loops must agree with it.
template <class T>
std::vector<T> outOfPlace(const Buffer<T>& buffer, const Stencil& s, int cx, int cy, ToolKind kind,
                          float k, glm::vec2 drag, float lo, float hi) {
    const int W = buffer.width(), H = buffer.height();
    std::vector<T> out(buffer.cells().begin(), buffer.cells().end());
    const auto was = [&](int x, int y) {
        return buffer.at(std::clamp(x, 0, W - 1), std::clamp(y, 0, H - 1));
    };
    const int ix = int(std::floor(-drag.x)), iy = int(std::floor(-drag.y));
    const float ax = -drag.x - float(ix), ay = -drag.y - float(iy);
    for (int dy = -s.extent; dy <= s.extent; ++dy)
        for (int dx = -s.extent; dx <= s.extent; ++dx) {
            const int x = cx + dx, y = cy + dy;
            if (x < 0 || y < 0 || x >= W || y >= H || s.at(dx, dy) <= 0)
                continue;
            T target{};
            if (kind == ToolKind::Smear) {
                const int sx = x + ix, sy = y + iy;
                target = (1 - ay) * ((1 - ax) * was(sx, sy) + ax * was(sx + 1, sy)) +
                         ay * ((1 - ax) * was(sx, sy + 1) + ax * was(sx + 1, sy + 1));
            } else {
                T mean{};
                for (int j = -1; j <= 1; ++j)
                    for (int i = -1; i <= 1; ++i)
                        mean += was(x + i, y + j);
                mean /= 9.0f;
                target = kind == ToolKind::Sharpen ? was(x, y) + (was(x, y) - mean) : mean;
            }
            const T v = was(x, y) + (k * s.at(dx, dy)) * (target - was(x, y));
            out[size_t(y) * size_t(W) + size_t(x)] = glm::clamp(v, T(lo), T(hi));
        }
    return out;
}

template <class T> float largestDifference(const std::vector<T>& a, std::span<T> b) {
    float d = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const T diff = glm::abs(a[i] - b[i]);
        if constexpr (std::is_same_v<T, float>)
            d = std::max(d, diff);
        else
            for (int c = 0; c < T::length(); ++c)
                d = std::max(d, diff[c]);
    }
    return d;
}

TEST(ProcessTools, InPlaceEqualsOutOfPlaceOnEveryBufferInTheMiddleAndAtTheCorners) {
    auto canvas = checkered();
    auto& s = canvas->activeStack();
    uint32_t seed = 7;
    const auto noise = [&] {
        return float((seed = seed * 1664525u + 1013904223u) >> 8) / 16777216.0f;
    };
    for (auto& c : s.colour.cells())
        c = {noise(), noise(), noise()};
    for (auto& o : s.orientation.cells())
        o = {noise() - 0.5f, noise() - 0.5f};
    for (auto& v : s.shape.cells())
        v = noise();
    const float big = std::numeric_limits<float>::max();
    for (const ToolKind kind : {ToolKind::Blur, ToolKind::Sharpen, ToolKind::Smear})
        for (const glm::vec2 at : {glm::vec2{128, 96}, glm::vec2{3, 2}, glm::vec2{254, 190}})
            for (const glm::vec2 drag : {glm::vec2{2.5f, -1.25f}, glm::vec2{-3, 0.5f}}) {
                ToolSettings t = processing(kind, ProcessBuffer::All);
                t.falloff = 2;
                const Stencil& st = canvas->stencils().get(t.radius, t.falloff);
                const int cx = int(at.x), cy = int(at.y);
                const auto colour = outOfPlace(s.colour, st, cx, cy, kind, t.strength, drag, 0, 1);
                const auto size =
                    outOfPlace(s.size, st, cx, cy, kind, t.strength, drag, 0.5f, 2048.0f);
                const auto orientation =
                    outOfPlace(s.orientation, st, cx, cy, kind, t.strength, drag, -big, big);
                const auto shape = outOfPlace(s.shape, st, cx, cy, kind, t.strength, drag, 0, 1);
                applyDab(s, t, {at, {1, 0}, drag}, canvas->stencils());
                const std::string where = std::string(toString(kind)) + " at " +
                                          std::to_string(cx) + "," + std::to_string(cy);
                EXPECT_LT(largestDifference(colour, s.colour.cells()), 1e-5f) << where;
                EXPECT_LT(largestDifference(size, s.size.cells()), 1e-3f) << where;
                EXPECT_LT(largestDifference(orientation, s.orientation.cells()), 1e-5f) << where;
                EXPECT_LT(largestDifference(shape, s.shape.cells()), 1e-5f) << where;
            }
}

TEST(ProcessTools, AllReachesEveryBufferAndOneLeavesTheOthers) {
    auto canvas = checkered();
    auto& s = canvas->activeStack();
    s.shape.cells()[96 * 256 + 128] = 1.0f;
    s.colour.cells()[96 * 256 + 128] = {1, 0, 0};
    const auto shapeBefore = s.shape.cells()[96 * 256 + 128];
    applyDab(s, processing(ToolKind::Blur, ProcessBuffer::Size), {{128, 96}, {0, 0}, {0, 0}},
             canvas->stencils());
    EXPECT_EQ(s.shape.cells()[96 * 256 + 128], shapeBefore) << "only the size buffer";
    applyDab(s, processing(ToolKind::Blur, ProcessBuffer::All), {{128, 96}, {0, 0}, {0, 0}},
             canvas->stencils());
    EXPECT_LT(s.shape.cells()[96 * 256 + 128], shapeBefore);
    EXPECT_LT(s.colour.cells()[96 * 256 + 128].x, 1.0f);
}

TEST(ProcessTools, UndoOfEachGivesTheStartBack) {
    for (const ToolKind kind : {ToolKind::Blur, ToolKind::Sharpen, ToolKind::Smear}) {
        auto canvas = checkered();
        canvas->enableUndo({});
        canvas->parameters().users[0] = processing(kind, ProcessBuffer::All);
        canvas->step();
        const uint64_t start = canvas->contentHash();
        ContactTools contacts(*canvas);
        contacts.down(1, {80, 96});
        for (float x = 80; x <= 180; x += 5) {
            contacts.move(1, {x, 96});
            canvas->step();
        }
        contacts.up(1);
        canvas->step();
        ASSERT_NE(canvas->contentHash(), start) << toString(kind);
        ASSERT_TRUE(canvas->undo());
        canvas->step();
        EXPECT_EQ(canvas->contentHash(), start) << toString(kind);
    }
}

TEST(ProcessTools, TheBufferSettingTravelsInTheParameterBufferAndJson) {
    ParameterBuffer p;
    p.users[2] = processing(ToolKind::Smear, ProcessBuffer::Orientation);
    ParameterBuffer back;
    std::string error;
    ASSERT_TRUE(ParameterBuffer::deserialize(p.serialize(), back, error)) << error;
    EXPECT_EQ(back.users[2].tool, ToolKind::Smear);
    EXPECT_EQ(back.users[2].buffer, ProcessBuffer::Orientation);
    std::vector<std::string> errors;
    ToolSettings t;
    fromJson(nlohmann::json{{"tool", "sharpen"}, {"buffer", "all"}}, t, errors, "t");
    EXPECT_TRUE(errors.empty());
    EXPECT_EQ(t.tool, ToolKind::Sharpen);
    EXPECT_EQ(t.buffer, ProcessBuffer::All);
    fromJson(nlohmann::json{{"buffer", "motion"}}, t, errors, "t");
    EXPECT_EQ(errors.size(), 1u) << "motion is not a buffer the tools process";
}

} // namespace
} // namespace npr
