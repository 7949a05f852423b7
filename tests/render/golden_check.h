// Golden images: compare a render with its committed PNG in tests/golden/.
//
// Tolerance: llvmpipe renders these bit for bit from run to run; a channel may differ by
// 3/255 (mip filtering and rounding on other Mesa versions or GPUs) on at most 0.5% of the
// pixels (edges rasterised a pixel over). On failure the actual image and a difference image
// (x8) are written to $NPR_GOLDEN_OUT, or else golden-out/ in the test binary's build folder
// (never the source tree). scripts/approve-goldens renders every scene anew into tests/golden/
// after a deliberate change (NPR_GOLDEN_APPROVE=1); it finds them by ctest name, so every
// test that calls checkGolden has "Golden" in its name.
#pragma once

#include "image/image_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace npr::test {

inline void checkGolden(const std::string& name, const Image& actual) {
    constexpr float kChannelTolerance = 3.0f / 255.0f;
    constexpr double kPixelFraction = 0.005;
    const std::filesystem::path golden = std::filesystem::path(NPR_GOLDEN_DIR) / (name + ".png");
    if (std::getenv("NPR_GOLDEN_APPROVE")) {
        writeImage(golden, actual);
        std::printf("approved %s\n", golden.string().c_str());
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(golden))
        << golden << " is missing: run scripts/approve-goldens";
    const Image expected = readImage(golden);
    const ImageDifference d = compareImages(actual, expected, kChannelTolerance);
    const double fraction = double(d.pixelsOver) / double(actual.width * actual.height);
    if (d.sizeMismatch || fraction > kPixelFraction) {
        const char* named = std::getenv("NPR_GOLDEN_OUT");
        const std::filesystem::path out =
            named && *named ? std::filesystem::path(named) : std::filesystem::path(NPR_GOLDEN_OUT);
        std::filesystem::create_directories(out);
        writeImage(out / (name + ".actual.png"), actual);
        if (!d.sizeMismatch)
            writeImage(out / (name + ".diff.png"), differenceImage(actual, expected));
        ADD_FAILURE() << name << ": " << d.pixelsOver << " pixels (" << fraction * 100
                      << "%) differ by more than " << kChannelTolerance * 255 << "/255, max "
                      << d.maxError * 255 << "/255; actual and diff in " << out;
    }
}

} // namespace npr::test
