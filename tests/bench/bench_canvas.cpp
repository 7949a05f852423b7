// Canvas benchmarks: the step with everything dirty, the step after one dab, and single dabs.
#include "bench_util.h"
#include "canvas/canvas.h"
#include "tools/dab.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <random>

namespace npr {
namespace {

/// Marks every buffer dirty and steps, N times: every primitive is revisited each step.
void stepAllDirty(benchmark::State& state, int64_t n, float scale) {
    auto canvas = populated(n, scale);
    for (auto _ : state) {
        canvas->activeStack().markAllDirty();
        benchmark::DoNotOptimize(canvas->step().visited);
    }
    state.SetItemsProcessed(state.iterations() * n);
    state.counters["primitives"] = double(n);
}

void BM_StepAllDirty(benchmark::State& state) {
    stepAllDirty(state, state.range(0), 0.5f);
}
BENCHMARK(BM_StepAllDirty)
    ->Arg(16000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The same at 1M primitives for each buffer resolution: /1 full, /2 (the default), /4.
void BM_StepAllDirtyScale(benchmark::State& state) {
    stepAllDirty(state, state.range(0), 1.0f / float(state.range(1)));
}
BENCHMARK(BM_StepAllDirtyScale)
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Args({1000000, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_StepOneDab(benchmark::State& state) {
    auto canvas = populated(state.range(0));
    ToolSettings tool;
    tool.tool = ToolKind::Colour;
    tool.radius = 64;
    tool.strength = 0.5f;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ux(100.0f, 2700.0f), uy(100.0f, 2000.0f);
    uint64_t visited = 0, updated = 0;
    for (auto _ : state) {
        // One dab somewhere new each step (and a colour that keeps changing), then the step.
        tool.colour = {float(state.iterations() % 7) / 7.0f, 0.5f, 0.2f};
        applyDab(canvas->activeStack(), tool, {{ux(rng), uy(rng)}, {0, 0}, {0, 0}},
                 canvas->stencils());
        const ChangeSet& c = canvas->step();
        visited += c.visited;
        updated += c.updated.size();
    }
    state.counters["visited_per_step"] =
        benchmark::Counter(double(visited), benchmark::Counter::kAvgIterations);
    state.counters["updated_per_step"] =
        benchmark::Counter(double(updated), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_StepOneDab)
    ->Arg(16000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

/// One colour dab (three floats a cell, the widest buffer) with buffers at full canvas
/// resolution, so R is in cells too.
void BM_Dab(benchmark::State& state) {
    CanvasConfig config;
    config.bufferScale = 1.0f;
    Canvas canvas(config);
    canvas.addLayer("bench");
    ToolSettings tool;
    tool.tool = ToolKind::Colour;
    tool.radius = float(state.range(0));
    tool.falloff = 2;
    tool.strength = 0.5f;
    float x = 400;
    for (auto _ : state) {
        applyDab(canvas.activeStack(), tool, {{x, 1000.0f}, {0, 0}, {0, 0}}, canvas.stencils());
        x = x > 2400 ? 400 : x + 3;
    }
    state.counters["cells"] = double(3.14159 * tool.radius * tool.radius);
}
BENCHMARK(BM_Dab)->RangeMultiplier(2)->Range(16, 256)->Unit(benchmark::kMicrosecond);

/// The same for radial orientation, the costliest per cell (a normalisation per cell).
void BM_DabRadial(benchmark::State& state) {
    CanvasConfig config;
    config.bufferScale = 1.0f;
    Canvas canvas(config);
    canvas.addLayer("bench");
    ToolSettings tool;
    tool.tool = ToolKind::Orientation;
    tool.orientationMode = OrientationMode::Radial;
    tool.radius = float(state.range(0));
    float x = 400;
    for (auto _ : state) {
        applyDab(canvas.activeStack(), tool, {{x, 1000.0f}, {0, 0}, {0, 0}}, canvas.stencils());
        x = x > 2400 ? 400 : x + 3;
    }
}
BENCHMARK(BM_DabRadial)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);

} // namespace
} // namespace npr

BENCHMARK_MAIN();
