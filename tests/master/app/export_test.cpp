// Exporting at any size: the tiled render equals one render of the whole canvas at the same
// size, and the file written band by band holds the same pixels.
#include "app/export.h"
#include "core/error.h"
#include "session/session_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace npr {
namespace {

std::unique_ptr<Canvas> paintedCanvas() {
    static const Session session =
        loadSession(std::filesystem::path(NPR_SOURCE_DIR) / "tests/data/tiny_session.json");
    auto canvas = std::make_unique<Canvas>(session.canvas);
    SessionRunner runner(session, *canvas);
    for (uint64_t f = 0; f < session.length; ++f) {
        runner.applyFrame(f);
        canvas->step();
    }
    return canvas;
}

TEST(Export, TilesEqualOneRenderOfTheWholeCanvas) {
    const auto canvas = paintedCanvas();
    ASSERT_GT(canvas->layers()[0]->primitives.liveCount(), 10u);
    const int w = 700, h = 525; // not a multiple of the tile: edge tiles are smaller
    const Image whole = renderCanvasHeadless(*canvas, w, h);
    std::vector<uint8_t> tiled(size_t(w) * size_t(h) * 4);
    int bands = 0, rows = 0;
    ExportOptions o;
    o.width = w, o.height = h, o.tile = 128;
    renderTiled(*canvas, o, [&](int y, int n, const uint8_t* pixels) {
        EXPECT_EQ(y, rows);
        std::copy(pixels, pixels + size_t(n) * size_t(w) * 4,
                  tiled.begin() + long(size_t(y) * size_t(w) * 4));
        rows += n, ++bands;
    });
    EXPECT_EQ(rows, h);
    EXPECT_EQ(bands, 5);
    size_t differ = 0, painted = 0;
    int worst = 0;
    for (size_t i = 0; i < tiled.size(); ++i) {
        const int want = int(std::lround(whole.pixels[i] * 255.0f));
        const int d = std::abs(int(tiled[i]) - want);
        differ += d > 0, worst = std::max(worst, d);
        painted += i % 4 == 0 && want != int(std::lround(whole.pixels[0] * 255.0f));
    }
    EXPECT_GT(painted, size_t(w * h / 20)); // the canvas is not blank
    // A tile's view starts at a canvas coordinate that is not a whole pixel (700 px from 320):
    // llvmpipe then rounds a few edge pixels of primitives crossing a seam the other way (seen:
    // 23 of 1.47 million samples, by one level). Anything more is a seam.
    EXPECT_LE(differ, tiled.size() / 10000) << "worst " << worst;
    std::printf("tiled vs whole: %zu of %zu samples differ, by at most %d\n", differ, tiled.size(),
                worst);
}

TEST(Export, TheFileIsWrittenBandByBand) {
    const auto canvas = paintedCanvas();
    const auto file = std::filesystem::path(NPR_TEST_OUT) / "export/print.png";
    ExportOptions o;
    o.width = 400, o.height = 300, o.tile = 64;
    exportCanvas(*canvas, file, o);
    const Image back = readImage(file);
    ASSERT_EQ(back.width, 400);
    ASSERT_EQ(back.height, 300);
    const Image whole = renderCanvasHeadless(*canvas, 400, 300);
    EXPECT_LE(compareImages(back, whole, 0.5f / 255).pixelsOver,
              400u * 300u / 2500u); // the seams' few edge pixels, as above
    // Sizes outside 1..65536 are refused before anything is drawn.
    o.width = 70000;
    EXPECT_THROW(exportCanvas(*canvas, file.parent_path() / "huge.png", o), InputError);
}

} // namespace
} // namespace npr
