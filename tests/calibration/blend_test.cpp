// Blend ramps, their normalisation over overlaps and the black-level lift.
#include "calibration/blend.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace npr::calib;

namespace {

// The synthetic fixture's table: 2800x2100, four 1600x1200 projectors overlapping 400/300 px.
std::vector<CanvasRect> table() {
    return {
        {0, 0, 1600, 1200}, {1200, 0, 1600, 1200}, {0, 900, 1600, 1200}, {1200, 900, 1600, 1200}};
}

} // namespace

TEST(Bourke, EndsMiddleAndSymmetry) {
    for (double p : {1.0, 2.0, 3.5}) {
        EXPECT_DOUBLE_EQ(bourke(0, 0.5, p), 0);
        EXPECT_DOUBLE_EQ(bourke(1, 0.5, p), 1);
        EXPECT_DOUBLE_EQ(bourke(0.5, 0.5, p), 0.5);
        for (double t = 0; t <= 1; t += 0.05)
            EXPECT_NEAR(bourke(t, 0.5, p) + bourke(1 - t, 0.5, p), 1, 1e-12) << t;
    }
    EXPECT_DOUBLE_EQ(bourke(0.5, 0.3, 2), 0.3);
    EXPECT_NEAR(bourke(0.25, 0.5, 2), 0.125, 1e-12); // a (2t)^p
}

TEST(BlendLayout, WeightsSumToOneEverywhereIncludingTheFourProjectorCentre) {
    for (double a : {0.5, 0.3, 0.7}) {
        const BlendLayout layout(table(), {a, 2.0, 0});
        EXPECT_EQ(layout.maxCoverage(), 4);
        EXPECT_EQ(layout.coverage(1400, 1050), 4);
        EXPECT_EQ(layout.coverage(1400, 100), 2);
        EXPECT_EQ(layout.coverage(100, 100), 1);
        for (double y = 0.5; y < 2100; y += 37)
            for (double x = 0.5; x < 2800; x += 41) {
                double sum = 0;
                for (size_t t = 0; t < 4; ++t)
                    sum += layout.weight(t, x, y);
                ASSERT_NEAR(sum, 1.0, 1e-12) << "a " << a << " at " << x << "," << y;
            }
        // In the centre the four share; at the middle of the overlap, one pair shares half each.
        EXPECT_NEAR(layout.weight(0, 1400, 1050), 0.25, 1e-12);
        EXPECT_NEAR(layout.weight(0, 1400, 100), 0.5, 1e-12);
    }
}

TEST(BlendLayout, IrregularWallStillNormalised) {
    // Three projectors, one across the bottom of two (not a grid), plus a lone one to the side.
    const BlendLayout layout(
        {{0, 0, 1000, 800}, {900, 0, 1000, 800}, {300, 700, 1200, 600}, {2500, 0, 400, 400}}, {});
    for (double y = 0.5; y < 1300; y += 13)
        for (double x = 0.5; x < 2900; x += 17) {
            double sum = 0;
            for (size_t t = 0; t < 4; ++t)
                sum += layout.weight(t, x, y);
            if (layout.coverage(x, y) > 0)
                ASSERT_NEAR(sum, 1.0, 1e-12) << x << "," << y;
            else
                ASSERT_EQ(sum, 0);
        }
    EXPECT_EQ(layout.weight(3, 2600, 200), 1.0); // no neighbours: no ramp
}

TEST(BlendLayout, AlphaMapMatchesTheSyntheticFixture) {
    // The fixture's README: r0c0's 160x120 alpha map, row 0, columns 115..159 step 4, stored as
    // round(255 * w^(1/2.2)).
    const BlendLayout layout(table(), {});
    const Map alpha = layout.alphaMap(0, TileWarp::identity(), 160, 120);
    const int expected[] = {255, 255, 253, 247, 235, 217, 190, 156, 121, 85, 48, 7};
    for (int k = 0; k < 12; ++k) {
        const double stored = std::round(255 * std::pow(double(alpha.at(115 + 4 * k, 0)), 1 / 2.2));
        // One step of slack: the fixture's generator rounds once more than we do near 6.5.
        EXPECT_NEAR(stored, expected[k], 1) << "column " << 115 + 4 * k;
    }
}

TEST(BlendLayout, BetaLiftsBlackToTheMostCoveredLevel) {
    const BlendLayout layout(table(), {0.5, 2.0, 0.001});
    // The fixture: beta = (4 - n) 0.001 / (n 0.999), 16-bit: n=1 -> 197, n=2 -> 66, n=4 -> 0.
    EXPECT_EQ(std::lround(65535 * layout.beta(0, 100, 100)), 197);
    EXPECT_EQ(std::lround(65535 * layout.beta(0, 1400, 100)), 66);
    EXPECT_EQ(std::lround(65535 * layout.beta(0, 1400, 1050)), 0);
    // n projectors at beta give the black of four at zero.
    for (auto [x, y] : {std::pair{100.0, 100.0}, {1400.0, 100.0}, {1400.0, 1050.0}}) {
        const int n = layout.coverage(x, y);
        const double b = 0.001, lift = layout.beta(0, x, y);
        EXPECT_NEAR(n * (b + (1 - b) * lift), 4 * b, 1e-12);
    }
    EXPECT_EQ(BlendLayout(table(), {}).beta(0, 100, 100), 0); // no black level: no lift
}

TEST(BlendLayout, MapsFollowTheWarp) {
    const BlendLayout layout(table(), {});
    // A warp that shows only the left half of the region over the whole framebuffer: no
    // ramp across it, above the bottom overlap (canvas y < 900: rows < 36).
    const TileWarp half = TileWarp::homography(Homography::scaleOffset(0.5, 1, 0, 0));
    const Map a = layout.alphaMap(0, half, 64, 48);
    for (int j = 0; j < 36; ++j)
        for (int i = 0; i < 64; ++i)
            ASSERT_FLOAT_EQ(a.at(i, j), 1.0f) << i << "," << j;
    EXPECT_LT(a.at(10, 47), 0.1f);
    // One that reaches past the region: those texels are dark.
    const Map b =
        layout.alphaMap(0, TileWarp::homography(Homography::scaleOffset(2, 1, 0, 0)), 64, 48);
    EXPECT_EQ(b.at(63, 10), 0.0f);
    EXPECT_EQ(b.at(10, 10), 1.0f);
}
