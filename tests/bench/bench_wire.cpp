// Wire benchmarks: bytes per changed primitive over the figure1 session, delta encode and
// decode rates, and a late join of a 100k-primitive canvas up to its first rendered frame.
#include "bench_util.h"
#include "broadcast/wire_view.h"
#include "protocol/delta.h"
#include "protocol/snapshot.h"
#include "render/gpu_layer.h"
#include "render/headless_egl.h"
#include "render/renderer.h"
#include "replica.h"
#include "session/session_runner.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>
#include <zstd.h>

namespace npr {
namespace {

/// The figure1 session from start to end, every step's parts encoded (one node holding the
/// whole canvas): bytes on the wire per changed primitive (created, updated or removed),
/// message headers included.
void BM_Figure1Wire(benchmark::State& state) {
    const Session session =
        loadSession(std::filesystem::path(NPR_SOURCE_DIR) / "configs/sessions/figure1.json");
    for (auto _ : state) {
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        const CanvasRect whole{0, 0, float(session.canvas.width), float(session.canvas.height)};
        FrameEncoder encoder(RegionGrid(std::span(&whole, 1), 16, 256));
        encoder.reset(canvas);
        std::vector<uint8_t> holds(encoder.grid().global() + 1, 1);
        const NodeRegions node{0, &holds};
        double total = 0, created = 0, updated = 0, removed = 0, encodeSeconds = 0, zsum = 0;
        for (uint64_t f = 0; f < session.length; ++f) {
            runner.applyFrame(f);
            const ChangeSet& c = canvas.step();
            const auto t0 = std::chrono::steady_clock::now();
            const auto parts = encoder.encode(canvas, c, 1, f % 30 == 0, std::span(&node, 1));
            encodeSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            for (const WirePart& part : parts) {
                const std::vector<uint8_t>& bytes = part.bytes;
                total += double(bytes.size() + part.topic.size());
                std::vector<uint8_t> z(ZSTD_compressBound(bytes.size()));
                zsum += double(bytes.size() > 64 ? ZSTD_compress(z.data(), z.size(), bytes.data(),
                                                                 bytes.size(), 1)
                                                 : bytes.size());
            }
            created += double(c.created.size());
            updated += double(c.updated.size());
            removed += double(c.removed.size());
        }
        state.SetIterationTime(encodeSeconds);
        const double changed = created + updated + removed;
        state.counters["bytes_per_update"] = total / changed;
        state.counters["zstd_bytes_per_update"] = zsum / changed;
        state.counters["frames"] = double(session.length);
        state.counters["created"] = created;
        state.counters["updated"] = updated;
        state.counters["removed"] = removed;
        state.counters["wire_MB"] = total / 1e6;
        state.counters["MB_per_s_at_30Hz"] = total / double(session.length) * 30.0 / 1e6;
    }
}
BENCHMARK(BM_Figure1Wire)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

/// 100k updates shaped like a painting step: ids ascending within tiles with small gaps, and
/// the field mix of colour, orientation and size tools.
std::vector<PrimitiveUpdate> paintingUpdates(size_t n) {
    std::mt19937 rng(9);
    std::vector<PrimitiveUpdate> out(n);
    uint32_t id = 1;
    for (size_t i = 0; i < n; ++i) {
        id += 1 + rng() % 6;
        if (i % 64 == 0)
            id -= rng() % 4000; // the next tile
        Primitive& p = out[i].state;
        p.id = id;
        p.x = float(rng() % 2800) + 0.37f;
        p.y = float(rng() % 2100) + 0.61f;
        p.size = float(8 + rng() % 40);
        p.angle = float(rng() % 628) / 100.0f;
        p.shape = 0.5f;
        p.rgba = uint32_t(rng());
        const uint32_t r = rng() % 10;
        out[i].mask = uint8_t(r < 5   ? kFieldColour
                              : r < 8 ? kFieldAngle
                                      : kFieldColour | kFieldSize | kFieldAngle);
    }
    return out;
}

void BM_DeltaEncode(benchmark::State& state) {
    const auto updates = paintingUpdates(size_t(state.range(0)));
    DeltaView d;
    d.updated = updates;
    std::vector<uint8_t> bytes;
    for (auto _ : state) {
        encodeDelta(d, bytes);
        benchmark::DoNotOptimize(bytes.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
    state.counters["bytes_per_update"] = double(bytes.size()) / double(state.range(0));
}
BENCHMARK(BM_DeltaEncode)->Arg(100000)->Unit(benchmark::kMicrosecond);

void BM_DeltaDecode(benchmark::State& state) {
    const auto updates = paintingUpdates(size_t(state.range(0)));
    DeltaView d;
    d.updated = updates;
    std::vector<uint8_t> bytes;
    encodeDelta(d, bytes);
    DeltaFrame frame;
    std::string error;
    for (auto _ : state) {
        if (!decodeDelta(bytes, frame, error))
            state.SkipWithError(error.c_str());
        benchmark::DoNotOptimize(frame.updated.data());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DeltaDecode)->Arg(100000)->Unit(benchmark::kMicrosecond);

/// A node joining late: the master makes and compresses a snapshot, the node decodes it,
/// loads its replica, uploads the layer and renders its first frame (a 1400x1050 tile).
void BM_LateJoin(benchmark::State& state) {
    const auto canvas = populated(state.range(0));
    HeadlessEgl context(1400, 1050);
    Renderer renderer;
    size_t snapshotBytes = 0;
    const CanvasRect whole{0, 0, float(canvas->config().width), float(canvas->config().height)};
    FrameEncoder encoder(RegionGrid(std::span(&whole, 1), 16, 256));
    encoder.reset(*canvas);
    for (auto _ : state) {
        const std::vector<uint8_t> bytes =
            encodeSnapshot(makeSnapshot(*canvas, encoder, 1, "{}", encoder.grid().all()));
        snapshotBytes = bytes.size();
        Snapshot s;
        std::string error;
        if (!decodeSnapshot(bytes, s, error))
            state.SkipWithError(error.c_str());
        Replica replica;
        if (!replica.load(std::move(s), error))
            state.SkipWithError(error.c_str());
        std::vector<std::unique_ptr<GpuLayer>> gpu;
        std::vector<GpuLayerRef> refs;
        for (const ReplicaLayer& l : replica.layers()) {
            gpu.push_back(std::make_unique<GpuLayer>());
            gpu.back()->reset(l.records);
            gpu.back()->flush();
            refs.push_back({gpu.back().get(), l.info.visible, l.info.opacity});
        }
        renderer.draw(refs, RenderView{1400, 1050, 1400, 1050}, 1400, 1050, {1, 1, 1});
        Renderer::finish();
    }
    state.counters["snapshot_MB"] = double(snapshotBytes) / 1e6;
    state.counters["primitives"] = double(state.range(0));
}
BENCHMARK(BM_LateJoin)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace
} // namespace npr

BENCHMARK_MAIN();
