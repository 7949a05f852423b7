// Renderer benchmarks: the paper's Table 1 workloads against this machine's fill-rate limit.
#include "render/fill_rate_probe.h"
#include "render/gpu_layer.h"
#include "render/headless_egl.h"
#include "render/renderer.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

namespace npr {
namespace {

/// One headless context per target size, kept for the whole run.
HeadlessEgl& contextFor(int w, int h) {
    static std::map<std::pair<int, int>, std::unique_ptr<HeadlessEgl>> contexts;
    auto& c = contexts[{w, h}];
    if (!c)
        c = std::make_unique<HeadlessEgl>(w, h);
    c->makeCurrent();
    return *c;
}

/// n strokes, each covering about 128x128 pixels of the target, over the whole canvas.
std::vector<Primitive> table1Strokes(int n, float canvasW, float canvasH, float scale) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> ux(0, canvasW), uy(0, canvasH), ua(0, 6.2831853f);
    std::vector<Primitive> v(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        Primitive& p = v[size_t(i)];
        p.id = uint32_t(i + 1);
        p.x = ux(rng);
        p.y = uy(rng);
        p.size = 128.0f / scale; // 128 target pixels across; shape 0 makes the quad square
        p.shape = 0;
        p.angle = ua(rng);
        p.rgba = packRgba(0.4f, 0.3f, 0.2f, 0.9f);
        p.texture = uint16_t(i % 4);
        p.flags = kPrimitiveAlive;
    }
    return v;
}

template <class F> double secondsPerFrame(F&& frame, int frames) {
    frame(); // warm up: shader compilation, texture upload
    Renderer::finish();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i)
        frame();
    Renderer::finish();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / frames;
}

/// Times whole frames of `layer` drawn 1:1 into a w x h target (after one frame to warm up:
/// shaders, textures), then the fill-rate probe's frames of its quads: fps, limit_fps and
/// ratio_to_limit.
void timeAgainstProbe(benchmark::State& state, Renderer& renderer, FillRateProbe& probe,
                      const RenderLayer& layer, int w, int h) {
    const RenderView view{0, 0, float(w), float(h)};
    renderer.draw(std::span(&layer, 1), view, w, h, {1, 1, 1});
    Renderer::finish();
    double ours = 0;
    int frames = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer.draw(std::span(&layer, 1), view, w, h, {1, 1, 1});
        Renderer::finish();
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(s);
        ours += s;
        ++frames;
    }
    const double limit =
        secondsPerFrame([&] { probe.draw(float(w), float(h), w, h); }, std::max(2, frames));
    const double perFrame = ours / frames;
    state.counters["fps"] = 1.0 / perFrame;
    state.counters["limit_fps"] = 1.0 / limit;
    state.counters["ratio_to_limit"] = perFrame / limit;
}

/// BM_Table1/<strokes>/<canvas width>: the canvas is rendered 1:1 into a target of its size.
void BM_Table1(benchmark::State& state) {
    const int n = int(state.range(0)), w = int(state.range(1)), h = w * 3 / 4;
    contextFor(w, h);
    Renderer renderer;
    FillRateProbe probe;
    const auto strokes = table1Strokes(n, float(w), float(h), 1.0f);
    probe.setQuads(strokes);
    const RenderLayer layer{strokes, true, 1.0f};
    timeAgainstProbe(state, renderer, probe, layer, w, h);
}
BENCHMARK(BM_Table1)
    ->ArgsProduct({{1000, 2000, 4000, 8000, 16000}, {1400, 2800}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

/// n lines of 64 control points, 12 px apart on a wandering path, 16 to 40 px wide, over a
/// 1400x1050 canvas rendered 1:1.
std::vector<Line> fillLines(int n, float w, float h) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Line> lines(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
        Line& l = lines[size_t(k)];
        l.id = uint32_t(k + 1);
        l.count = kLineMaxPoints;
        l.texture = uint16_t(k % 4);
        l.flags = kPrimitiveAlive;
        float x = u(rng) * w, y = u(rng) * h, a = u(rng) * 6.2831853f;
        for (int i = 0; i < kLineMaxPoints; ++i) {
            a += (u(rng) - 0.5f) * 0.4f;
            x = std::clamp(x + 12.0f * std::cos(a), 0.0f, w);
            y = std::clamp(y + 12.0f * std::sin(a), 0.0f, h);
            l.points[size_t(i)] = {x, y,    16 + 24 * u(rng),
                                   a, 0.3f, packRgba(0.3f, 0.4f, 0.5f, 0.9f)};
        }
    }
    return lines;
}

/// The fill-rate probe's quads for the same lines: one square per segment covering the
/// segment's area (its length times its mean width).
std::vector<Primitive> probeQuadsFor(const std::vector<Line>& lines) {
    std::vector<Primitive> quads;
    for (const Line& l : lines)
        for (int i = 0; i + 1 < l.count; ++i) {
            const LinePoint &a = l.points[size_t(i)], &b = l.points[size_t(i + 1)];
            Primitive q;
            q.id = uint32_t(quads.size() + 1);
            q.x = (a.x + b.x) / 2, q.y = (a.y + b.y) / 2;
            q.size = std::sqrt(std::hypot(b.x - a.x, b.y - a.y) * (a.size + b.size) / 2);
            q.texture = l.texture;
            q.rgba = a.rgba;
            q.flags = kPrimitiveAlive;
            quads.push_back(q);
        }
    return quads;
}

/// BM_LineFill/<lines>: a frame of lines only, against the fill-rate probe drawing the same
/// area as quads (ratio_to_limit as BM_Table1 reports it).
void BM_LineFill(benchmark::State& state) {
    const int n = int(state.range(0)), w = 1400, h = 1050;
    contextFor(w, h);
    Renderer renderer;
    FillRateProbe probe;
    const auto lines = fillLines(n, float(w), float(h));
    const auto quads = probeQuadsFor(lines);
    probe.setQuads(quads);
    const RenderLayer layer{{}, true, 1.0f, lines};
    timeAgainstProbe(state, renderer, probe, layer, w, h);
    state.counters["segments"] = double(quads.size());
}
BENCHMARK(BM_LineFill)
    ->Arg(256)
    ->Arg(1024)
    ->Arg(4096)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

} // namespace
} // namespace npr

namespace npr {
namespace {

/// BM_RenderCpu/100000: the CPU time the renderer spends on a frame of 100k primitives of
/// which 1% changed: finding the changed records, uploading them and issuing the draws.
/// On llvmpipe the "GPU" is this CPU too, and its vertex stage runs on the calling thread
/// inside the draw; that part is reported separately as llvmpipe_frame_ms.
void BM_RenderCpu(benchmark::State& state) {
    const int n = int(state.range(0));
    contextFor(64, 48);
    Renderer renderer;
    auto records = table1Strokes(n, 2800, 2100, 8.0f);
    GpuLayer layer;
    layer.reset(records);
    layer.flush();
    const GpuLayerRef ref{&layer, true, 1.0f};
    const RenderView view{0, 0, 2800, 2100};
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> pick(0, n - 1);
    size_t uploaded = 0;
    double llvmpipe = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < n / 100; ++i) {
            Primitive& p = records[size_t(pick(rng))];
            p.rgba ^= 0x00010101u;
            layer.update(p);
        }
        layer.flush();
        const auto t1 = std::chrono::steady_clock::now();
        renderer.draw(std::span(&ref, 1), view, 64, 48, {1, 1, 1});
        Renderer::finish();
        const auto t2 = std::chrono::steady_clock::now();
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        llvmpipe += std::chrono::duration<double, std::milli>(t2 - t1).count();
        uploaded += layer.uploadedBytes();
    }
    state.counters["uploaded_bytes_per_frame"] =
        benchmark::Counter(double(uploaded), benchmark::Counter::kAvgIterations);
    state.counters["llvmpipe_frame_ms"] =
        benchmark::Counter(llvmpipe, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RenderCpu)->Arg(100000)->UseManualTime()->Unit(benchmark::kMicrosecond);

} // namespace
} // namespace npr

BENCHMARK_MAIN();
