// The tile sampler: the same bits as the tap-by-tap sampler for every record of every tile.
#include "canvas/batch_sampler.h"
#include "canvas/canvas.h"
#include "canvas/primitive_sampler.h"
#include "canvas/sampler_lanes.h"
#include "color/ryb.h"
#include "test_util.h"
#include "tools/dab.h"

#include <glm/glm.hpp>

#include <cstring>
#include <memory>
#include <random>

namespace npr {
namespace {

/// A canvas whose buffers hold a different value in every cell and channel (to the last cell)
/// and paint of every tool, the erase and motion buffers written where `instant` says; its
/// width and height are not multiples of a tile.
std::unique_ptr<Canvas> paintedCanvas(float scale, bool instant) {
    auto c = test::smallCanvas(650, 490, scale);
    BufferStack& s = c->activeStack();
    for (int y = 0; y < s.geometry().height; ++y)
        for (int x = 0; x < s.geometry().width; ++x) {
            const float fx = float(x) / float(s.geometry().width);
            const float fy = float(y) / float(s.geometry().height);
            s.colour.at(x, y) = {fx, fy, 1.0f - fx * fy};
            s.size.at(x, y) = 4.0f + float((x * 7 + y * 3) % 29);
            s.orientation.at(x, y) = {float(x % 7) - 3.0f, float(y % 5) - 2.0f};
            s.shape.at(x, y) = float((x + 2 * y) % 11) / 10.0f;
        }
    ToolSettings t;
    t.radius = 150;
    t.falloff = 1;
    for (int i = 0; i < 4; ++i) {
        t.tool = ToolKind(i);
        t.orientationMode = OrientationMode::Circular;
        t.colour = {0.3f, 0.8f, 0.1f};
        applyDab(c->activeStack(), t, {{120.0f + 140.0f * float(i), 240}, {1, 0}, {0, 0}},
                 c->stencils());
    }
    if (instant) {
        t.tool = ToolKind::Motion;
        t.motionMode = MotionMode::Attract;
        t.motionStep = 3;
        applyDab(c->activeStack(), t, {{400, 300}, {1, 0}, {2, 1}}, c->stencils());
        t.tool = ToolKind::Eraser;
        t.strength = 0.4f;
        applyDab(c->activeStack(), t, {{600, 450}, {1, 0}, {0, 0}}, c->stencils());
        // Halves at the ends of their range, which every path must read alike: subnormal
        // (the least, the largest, negative), negative zero, the least normal, the largest.
        const uint16_t ends[] = {0x0001, 0x03ff, 0x8001, 0x8000, 0x0400, 0x7bff};
        for (int y = 20; y < 60; ++y)
            for (int x = 20; x < 60; ++x) {
                s.erase.at(x, y).bits = ends[(x + y) % 6];
                s.motion.at(x, y).x.bits = ends[(3 * x + y) % 6];
                s.motion.at(x, y).y.bits = ends[(x + 2 * y) % 6];
            }
        s.erase.markDirtyCells(20, 20, 59, 59);
        s.motion.markDirtyCells(20, 20, 59, 59);
    }
    return c;
}

/// n records in tile t at random places, the tile's corners and edges among them.
std::vector<Primitive> recordsIn(const BufferGeometry& g, int t, uint32_t n, std::mt19937& rng) {
    const float span = g.tileSpan();
    const float x0 = float(t % g.tilesX) * span, y0 = float(t / g.tilesX) * span;
    const float x1 = std::min(x0 + span, float(g.canvasWidth));
    const float y1 = std::min(y0 + span, float(g.canvasHeight));
    std::uniform_real_distribution<float> ux(x0, x1), uy(y0, y1);
    std::vector<Primitive> ps(n);
    for (uint32_t i = 0; i < n; ++i) {
        ps[i].id = i * 13 + 5;
        ps[i].angle = 0.25f;
        ps[i].x = ux(rng), ps[i].y = uy(rng);
    }
    // Corners: the tile's first cell and, at the canvas's right and bottom, its last pixel.
    ps[0].x = x0, ps[0].y = y0;
    ps[1].x = std::nextafter(x1, x0), ps[1].y = std::nextafter(y1, y0);
    ps[2].x = x1, ps[2].y = y1;
    ps[3].x = x0, ps[3].y = std::nextafter(y1, y0);
    for (Primitive& p : ps) // what a store holds: records bucketed in the tile under them
        if (g.tileAt(p.x, p.y) != t)
            p.x = x0, p.y = y0;
    return ps;
}

void expectSameBits(const char* what, const float* a, const float* b, uint32_t n, int tile) {
    for (uint32_t i = 0; i < n; ++i)
        ASSERT_EQ(std::memcmp(&a[i], &b[i], 4), 0)
            << what << " of record " << i << " in tile " << tile << ": " << a[i] << " vs " << b[i];
}

struct Sampled {
    std::vector<float> size, angle, shape, erase, mx, my;
    std::vector<uint32_t> rgba;
    explicit Sampled(uint32_t n)
        : size(n), angle(n), shape(n), erase(n, -1), mx(n, -1), my(n, -1), rgba(n) {}
    SampledFields fields() { return {size.data(), angle.data(), shape.data(), rgba.data()}; }
    InstantFields instant() { return {erase.data(), mx.data(), my.data()}; }
};

/// How many records checkEveryTile and checkChangedEveryTile put in tile t: perTile, or where
/// it is 0 from 8 to 307 as t goes, so the samplers' vector lanes meet every count of their
/// last group of sixteen, with one chunk of records and two.
uint32_t recordsFor(uint32_t perTile, int t) {
    return perTile ? perTile : 8 + uint32_t(t * 37) % 300;
}

/// Samples every tile's records with sampleTile or, when `band` is not zero, from bands of
/// that many tiles (the tile row's rest at its end) with sampleBandTile, and checks them
/// against sampleBatch, tap by tap.
void checkEveryTile(float scale, bool instant, uint32_t perTile, bool jitter, int band = 0) {
    auto c = paintedCanvas(scale, instant);
    const BufferStack& s = c->activeStack();
    const BufferGeometry& g = s.geometry();
    LayerDefaults d;
    d.angleJitter = jitter ? 0.2f : 0.0f;
    d.sizeJitter = jitter ? 0.3f : 0.0f;
    d.opacity = 0.7f;
    auto scratch = std::make_unique<TileSamplerScratch>();
    TileBand tiles;
    std::mt19937 rng(11);
    int moving = 0;
    for (int t = 0; t < g.tileCount(); ++t) {
        const auto ps = recordsIn(g, t, recordsFor(perTile, t), rng);
        const uint32_t n = uint32_t(ps.size());
        const int tx = t % g.tilesX;
        if (band && tx % band == 0)
            packBand(s, t, std::min(band, g.tilesX - tx), true, tiles);
        const auto sample = [&](Sampled& out, const InstantFields* now) {
            return band ? sampleBandTile(s, d, tiles, tx % band, ps.data(), n, out.fields(), now,
                                         *scratch)
                        : sampleTile(s, d, t, ps.data(), n, out.fields(), now, *scratch);
        };
        Sampled want(n), got(n);
        sampleBatch(s, d, ps.data(), n, want.fields(), want.instant());
        const InstantFields gotInstant = got.instant();
        const bool any = sample(got, &gotInstant);
        expectSameBits("size", want.size.data(), got.size.data(), n, t);
        expectSameBits("angle", want.angle.data(), got.angle.data(), n, t);
        expectSameBits("shape", want.shape.data(), got.shape.data(), n, t);
        ASSERT_EQ(std::memcmp(want.rgba.data(), got.rgba.data(), n * 4), 0) << "tile " << t;
        bool nonzero = false;
        for (uint32_t i = 0; i < n; ++i)
            nonzero |= want.erase[i] != 0 || want.mx[i] != 0 || want.my[i] != 0;
        if (any) {
            ++moving;
            expectSameBits("erase", want.erase.data(), got.erase.data(), n, t);
            expectSameBits("motion x", want.mx.data(), got.mx.data(), n, t);
            expectSameBits("motion y", want.my.data(), got.my.data(), n, t);
        } else {
            ASSERT_FALSE(nonzero) << "tile " << t << " has erase or motion but said none";
        }
        // Without the instantaneous buffers the persistent fields are the same.
        Sampled plain(n);
        sample(plain, nullptr);
        expectSameBits("size", want.size.data(), plain.size.data(), n, t);
        ASSERT_EQ(std::memcmp(want.rgba.data(), plain.rgba.data(), n * 4), 0) << "tile " << t;
    }
    if (instant) {
        EXPECT_GT(moving, 0);
    } else if (perTile > 100) { // the block path looks at the cells; tap by tap answers true
        EXPECT_EQ(moving, 0);
    }
}

TEST(TileSampler, SameBitsAsTheTapByTapSamplerInEveryTileAtEveryScale) {
    // 300 records a tile take the block path in two chunks; 5 take the tap-by-tap one; 0, from
    // 8 to 307 as the tile goes. The block is copied float by float, then with AVX2 and AVX-512
    // where the CPU has them.
    const char* const names[] = {"plain", "AVX2", "AVX-512"};
    for (TileCopy copy : {TileCopy::Plain, TileCopy::Avx2, TileCopy::Avx512}) {
        if (!useTileCopy(copy))
            continue; // not on this CPU: the copies before were checked
        for (float scale : {1.0f, 0.5f, 0.25f})
            for (uint32_t perTile : {300u, 5u, 0u}) {
                SCOPED_TRACE(testing::Message() << names[int(copy)] << " copy, scale " << scale
                                                << ", " << perTile << " a tile");
                checkEveryTile(scale, false, perTile, true);
                checkEveryTile(scale, true, perTile, true);
                checkEveryTile(scale, true, perTile, false); // no jitter: no hashes
            }
        // Tiles sampled from bands of three (inside a tile row and at its right edge) and of
        // whole tile rows.
        for (float scale : {1.0f, 0.5f})
            for (int band : {3, 1000}) {
                SCOPED_TRACE(testing::Message() << names[int(copy)] << " copy, bands of " << band
                                                << ", scale " << scale);
                checkEveryTile(scale, true, 300, true, band);
                checkEveryTile(scale, false, 300, true, band);
                checkEveryTile(scale, true, 8, true, band); // as few as a band tile holds
                checkEveryTile(scale, false, 0, false, band);
            }
    }
    for (TileCopy best : {TileCopy::Avx512, TileCopy::Avx2, TileCopy::Plain})
        if (useTileCopy(best))
            break;
}

TEST(TileSampler, ARecordOutsideItsTileIsStillSampledWhereItIs) {
    auto c = paintedCanvas(0.5f, true);
    const BufferStack& s = c->activeStack();
    std::mt19937 rng(3);
    auto ps = recordsIn(s.geometry(), 40, 100, rng);
    ps[50].x = 400, ps[50].y = 300; // far from tile 40, in the attractor's motion
    const uint32_t n = uint32_t(ps.size());
    Sampled want(n), got(n);
    const LayerDefaults d;
    sampleBatch(s, d, ps.data(), n, want.fields(), want.instant());
    auto scratch = std::make_unique<TileSamplerScratch>();
    const InstantFields gotInstant = got.instant();
    ASSERT_TRUE(sampleTile(s, d, 40, ps.data(), n, got.fields(), &gotInstant, *scratch));
    expectSameBits("size", want.size.data(), got.size.data(), n, 40);
    expectSameBits("motion x", want.mx.data(), got.mx.data(), n, 40);
    EXPECT_NE(got.mx[50], 0.0f);
}

TEST(TileSampler, RequestsTheNextRecordsAsItSumsInsideThemAndAllOfThem) {
    // A tile of 300 records requests a line a record of what the caller set ahead: a shorter
    // range whole (and nothing past it), a longer one up to 300 lines, its rest by requestRest.
    auto c = paintedCanvas(0.5f, false);
    const BufferStack& s = c->activeStack();
    std::mt19937 rng(5);
    const auto ps = recordsIn(s.geometry(), 40, 300, rng);
    const uint32_t n = uint32_t(ps.size());
    const LayerDefaults d;
    auto scratch = std::make_unique<TileSamplerScratch>();
    Sampled want(n);
    ASSERT_FALSE(sampleTile(s, d, 40, ps.data(), n, want.fields(), nullptr, *scratch));
    for (const size_t nextRecords : {size_t(200), size_t(1000)}) {
        SCOPED_TRACE(testing::Message() << nextRecords << " records ahead");
        const std::vector<Primitive> next(nextRecords);
        const char* begin = reinterpret_cast<const char*>(next.data());
        const size_t bytes = nextRecords * sizeof(Primitive);
        scratch->ahead = begin;
        scratch->aheadBytes = bytes;
        Sampled got(n);
        ASSERT_FALSE(sampleTile(s, d, 40, ps.data(), n, got.fields(), nullptr, *scratch));
        const size_t requested = std::min(bytes, size_t(n) * 64);
        EXPECT_EQ(scratch->ahead, begin + requested);
        EXPECT_EQ(scratch->aheadBytes, bytes - requested);
        scratch->requestRest();
        EXPECT_EQ(scratch->aheadBytes, 0u);
        expectSameBits("size", want.size.data(), got.size.data(), n, 40);
        expectSameBits("angle", want.angle.data(), got.angle.data(), n, 40);
        ASSERT_EQ(std::memcmp(want.rgba.data(), got.rgba.data(), n * 4), 0);
    }
}

/// Records of every tile sampled once and set to what was sampled, then one field changed in
/// four of every six and a property set directly in every fifth (but in every seventh tile,
/// which keeps every record as sampled); sampled again with
/// SampledFields::changed (from bands of `band` tiles, or blocks if 0), the records it says
/// changed (and those findChanged finds) are those changedFields and the flags name, wherever
/// it says it found them, which is everywhere but where erase or motion act or the tile
/// samples tap by tap.
void checkChangedEveryTile(uint32_t perTile, bool jitter, int band) {
    auto c = paintedCanvas(0.5f, true);
    const BufferStack& s = c->activeStack();
    const BufferGeometry& g = s.geometry();
    LayerDefaults d;
    d.angleJitter = jitter ? 0.2f : 0.0f;
    d.sizeJitter = jitter ? 0.3f : 0.0f;
    auto scratch = std::make_unique<TileSamplerScratch>();
    TileBand tiles;
    std::mt19937 rng(17);
    int found = 0, notFound = 0, settle = 0, keep = 0, quiet = 0;
    for (int t = 0; t < g.tileCount(); ++t) {
        auto ps = recordsIn(g, t, recordsFor(perTile, t), rng);
        const auto n = uint32_t(ps.size());
        Sampled first(n);
        sampleBatch(s, d, ps.data(), n, first.fields());
        const bool untouched = t % 7 == 3;
        for (uint32_t j = 0; j < n; ++j) {
            Primitive& p = ps[j];
            p.size = first.size[j], p.angle = first.angle[j], p.shape = first.shape[j];
            p.rgba = first.rgba[j];
            if (untouched)
                continue;
            p.size += j % 6 == 1 ? 1.0f : 0.0f;
            p.angle += j % 6 == 2 ? 0.5f : 0.0f;
            p.shape += j % 6 == 3 ? 0.25f : 0.0f;
            p.rgba ^= j % 6 == 4 ? 1u : 0u;
            p.flags = j % 5 == 0 ? kPrimitiveDirectSize : 0;
        }
        const int tx = t % g.tilesX;
        if (band && tx % band == 0)
            packBand(s, t, std::min(band, g.tilesX - tx), true, tiles);
        Sampled got(n);
        std::vector<uint32_t> changed(n, 7);
        SampledFields fields = got.fields();
        fields.changed = changed.data();
        const InstantFields now = got.instant();
        const bool moving =
            band ? sampleBandTile(s, d, tiles, tx % band, ps.data(), n, fields, &now, *scratch)
                 : sampleTile(s, d, t, ps.data(), n, fields, &now, *scratch);
        // What the step must settle, by changedFields and the record's flags (not by the
        // samplers' own word-wise comparison), and findChanged's answer.
        std::vector<bool> need(n);
        for (uint32_t j = 0; j < n; ++j)
            need[j] = changedFields(ps[j], got.size[j], got.angle[j], got.shape[j], got.rgba[j]) ||
                      (ps[j].flags & kPrimitiveDirect);
        std::vector<uint32_t> byFindChanged(n, 7);
        findChanged(ps.data(), n, got.fields(), byFindChanged.data());
        for (uint32_t j = 0; j < n; ++j)
            ASSERT_EQ(byFindChanged[j] != 0, need[j])
                << "findChanged, record " << j << " of tile " << t;
        if (!scratch->changedFound) {
            ++notFound;
            ASSERT_TRUE(moving || recordsFor(perTile, t) < kTileBlockMinimum) << "tile " << t;
            continue;
        }
        ++found;
        ASSERT_FALSE(moving) << "tile " << t;
        bool anyNeeded = false;
        for (uint32_t j = 0; j < n; ++j) {
            ASSERT_EQ(changed[j] != 0, need[j]) << "record " << j << " of tile " << t;
            (need[j] ? settle : keep) += 1;
            anyNeeded |= need[j];
        }
        ASSERT_EQ(scratch->anyChanged, anyNeeded) << "tile " << t;
        quiet += !anyNeeded;
    }
    if (perTile < kTileBlockMinimum && !band) {
        EXPECT_EQ(found, 0); // tap by tap: no answer
    } else {
        EXPECT_GT(found, 0);
        EXPECT_GT(notFound, 0); // where erase or motion act
        EXPECT_GT(settle, 0);
        EXPECT_GT(keep, 0);
        EXPECT_GT(quiet, 0); // tiles where nothing changed, and anyChanged says so
    }
}

TEST(TileSampler, TheRecordsItFindsChangedAreFindChangedsInBlocksAndBands) {
    for (const bool jitter : {false, true}) {
        SCOPED_TRACE(jitter ? "jittered" : "no jitter");
        checkChangedEveryTile(300, jitter, 0);
        checkChangedEveryTile(5, jitter, 0);
        checkChangedEveryTile(300, jitter, 3);
        checkChangedEveryTile(8, jitter, 1000);
        checkChangedEveryTile(0, jitter, 1000);
    }
}

// The samplers' colour lanes (sampler_lanes.h) fold the RYB cube's edges whose corners agree
// and quantise without the second clamp packRgba makes (the cube's colours stay in [0, 1] to a
// few ulps): the bits must stay those of rybToRgb and packRgba, on a grid of the cube with its
// faces, beyond them (clamped first), and at random.
TEST(ColourLanes, GiveTheBitsOfRybToRgbAndPackRgba) {
    LayerDefaults d;
    d.opacity = 0.75f;
    const lanes::LaneConstants k(d);
    const auto expectSame = [&](glm::vec3 ryb) {
        const glm::vec3 rgb = rybToRgb(glm::clamp(ryb, 0.0f, 1.0f));
        ASSERT_EQ(lanes::finishColour(k, ryb.x, ryb.y, ryb.z),
                  packRgba(rgb.x, rgb.y, rgb.z, d.opacity))
            << ryb.x << ", " << ryb.y << ", " << ryb.z;
    };
    constexpr int kSteps = 64;
    for (int r = -2; r <= kSteps + 2; ++r)
        for (int y = -2; y <= kSteps + 2; ++y)
            for (int b = -2; b <= kSteps + 2; ++b)
                expectSame(glm::vec3(float(r), float(y), float(b)) / float(kSteps));
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < 200000; ++i)
        expectSame({unit(rng), unit(rng), unit(rng)});
}

} // namespace
} // namespace npr
