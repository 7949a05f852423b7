// RYB <-> RGB: the Gossett-Chen corners, two interior values, and the inverse.
#include "color/ryb.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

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
