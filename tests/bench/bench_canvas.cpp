// Canvas benchmarks: the step with everything dirty, the step after one dab, and single dabs.
#include "bench_util.h"
#include "canvas/batch_sampler.h"
#include "canvas/canvas.h"
#include "image/image_io.h"
#include "tools/dab.h"
#include "tools/source_image.h"

#include <benchmark/benchmark.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include <omp.h>
#include <unistd.h>

namespace npr {
namespace {

/// Marks every persistent buffer dirty and steps, N times: every primitive is revisited each
/// step. With `instant`, erase and motion are marked too (and hold zeros, as they do between
/// steps), so the step also reads them to find that out.
void stepAllDirty(benchmark::State& state, int64_t n, float scale, bool instant = false) {
    auto canvas = populated(n, scale);
    for (auto _ : state) {
        BufferStack& stack = canvas->activeStack();
        stack.markAllDirty();
        if (instant) {
            stack.erase.markAllDirty();
            stack.motion.markAllDirty();
        }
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

/// BM_StepAllDirtyInstant/<N>: the same with erase and motion marked everywhere and zero (what
/// every all-dirty step read before markAllDirty left them alone): the cost of their scan.
void BM_StepAllDirtyInstant(benchmark::State& state) {
    stepAllDirty(state, state.range(0), 0.5f, true);
}
BENCHMARK(BM_StepAllDirtyInstant)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// BM_StepMemoryFloor/<N>: the least a step over N primitives with every buffer dirty could
/// take on this machine: one read of a block as large as N records plus every buffer of the
/// layout the issue that set the goal measured against (fp32 cells: 28 bytes persistent, 12
/// instantaneous, at buffer scale 0.5 of Figure 1's canvas; about 91 MB for a million; the
/// instantaneous buffers have since become binary16, 6 bytes, and the floor stays put), then
/// one write of the instantaneous part, with the step's threads. BM_StepAllDirty/N is compared
/// with it (goal: at most 2 times).
void BM_StepMemoryFloor(benchmark::State& state) {
    const BufferGeometry g = BufferGeometry::make(2800, 2100, 0.5f);
    const size_t persistent = g.cellCount() * 28, instant = g.cellCount() * 12;
    const size_t records = size_t(state.range(0)) * sizeof(Primitive);
    const size_t words = (records + persistent + instant) / sizeof(uint64_t);
    const size_t instantWords = instant / sizeof(uint64_t);
    std::vector<uint64_t, CellAllocator<uint64_t>> block(words, 1); // on 2 MB pages, as the buffers
    const int threads = omp_get_max_threads();
    uint64_t total = 0;
    for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : total)
        {
            const size_t tid = size_t(omp_get_thread_num()), nt = size_t(omp_get_num_threads());
            const size_t begin = words * tid / nt, end = words * (tid + 1) / nt;
            uint64_t sum = 0;
            for (size_t i = begin; i < end; ++i)
                sum += block[i];
            total += sum;
            const size_t ib = words - instantWords + instantWords * tid / nt,
                         ie = words - instantWords + instantWords * (tid + 1) / nt;
            std::memset(block.data() + ib, 0, (ie - ib) * sizeof(uint64_t));
        }
        benchmark::DoNotOptimize(total);
        benchmark::ClobberMemory();
    }
    const double bytes = double(words) * sizeof(uint64_t);
    state.SetBytesProcessed(int64_t(double(state.iterations()) * (bytes + double(instant))));
    state.counters["megabytes_read"] = bytes / 1e6;
    state.counters["megabytes_written"] = double(instant) / 1e6;
    state.counters["threads"] = threads;
}
BENCHMARK(BM_StepMemoryFloor)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// BM_SampleBand/<records a tile>: packBand and sampleBandTile over one band of 16 tiles, one
/// thread, everything in the second-level cache: the band sampler's own arithmetic, which the
/// memory traffic of other work on a shared machine moves less than it moves
/// BM_StepAllDirty/1000000 (whose density is /174; /160 and /176 are whole groups of the
/// sixteen vector lanes, /174 leaves fourteen records to the loops' remainders).
void BM_SampleBand(benchmark::State& state) {
    const BufferGeometry g = BufferGeometry::make(2800, 2100, 0.5f);
    BufferStack stack(g);
    fillVaried(stack);
    constexpr int kTiles = 16;
    const int first = 10 * g.tilesX + 20;
    const auto perTile = uint32_t(state.range(0));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> within(0.0f, g.tileSpan());
    std::vector<std::vector<Primitive>> records(kTiles);
    for (int i = 0; i < kTiles; ++i) {
        const float x0 = float((first + i) % g.tilesX) * g.tileSpan();
        const float y0 = float((first + i) / g.tilesX) * g.tileSpan();
        for (uint32_t j = 0; j < perTile; ++j) {
            Primitive p;
            p.x = x0 + within(rng), p.y = y0 + within(rng);
            p.id = uint32_t(i) * perTile + j;
            records[size_t(i)].push_back(p);
        }
    }
    std::vector<float> size(perTile), angle(perTile), shape(perTile);
    std::vector<uint32_t> rgba(perTile), changed(perTile);
    const SampledFields out{size.data(), angle.data(), shape.data(), rgba.data(), changed.data()};
    TileBand band;
    auto scratch = std::make_unique<TileSamplerScratch>();
    for (auto _ : state) {
        packBand(stack, first, kTiles, false, band);
        for (int i = 0; i < kTiles; ++i)
            sampleBandTile(stack, {}, band, i, records[size_t(i)].data(), perTile, out, nullptr,
                           *scratch);
        benchmark::DoNotOptimize(changed.data());
    }
    state.SetItemsProcessed(state.iterations() * kTiles * int64_t(perTile));
}
BENCHMARK(BM_SampleBand)->Arg(160)->Arg(174)->Arg(176)->Unit(benchmark::kMicrosecond);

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

/// BM_LineStep/<lines>: n lines of 64 control points wandering over the canvas, every buffer
/// dirty, so every point is sampled each step (compare ns_per_point with the ns per primitive of
/// BM_StepAllDirty/100000).
void BM_LineStep(benchmark::State& state) {
    const int64_t n = state.range(0);
    auto canvas = populated(0);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int64_t k = 0; k < n; ++k) {
        glm::vec2 p{u(rng) * 2800.0f, u(rng) * 2100.0f};
        float a = u(rng) * 6.2831853f;
        uint32_t id = canvas->beginLine(0, p);
        for (int i = 1; i < kLineMaxPoints; ++i) {
            a += (u(rng) - 0.5f) * 0.4f;
            p = glm::clamp(p + 12.0f * glm::vec2(std::cos(a), std::sin(a)), glm::vec2(0),
                           glm::vec2(2800, 2100));
            id = canvas->extendLine(id, 0, p);
        }
    }
    canvas->step();
    for (auto _ : state) {
        canvas->activeStack().markAllDirty();
        benchmark::DoNotOptimize(canvas->step().visited);
    }
    const double points = double(n) * kLineMaxPoints;
    state.SetItemsProcessed(int64_t(double(state.iterations()) * points));
    state.counters["points"] = points;
    state.counters["ns_per_point"] = benchmark::Counter(
        points * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LineStep)
    ->Arg(256)
    ->Arg(1563) // 100032 points: as many samples as BM_StepAllDirty/100000
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The step after one colour dab of `radius` somewhere new (and a colour that keeps changing),
/// at N primitives on Figure 1's canvas; the step alone is timed. With `warm`, the same place
/// was dabbed and stepped just before, so the step's records and cells are in cache.
void stepOneDab(benchmark::State& state, bool warm, float radius = 64.0f) {
    auto canvas = populated(state.range(0));
    ToolSettings tool;
    tool.tool = ToolKind::Colour;
    tool.radius = radius;
    tool.strength = 0.5f;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ux(100.0f, 2700.0f), uy(100.0f, 2000.0f);
    uint64_t visited = 0, updated = 0, tiles = 0, steps = 0;
    double seconds = 0;
    for (auto _ : state) {
        tool.colour = {float(steps % 7) / 7.0f, 0.5f, 0.2f};
        const DabInput at{{ux(rng), uy(rng)}, {0, 0}, {0, 0}};
        if (warm) {
            applyDab(canvas->activeStack(), tool, at, canvas->stencils());
            canvas->step();
            tool.colour.y = 0.3f;
        }
        applyDab(canvas->activeStack(), tool, at, canvas->stencils());
        const auto begin = std::chrono::steady_clock::now();
        const ChangeSet& c = canvas->step();
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        state.SetIterationTime(elapsed);
        seconds += elapsed;
        visited += c.visited;
        updated += c.updated.size();
        tiles += c.dirtyTiles;
        ++steps;
    }
    const double n = double(std::max<uint64_t>(steps, 1));
    state.counters["visited_per_step"] = double(visited) / n;
    state.counters["updated_per_step"] = double(updated) / n;
    state.counters["dirty_tiles_per_step"] = double(tiles) / n;
    if (updated > 0) // none with no records under the dab
        state.counters["ns_per_changed_primitive"] = seconds * 1e9 / double(updated);
    if (visited > 0)
        state.counters["ns_per_visited_primitive"] = seconds * 1e9 / double(visited);
}

/// BM_StepOneDab/<N>: its cost should follow what the dab changed, so ns_per_changed_primitive
/// stays flat as N grows (the dab itself is BM_Dab's).
void BM_StepOneDab(benchmark::State& state) {
    stepOneDab(state, false);
}
BENCHMARK(BM_StepOneDab)
    ->Arg(16000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

/// BM_StepOneDabWarm/<N>: the same with the step's records and cells in cache (/0: the cost of
/// a step with no records under the dab), which tells cache misses from the work per tile.
void BM_StepOneDabWarm(benchmark::State& state) {
    stepOneDab(state, true);
}
BENCHMARK(BM_StepOneDabWarm)
    ->Arg(0)
    ->Arg(16000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

/// BM_StepWideDab/<N>: BM_StepOneDab with the dab's radius grown as N falls (64 px at a
/// million, 506 at 16k), so every N changes about as many primitives (about 1.9 thousand):
/// its ns_per_changed_primitive against BM_StepOneDab's at the same N tells the work per step
/// and per tile from the work per record.
void BM_StepWideDab(benchmark::State& state) {
    stepOneDab(state, false, 64.0f * std::sqrt(1e6f / float(state.range(0))));
}
BENCHMARK(BM_StepWideDab)
    ->Arg(16000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

/// Dabs of `tool` at radius range(0) along a row of a full-resolution canvas (so R is in cells
/// too), the contact moving 3 px a dab (smear drags by it; the other tools ignore it).
void dabBench(benchmark::State& state, ToolSettings tool) {
    CanvasConfig config;
    config.bufferScale = 1.0f;
    Canvas canvas(config);
    canvas.addLayer("bench");
    tool.radius = float(state.range(0));
    tool.falloff = 2;
    tool.strength = 0.5f;
    float x = 400;
    for (auto _ : state) {
        applyDab(canvas.activeStack(), tool, {{x, 1000.0f}, {1, 0}, {3, 0}}, canvas.stencils());
        x = x > 2400 ? 400 : x + 3;
    }
    state.counters["cells"] = double(3.14159 * tool.radius * tool.radius);
}

/// One colour dab (three floats a cell, the widest buffer).
void BM_Dab(benchmark::State& state) {
    ToolSettings tool;
    tool.tool = ToolKind::Colour;
    dabBench(state, tool);
}
BENCHMARK(BM_Dab)->RangeMultiplier(2)->Range(16, 256)->Unit(benchmark::kMicrosecond);

/// The tools that process a buffer, on the colour buffer (the widest) at full resolution, as
/// BM_Dab (goal: within 2 times BM_Dab at the same radius); "All" blurs all four persistent
/// buffers.
void processDabBench(benchmark::State& state, ToolKind kind, ProcessBuffer buffer) {
    ToolSettings tool;
    tool.tool = kind;
    tool.buffer = buffer;
    dabBench(state, tool);
}
void BM_DabBlur(benchmark::State& state) {
    processDabBench(state, ToolKind::Blur, ProcessBuffer::Colour);
}
void BM_DabSharpen(benchmark::State& state) {
    processDabBench(state, ToolKind::Sharpen, ProcessBuffer::Colour);
}
void BM_DabSmear(benchmark::State& state) {
    processDabBench(state, ToolKind::Smear, ProcessBuffer::Colour);
}
void BM_DabBlurAll(benchmark::State& state) {
    processDabBench(state, ToolKind::Blur, ProcessBuffer::All);
}
BENCHMARK(BM_DabBlur)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DabSharpen)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DabSmear)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DabBlurAll)->Arg(128)->Unit(benchmark::kMicrosecond);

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

/// The tools of the instantaneous buffers, whose cells are halves: each cell read as a float,
/// blended, and rounded back (motion: away from the centre; erase: a probability).
void BM_DabMotion(benchmark::State& state) {
    ToolSettings tool;
    tool.tool = ToolKind::Motion;
    tool.motionMode = MotionMode::Repel;
    tool.motionStep = 4;
    dabBench(state, tool);
}
void BM_DabErase(benchmark::State& state) {
    ToolSettings tool;
    tool.tool = ToolKind::Eraser;
    tool.eraseProbability = 0.01f;
    dabBench(state, tool);
}
BENCHMARK(BM_DabMotion)->Arg(128)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DabErase)->Arg(128)->Unit(benchmark::kMicrosecond);

/// BM_LoadImageInto<Buffer>: the photograph into one buffer of Figure 1's canvas (2800x2100 at
/// buffer scale 0.5: 1400x1050 cells), all of loadImage: the file read, fitted, resized and,
/// for orientation, size and shape, its structure tensor (goal: under 300 ms for orientation).
void loadImageInto(benchmark::State& state, ImageTarget into) {
    CanvasConfig config;
    config.width = 2800, config.height = 2100, config.bufferScale = 0.5f;
    Canvas canvas(config);
    canvas.addLayer("bench");
    SourceImageOptions o;
    o.into = into;
    o.tensorScale = 12;
    const std::filesystem::path picture =
        std::filesystem::path(NPR_SOURCE_DIR) / "assets/images/chelsea.png";
    for (auto _ : state)
        loadSourceImage(picture, canvas.activeStack(), o);
    state.counters["cells"] = double(canvas.activeStack().geometry().cellCount());
}
void BM_LoadImageIntoColour(benchmark::State& state) {
    loadImageInto(state, ImageTarget::Colour);
}
void BM_LoadImageIntoOrientation(benchmark::State& state) {
    loadImageInto(state, ImageTarget::Orientation);
}
void BM_LoadImageIntoSize(benchmark::State& state) {
    loadImageInto(state, ImageTarget::Size);
}
void BM_LoadImageIntoShape(benchmark::State& state) {
    loadImageInto(state, ImageTarget::Shape);
}
/// The same with a photograph as large as the canvas (chelsea.png enlarged to 2800x2100): the
/// tensor then runs on every cell, after the luminance is reduced to the buffer's size.
void BM_LoadImageIntoOrientationLarge(benchmark::State& state) {
    CanvasConfig config;
    config.width = 2800, config.height = 2100, config.bufferScale = 0.5f;
    Canvas canvas(config);
    canvas.addLayer("bench");
    const std::filesystem::path large = std::filesystem::temp_directory_path() /
                                        ("npr-bench-large-" + std::to_string(::getpid()) + ".png");
    writeImage(large, resizeImage(readImage(std::filesystem::path(NPR_SOURCE_DIR) /
                                            "assets/images/chelsea.png"),
                                  2800, 2100));
    SourceImageOptions o;
    o.into = ImageTarget::Orientation;
    o.tensorScale = 12;
    for (auto _ : state)
        loadSourceImage(large, canvas.activeStack(), o);
    std::filesystem::remove(large);
}
BENCHMARK(BM_LoadImageIntoOrientationLarge)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadImageIntoColour)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadImageIntoOrientation)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadImageIntoSize)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadImageIntoShape)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace
} // namespace npr

BENCHMARK_MAIN();
