// RYB <-> RGB: the Gossett-Chen corners, two interior values, and the inverse.
#include "color/ryb.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <random>

namespace npr {
namespace {

void expectNear(glm::vec3 a, glm::vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Ryb, CornersAreGossettChen) {
    expectNear(rybToRgb({0, 0, 0}), {1, 1, 1}, 1e-6f);
    expectNear(rybToRgb({1, 0, 0}), {1, 0, 0}, 1e-6f);
    expectNear(rybToRgb({0, 1, 0}), {1, 1, 0}, 1e-6f);
    expectNear(rybToRgb({0, 0, 1}), {0.163f, 0.373f, 0.6f}, 1e-6f);
    expectNear(rybToRgb({1, 1, 0}), {1, 0.5f, 0}, 1e-6f);
    expectNear(rybToRgb({1, 0, 1}), {0.5f, 0, 0.5f}, 1e-6f);
    expectNear(rybToRgb({0, 1, 1}), {0, 0.66f, 0.2f}, 1e-6f);
    expectNear(rybToRgb({1, 1, 1}), {0.2f, 0.094f, 0.0f}, 1e-6f);
}

// The samplers quantise the cube's colours without clamping them again (sampler_lanes.h's
// finishColour): every channel of a clamped RYB must stay within half a step of [0, 1].
TEST(Ryb, ColoursOfTheCubeNeedNoClampBeforeQuantising) {
    float lo = 1.0f, hi = 0.0f;
    const auto look = [&](glm::vec3 ryb) {
        const glm::vec3 rgb = rybToRgb(ryb);
        for (int k = 0; k < 3; ++k)
            lo = std::min(lo, rgb[k]), hi = std::max(hi, rgb[k]);
    };
    constexpr int kSteps = 64;
    for (int r = 0; r <= kSteps; ++r)
        for (int y = 0; y <= kSteps; ++y)
            for (int b = 0; b <= kSteps; ++b)
                look(glm::vec3(float(r), float(y), float(b)) / float(kSteps));
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < 200000; ++i)
        look({unit(rng), unit(rng), unit(rng)});
    EXPECT_GE(lo * 255.0f + 0.5f, 0.0f);
    EXPECT_LT(hi * 255.0f + 0.5f, 256.0f);
    EXPECT_EQ(lo, 0.0f); // the corners' own zeros and ones are reached exactly
    EXPECT_EQ(hi, 1.0f);
}

TEST(Ryb, InteriorValues) {
    expectNear(rybToRgb({0, 0.5f, 0.5f}), {0.5407f, 0.7583f, 0.45f}, 1e-4f);
    expectNear(rybToRgb({0.5f, 0.5f, 0.5f}), {0.6079f, 0.4534f, 0.2875f}, 1e-4f);
}

TEST(Ryb, InGamutColoursRoundTrip) {
    // Sample the RYB cube away from its faces (where the map can fold), map to RGB and back.
    for (float r = 0.05f; r < 1.0f; r += 0.15f)
        for (float y = 0.05f; y < 1.0f; y += 0.15f)
            for (float b = 0.05f; b < 1.0f; b += 0.15f) {
                const glm::vec3 ryb(r, y, b);
                const glm::vec3 rgb = rybToRgb(ryb);
                const glm::vec3 back = rybToRgb(rgbToRyb(rgb));
                expectNear(back, rgb, 1e-4f);
            }
}

TEST(Ryb, TableAgreesWithNewton) {
    static const RgbToRybTable table;
    for (float r = 0.1f; r < 1.0f; r += 0.2f)
        for (float y = 0.1f; y < 1.0f; y += 0.2f)
            for (float b = 0.1f; b < 1.0f; b += 0.2f) {
                const glm::vec3 rgb = rybToRgb({r, y, b});
                expectNear(rybToRgb(table.convert(rgb)), rgb, 1e-4f);
            }
}

TEST(Ryb, OutOfGamutClampsIntoCube) {
    const glm::vec3 ryb = rgbToRyb({0, 0, 1}); // pure RGB blue is not reachable
    for (int i = 0; i < 3; ++i) {
        EXPECT_GE(ryb[i], 0.0f);
        EXPECT_LE(ryb[i], 1.0f);
    }
    EXPECT_GT(ryb.z, 0.8f); // mostly blue paint
}

} // namespace
} // namespace npr
