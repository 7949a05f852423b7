// Calibration benchmarks: what the warp-and-blend pass adds to every frame of a 1400x1050
// projector (identity, homography, bicubic mesh), computing a table's blend maps at start-up,
// and decoding one projector's structured-light captures.
#include "calibration/structured_light.h"
#include "calibration/wall_calibration.h"
#include "render/headless_egl.h"
#include "render/renderer.h"
#include "render/warp_blend_pass.h"
#include "tile_calibration.h"

#include <benchmark/benchmark.h>

#include <chrono>

namespace npr {
namespace {

WallConfig table() {
    WallConfig w;
    w.canvasWidth = 2800, w.canvasHeight = 2100;
    for (int i = 0; i < 4; ++i) {
        TileConfig t;
        t.id = i, t.region = "tile" + std::to_string(i);
        t.x = i % 2 ? 1280 : 0, t.y = i / 2 ? 960 : 0, t.width = 1520, t.height = 1140,
        t.outputWidth = 1400, t.outputHeight = 1050;
        w.tiles.push_back(t);
    }
    w.calibration.present = true;
    w.calibration.blackLevel = 0.002;
    return w;
}

/// The pass alone (the tile's offscreen picture already drawn), GPU time to finish.
void BM_WarpBlendPass(benchmark::State& state) {
    const int kind = int(state.range(0));
    HeadlessEgl context(1400, 1050);
    calib::Homography h;
    h.m = {1.05, 0.01, -0.03, 0.01, 1.05, -0.02, 0.02, -0.01, 1};
    std::vector<std::pair<int, calib::TileWarp>> warps;
    if (kind == 1)
        warps.push_back({0, calib::TileWarp::homography(h)});
    if (kind == 2) {
        calib::WarpMesh mesh = calib::TileWarp::homography(h).toMesh(45, 34);
        mesh.interpolation = calib::Interpolation::Cubic;
        warps.push_back({0, calib::TileWarp::fromMesh(std::move(mesh))});
    }
    const calib::WallCalibration cal = calib::layoutCalibration(table(), warps);
    WarpBlendPass pass;
    pass.set(toPass(cal.tiles[0]));
    pass.begin(1400, 1050);
    pass.apply(1400, 1050);
    Renderer::finish();
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        pass.begin(1400, 1050);
        pass.apply(1400, 1050);
        Renderer::finish();
        state.SetIterationTime(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    state.SetLabel(kind == 0 ? "identity" : kind == 1 ? "homography" : "bicubic mesh 45x34");
    state.counters["megapixels_per_s"] = benchmark::Counter(
        1400.0 * 1050 * double(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WarpBlendPass)->Arg(0)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);

/// A render node's start-up: the table's alpha and beta maps at full projector resolution.
void BM_LayoutCalibration(benchmark::State& state) {
    const WallConfig w = table();
    for (auto _ : state)
        benchmark::DoNotOptimize(calib::layoutCalibration(w));
    state.SetLabel("4 tiles, 1400x1050 alpha + beta");
}
BENCHMARK(BM_LayoutCalibration)->Unit(benchmark::kMillisecond);

/// Decoding one projector's 50 pictures from a 1280x960 camera.
void BM_DecodeCaptures(benchmark::State& state) {
    const calib::PatternSequence s = calib::PatternSequence::make(1400, 1050);
    std::vector<Image> shots;
    for (int k = 0; k < s.count(); ++k) {
        Image full = s.light(k), crop;
        crop.width = 1280, crop.height = 960, crop.channels = 1;
        for (int y = 0; y < 960; ++y)
            crop.pixels.insert(crop.pixels.end(), full.row(y + 40), full.row(y + 40) + 1280);
        shots.push_back(std::move(crop));
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(calib::decodeCaptures(s, shots));
    state.SetLabel("50 pictures of 1280x960");
}
BENCHMARK(BM_DecodeCaptures)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace npr

BENCHMARK_MAIN();
