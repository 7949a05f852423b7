// One render node's frame as the wall grows: decode the parts it receives, apply them to its
// replica, upload what changed and draw its tile, on a 2800x2100 canvas of evenly spread
// 16-pixel primitives that all change colour every frame. A node holds and draws only the
// regions around its tile, so its frame should shrink with the tile: the goal is
// BM_NodeFrame/1000000/4 at most 0.15 of BM_NodeFrame/1000000/1, and what it submits to the GPU
// (primitives_submitted) close to its tile's share of the million.
#include "protocol/delta.h"
#include "protocol/quantize.h"
#include "protocol/regions.h"
#include "protocol/snapshot.h"
#include "render/headless_egl.h"
#include "render/renderer.h"
#include "replica_mirror.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace npr {
namespace {

constexpr float kWidth = 2800, kHeight = 2100;

/// n primitives on a grid over the canvas, 16 px across, with ids in row order.
std::vector<Primitive> spread(int64_t n) {
    const int columns = int(std::ceil(std::sqrt(double(n) * kWidth / kHeight)));
    const int rows = int((n + columns - 1) / columns);
    std::vector<Primitive> out;
    out.reserve(size_t(n));
    for (int64_t i = 0; i < n; ++i) {
        Primitive p;
        p.id = uint32_t(i + 1);
        p.kind = PrimitiveKind::Dot;
        p.x = (float(i % columns) + 0.5f) * kWidth / float(columns);
        p.y = (float(i / columns) + 0.5f) * kHeight / float(rows);
        p.size = 16, p.shape = 0.8f, p.rgba = 0xff336699u, p.flags = kPrimitiveAlive;
        out.push_back(wire::quantize(p));
    }
    return out;
}

/// The tiles of a side x side wall, side by side.
std::vector<CanvasRect> wallTiles(int side) {
    std::vector<CanvasRect> tiles;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
            tiles.push_back({float(x) * kWidth / float(side), float(y) * kHeight / float(side),
                             kWidth / float(side), kHeight / float(side)});
    return tiles;
}

/// The node of tile (row 1, column 1) and what the master sends it each frame.
struct NodeFixture {
    RegionGrid grid;
    std::vector<uint8_t> holds;
    std::vector<std::vector<Primitive>> byRegion; ///< the records the node holds, per region
    CanvasRect rect;
    uint64_t frame = 1;

    NodeFixture(int64_t n, int side) {
        const std::vector<CanvasRect> tiles = wallTiles(side);
        grid = RegionGrid(tiles, RegionGrid::kDefaultSmallestMargin, RegionGrid::kDefaultMargin);
        rect = tiles[size_t(side > 1 ? side + 1 : 0)];
        holds.assign(grid.global() + 1, 0);
        for (uint32_t r : grid.around(rect))
            holds[r] = 1;
        holds.back() = 1;
        byRegion.resize(grid.global() + 1);
        for (const Primitive& p : spread(n))
            if (const uint32_t r = grid.home(p); holds[r])
                byRegion[r].push_back(p);
    }

    Snapshot snapshot() const {
        Snapshot s;
        s.session = 1, s.frame = frame, s.canvasWidth = int(kWidth), s.canvasHeight = int(kHeight);
        s.layers = {{1, true, 1.0f}};
        s.grid = grid;
        s.records.resize(1);
        for (uint32_t r = 0; r <= grid.global(); ++r) {
            if (!holds[r])
                continue;
            if (r < grid.global())
                s.regions.push_back(r);
            uint64_t sum = 0;
            for (const Primitive& p : byRegion[r])
                sum += recordHash(1, p), s.records[0].push_back(p);
            if (r < grid.global())
                s.sums.push_back(sum), s.versions.push_back(0);
        }
        uint64_t global = 0;
        for (const Primitive& p : byRegion[grid.global()])
            global += recordHash(1, p);
        s.sums.push_back(global), s.versions.push_back(0);
        std::sort(s.records[0].begin(), s.records[0].end(),
                  [](const Primitive& a, const Primitive& b) { return a.id < b.id; });
        return s;
    }

    /// The next frame's parts for this node: every record it holds gets a new colour; the
    /// last part commits the frame to it (node id 0).
    std::vector<std::vector<uint8_t>> nextFrame(std::vector<uint32_t>& regions) {
        ++frame;
        regions.clear();
        std::vector<std::vector<PrimitiveUpdate>> updates;
        for (uint32_t r = 0; r < grid.global(); ++r) {
            if (!holds[r] || byRegion[r].empty())
                continue;
            auto& u = updates.emplace_back();
            for (Primitive& p : byRegion[r]) {
                p.rgba ^= 0x00010101u;
                u.push_back({kFieldColour, p});
            }
            regions.push_back(r);
        }
        std::vector<std::vector<uint8_t>> parts(regions.size());
        const uint32_t me = 0;
        for (size_t i = 0; i < regions.size(); ++i) {
            DeltaView d;
            d.session = 1, d.frame = frame, d.previous = lastPart, d.layer = 1;
            d.updated = updates[i];
            if (i + 1 == regions.size())
                d.commits = std::span(&me, 1);
            encodeDelta(d, parts[i]);
        }
        lastPart = frame;
        return parts;
    }
    uint64_t lastPart = 0; ///< every region held has a part every frame
};

void BM_NodeFrame(benchmark::State& state) {
    const int64_t n = state.range(0);
    const int side = int(state.range(1));
    NodeFixture fixture(n, side);
    HeadlessEgl context(480, 360);
    Renderer renderer;
    ReplicaMirror mirror;
    std::string error;
    if (!mirror.load(fixture.snapshot(), error))
        return state.SkipWithError(error.c_str());
    std::vector<DeltaFrame> decoded;
    std::vector<const DeltaFrame*> parts;
    std::vector<uint32_t> regions;
    const RenderView view{fixture.rect.x, fixture.rect.y, fixture.rect.width, fixture.rect.height};
    for (auto _ : state) {
        state.PauseTiming(); // the master's work, not the node's
        const auto bytes = fixture.nextFrame(regions);
        state.ResumeTiming();
        decoded.resize(bytes.size());
        parts.clear();
        for (size_t i = 0; i < bytes.size(); ++i) {
            if (!decodeDelta(bytes[i], decoded[i], error))
                return state.SkipWithError(error.c_str());
            decoded[i].region = regions[i];
            parts.push_back(&decoded[i]);
        }
        if (mirror.apply(parts, error) != Replica::Result::Applied)
            return state.SkipWithError(error.c_str());
        renderer.draw(mirror.drawList(), view, 480, 360, {1, 1, 1});
        Renderer::finish();
    }
    state.counters["primitives_held"] = double(mirror.replica().primitiveCount());
    state.counters["regions_held"] = double(mirror.replica().regions().size());
    // What the node gave the GPU, and that as a share of the canvas (a tile of a side x side
    // wall is 1 / side^2 of it, plus the margin regions around the tile).
    state.counters["primitives_submitted"] = double(renderer.submittedPrimitives());
    state.counters["share_submitted"] = double(renderer.submittedPrimitives()) / double(n);
    state.counters["tile_share"] = 1.0 / double(side * side);
}
BENCHMARK(BM_NodeFrame)
    ->Args({1000000, 1})
    ->Args({1000000, 4})
    ->Args({100000, 1})
    ->Args({100000, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

} // namespace
} // namespace npr

BENCHMARK_MAIN();
