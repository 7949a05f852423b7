// The binary16 cells of the instantaneous buffers: every half read exactly (as Imath's table and
// the CPU read it), every float rounded to the nearest half with ties to even.
#include "canvas/half.h"

#include <gtest/gtest.h>

#include <Imath/half.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <immintrin.h>
#include <random>
#include <vector>

namespace npr {
namespace {

__attribute__((target("f16c"))) float cpuHalfToFloat(uint16_t h) {
    return _cvtsh_ss(h);
}
__attribute__((target("f16c"))) uint16_t cpuFloatToHalf(float v) {
    return uint16_t(_cvtss_sh(v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
}
bool cpuHasF16c() {
    return halfConversionsInHardware();
}

float imathHalfToFloat(uint16_t h) {
    Imath::half v;
    v.setBits(h);
    return float(v);
}

TEST(Half, EveryHalfReadsAsImathAndTheCpuReadIt) {
    for (uint32_t h = 0; h <= 0xffff; ++h) {
        const float ours = halfToFloat(uint16_t(h));
        const float imath = imathHalfToFloat(uint16_t(h));
        if (std::isnan(imath)) {
            EXPECT_TRUE(std::isnan(ours)) << std::hex << h;
            continue;
        }
        ASSERT_EQ(std::bit_cast<uint32_t>(ours), std::bit_cast<uint32_t>(imath)) << std::hex << h;
        if (cpuHasF16c()) {
            ASSERT_EQ(std::bit_cast<uint32_t>(ours), std::bit_cast<uint32_t>(cpuHalfToFloat(h)))
                << std::hex << h;
        }
    }
}

TEST(Half, EveryHalfSurvivesARoundTripAndNaNsBecomeOne) {
    for (uint32_t h = 0; h <= 0xffff; ++h) {
        const float v = halfToFloat(uint16_t(h));
        if (std::isnan(v)) {
            EXPECT_EQ(floatToHalf(v), 0x7e00) << std::hex << h;
        } else {
            ASSERT_EQ(floatToHalf(v), h) << std::hex << h;
        }
    }
    // The one NaN reads the same through the CPU as through halfToFloat.
    if (cpuHasF16c()) {
        EXPECT_EQ(std::bit_cast<uint32_t>(halfToFloat(0x7e00)),
                  std::bit_cast<uint32_t>(cpuHalfToFloat(0x7e00)));
    }
}

TEST(Half, FloatsRoundToTheNearestHalfWithTiesToEven) {
    // Between each two neighbouring finite halves: the midpoint goes to the even one, a float
    // either side of it to the nearer one (both signs).
    for (uint32_t h = 0; h < 0x7bff; ++h) {
        for (const uint32_t sign : {0u, 0x8000u}) {
            const auto a = uint16_t(h | sign), b = uint16_t((h + 1) | sign);
            const float fa = halfToFloat(a), fb = halfToFloat(b);
            const float mid = (fa + fb) / 2; // exact: halves have 11 bits, floats 24
            ASSERT_EQ(floatToHalf(mid), (h & 1) ? b : a) << std::hex << h;
            ASSERT_EQ(floatToHalf(std::nextafter(mid, fa)), a) << std::hex << h;
            ASSERT_EQ(floatToHalf(std::nextafter(mid, fb)), b) << std::hex << h;
        }
    }
    // Past the largest half: infinity from the midpoint to the next power of two on.
    EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(std::nextafter(65520.0f, 0.0f)), 0x7bff);
    EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);
    EXPECT_EQ(floatToHalf(-1e9f), 0xfc00);
    EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
}

TEST(Half, AnyFloatRoundsToTheNearestHalfAsTheCpuRoundsIt) {
    std::mt19937 rng(19);
    for (int i = 0; i < 2000000; ++i) {
        const float v = std::bit_cast<float>(uint32_t(rng()));
        if (std::isnan(v))
            continue;
        const uint16_t h = floatToHalf(v);
        if (cpuHasF16c()) {
            ASSERT_EQ(h, cpuFloatToHalf(v)) << v;
        }
        if (std::fabs(v) >= 65520.0f) {
            ASSERT_EQ(h & 0x7fff, 0x7c00) << v;
            continue;
        }
        // No neighbour of the half it became is nearer (in double, where the distances are exact).
        const double d = std::fabs(double(halfToFloat(h)) - double(v));
        const uint16_t mag = h & 0x7fff;
        for (const int step : {-1, 1}) {
            const int n = int(mag) + step;
            if (n < 0 || n > 0x7bff)
                continue;
            const double other = std::fabs(double(halfToFloat(uint16_t(n))) - std::fabs(double(v)));
            ASSERT_LE(d, other) << v;
        }
    }
}

TEST(Half, RowsConvertWithTheSameBitsWithAndWithoutTheCpusConversions) {
    std::vector<uint16_t> halves(0x10000);
    for (uint32_t h = 0; h <= 0xffff; ++h)
        halves[h] = uint16_t(h);
    std::vector<float> fast(halves.size()), slow(halves.size());
    halvesToFloats(halves.data(), fast.data(), halves.size());
    for (size_t i = 0; i < halves.size(); ++i)
        slow[i] = halfToFloat(halves[i]);
    // (A signalling NaN comes back quiet from the CPU: no Half holds one, floatToHalf gives
    // 0x7e00.)
    for (uint32_t h = 0; h <= 0xffff; ++h) {
        if (std::isnan(slow[h])) {
            ASSERT_TRUE(std::isnan(fast[h])) << std::hex << h;
        } else {
            ASSERT_EQ(std::bit_cast<uint32_t>(fast[h]), std::bit_cast<uint32_t>(slow[h]))
                << std::hex << h;
        }
    }
    EXPECT_EQ(std::bit_cast<uint32_t>(fast[0x7e00]), std::bit_cast<uint32_t>(slow[0x7e00]));
    // Floats: random bits (NaNs of both signs among them), every half, and the midpoints
    // between neighbouring halves; 1001 of them, so the rows' last partial vector is converted too.
    std::mt19937 rng(16);
    std::vector<float> floats;
    for (int i = 0; i < 1000000; ++i)
        floats.push_back(std::bit_cast<float>(uint32_t(rng())));
    for (uint32_t h = 0; h < 0xffff; ++h) {
        floats.push_back(slow[h]);
        floats.push_back((slow[h] + slow[h + 1]) / 2);
    }
    floats.resize(floats.size() / 1001 * 1001 + 1001, std::bit_cast<float>(0xffc00001u));
    std::vector<uint16_t> fastH(floats.size()), slowH(floats.size());
    floatsToHalves(floats.data(), fastH.data(), floats.size());
    for (size_t i = 0; i < floats.size(); ++i)
        slowH[i] = floatToHalf(floats[i]);
    for (size_t i = 0; i < floats.size(); ++i)
        ASSERT_EQ(fastH[i], slowH[i])
            << floats[i] << " (bits " << std::hex << std::bit_cast<uint32_t>(floats[i]) << ")";
}

TEST(Half, CellsConvertToTheValuesToolsComputeIn) {
    HalfVec2 m = glm::vec2(3.0f, -0.1f);
    const glm::vec2 back = m;
    EXPECT_EQ(back.x, 3.0f);
    EXPECT_EQ(back.y, halfToFloat(floatToHalf(-0.1f)));
    EXPECT_NE(back.y, -0.1f); // 0.1 is not a half
    EXPECT_NEAR(back.y, -0.1f, 0.1f / 1024);
    Half e = 0.25f;
    EXPECT_EQ(float(e), 0.25f);
    EXPECT_EQ(float(Half(0)), 0.0f);
    EXPECT_EQ(glm::vec2(HalfVec2(0)), glm::vec2(0));
}

} // namespace
} // namespace npr
