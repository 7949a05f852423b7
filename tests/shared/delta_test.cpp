// The delta and snapshot codecs: round trips, quantisation, and refusal of broken input.
#include "protocol/delta.h"
#include "protocol/message.h"
#include "protocol/quantize.h"
#include "protocol/snapshot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace npr {
namespace {

Primitive randomPrimitive(std::mt19937& rng, uint32_t id) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Primitive p;
    p.id = id;
    p.kind = PrimitiveKind(rng() % 4);
    p.texture = uint16_t(rng() % 7);
    p.x = u(rng) * 2800.0f - 50.0f;
    p.y = u(rng) * 2100.0f;
    p.size = 2.0f + u(rng) * 120.0f;
    p.angle = (u(rng) - 0.5f) * 20.0f;
    p.shape = u(rng);
    p.rgba = uint32_t(rng());
    p.flags = kPrimitiveAlive;
    return p;
}

TEST(Quantize, ErrorsStayWithinHalfAStepAndQuantizingTwiceChangesNothing) {
    std::mt19937 rng(3);
    for (uint32_t i = 1; i < 2000; ++i) {
        const Primitive p = randomPrimitive(rng, i), q = wire::quantize(p);
        EXPECT_LE(std::abs(q.x - p.x), 0.5f / wire::kPositionScale + 1e-4f);
        EXPECT_LE(std::abs(q.size - p.size), 0.5f / wire::kSizeScale + 1e-5f);
        EXPECT_NEAR(std::cos(q.angle), std::cos(p.angle),
                    0.5f * wire::kTurn / wire::kAngleSteps + 1e-5f);
        EXPECT_NEAR(std::sin(q.angle), std::sin(p.angle),
                    0.5f * wire::kTurn / wire::kAngleSteps + 1e-5f);
        EXPECT_NEAR(q.shape, p.shape, 1e-4f);
        const Primitive qq = wire::quantize(q);
        EXPECT_EQ(std::memcmp(&qq, &q, sizeof q), 0);
    }
    Primitive wild;
    wild.x = std::numeric_limits<float>::quiet_NaN();
    wild.y = 1e30f;
    wild.size = -5;
    wild.angle = std::numeric_limits<float>::infinity();
    const Primitive q = wire::quantize(wild);
    EXPECT_EQ(q.x, 0.0f);
    EXPECT_EQ(q.y, float((1 << 23) - 1) / wire::kPositionScale);
    EXPECT_EQ(q.size, 0.0f);
    EXPECT_EQ(q.angle, 0.0f);
}

struct DeltaFixture : ::testing::Test {
    std::mt19937 rng{11};
    std::vector<Primitive> created;
    std::vector<uint32_t> createdLayer;
    std::vector<PrimitiveUpdate> updated;
    std::vector<uint32_t> removed{900, 17, 18, 5000};
    std::vector<WireLayer> layers{{3, true, 1.0f}, {1, false, 0.35f}};
    std::vector<uint32_t> commits{2, 7, 1023};
    DeltaView view() {
        for (uint32_t i = 0; i < 50; ++i)
            created.push_back(randomPrimitive(rng, 1000 + i)),
                createdLayer.push_back(i % 2 ? 3 : 1);
        for (uint32_t i = 0; i < 300; ++i) {
            const uint8_t mask = uint8_t(1 + rng() % kFieldAll);
            updated.push_back({mask, randomPrimitive(rng, uint32_t(rng() % 990))});
        }
        DeltaView d;
        d.session = 0xabcdef;
        d.frame = 77;
        d.previous = 70;
        d.global = true;
        d.hasSum = true;
        d.sum = 0x1234;
        d.headerDigest = 0x5678;
        d.commits = commits;
        d.layers = &layers;
        d.background = {0.25f, 0.5f, 1.0f};
        d.created = created;
        d.createdLayer = createdLayer;
        d.layer = 3;
        d.updated = updated;
        d.removed = removed;
        return d;
    }
};

TEST_F(DeltaFixture, RoundTripCarriesEveryMaskedFieldQuantised) {
    std::vector<uint8_t> bytes;
    encodeDelta(view(), bytes);
    DeltaFrame f;
    std::string error;
    ASSERT_TRUE(decodeDelta(bytes, f, error)) << error;
    EXPECT_EQ(f.session, 0xcdefu); // the run's tag
    EXPECT_EQ(f.frame, 77u);
    EXPECT_EQ(f.previous, 70u);
    EXPECT_TRUE(f.global && f.hasSum && f.commit && !f.commitAll);
    EXPECT_EQ(f.sum, 0x1234u);
    EXPECT_EQ(f.headerDigest, 0x5678u);
    EXPECT_EQ(f.commits, commits);
    EXPECT_TRUE(f.commitsTo(1023) && !f.commitsTo(3));
    ASSERT_TRUE(f.hasLayers);
    EXPECT_EQ(f.layers, layers);
    EXPECT_EQ(f.background, (std::array<float, 3>{0.25f, 0.5f, 1.0f}));
    EXPECT_EQ(f.layer, 3u);
    ASSERT_EQ(f.created.size(), created.size());
    for (size_t i = 0; i < created.size(); ++i) {
        const Primitive q = wire::quantize(created[i]);
        EXPECT_EQ(std::memcmp(&f.created[i], &q, sizeof q), 0) << i;
        EXPECT_EQ(f.createdLayer[i], createdLayer[i]);
    }
    ASSERT_EQ(f.updated.size(), updated.size());
    for (size_t i = 0; i < updated.size(); ++i) {
        Primitive expect, got;
        applyUpdate(expect, {updated[i].mask, wire::quantize(updated[i].state)});
        applyUpdate(got, f.updated[i]);
        EXPECT_EQ(f.updated[i].mask, updated[i].mask);
        EXPECT_EQ(f.updated[i].state.id, updated[i].state.id);
        EXPECT_EQ(std::memcmp(&got, &expect, sizeof got), 0) << i;
    }
    EXPECT_EQ(f.removed, removed);
}

TEST_F(DeltaFixture, ARegionsPartIsSmallAndCarriesNoGlobalState) {
    // A region's part without a check: flags, frame and the step back to its previous part,
    // then the records; a frame where one region changed costs the header and a few bytes.
    DeltaView d;
    d.frame = 100000;
    d.previous = 99999;
    std::vector<PrimitiveUpdate> one{{kFieldColour, randomPrimitive(rng, 5)}};
    d.updated = one;
    std::vector<uint8_t> bytes;
    encodeDelta(d, bytes);
    EXPECT_LE(bytes.size(), kWireHeaderSize + 1 + 3 + 1 + 3 + 6);
    // Layers are the global part's: a region's part that carries them is refused.
    encodeDelta(view(), bytes);
    bytes[kWireHeaderSize] &= uint8_t(~1); // the global flag off, the layers' on
    sealMessage(MessageType::Delta, bytes);
    DeltaFrame f;
    std::string error;
    EXPECT_FALSE(decodeDelta(bytes, f, error));
    EXPECT_NE(error.find("only the global part"), std::string::npos) << error;
    // Every node at once, in the commit: no list.
    DeltaView all;
    all.commitAll = true;
    all.frame = 3;
    encodeDelta(all, bytes);
    ASSERT_TRUE(decodeDelta(bytes, f, error)) << error;
    EXPECT_TRUE(f.commitsTo(12345));
}

TEST_F(DeltaFixture, AColourUpdateCostsAboutSixBytes) {
    std::vector<PrimitiveUpdate> colours;
    for (uint32_t i = 0; i < 1000; ++i)
        colours.push_back({kFieldColour, randomPrimitive(rng, 10 + 3 * i)});
    DeltaView d;
    d.updated = colours;
    std::vector<uint8_t> bytes;
    encodeDelta(d, bytes);
    EXPECT_LE(bytes.size(), 1000u * 6 + 64); // id difference 1 byte, mask 1, RGBA 4
}

TEST_F(DeltaFixture, NeighboursThatDifferOnlyByIdCostFiveBytes) {
    // Found by the fuzzer: the decoder's count check once assumed six bytes a record.
    std::vector<Primitive> same(100, randomPrimitive(rng, 1));
    for (uint32_t i = 0; i < same.size(); ++i)
        same[i].id = 500 + i;
    DeltaView d;
    d.created = same;
    std::vector<uint8_t> bytes;
    encodeDelta(d, bytes);
    DeltaFrame f;
    std::string error;
    ASSERT_TRUE(decodeDelta(bytes, f, error)) << error;
    ASSERT_EQ(f.created.size(), same.size());
    EXPECT_EQ(f.created.back().id, 599u);
    EXPECT_LE(bytes.size(), kWireHeaderSize + 64 + 99 * 5);
}

TEST_F(DeltaFixture, EveryTruncationIsRefusedWithAReason) {
    std::vector<uint8_t> bytes;
    encodeDelta(view(), bytes);
    DeltaFrame f;
    std::string error;
    for (size_t n = 0; n < bytes.size(); n += 7) {
        EXPECT_FALSE(decodeDelta(std::span(bytes.data(), n), f, error));
        EXPECT_FALSE(error.empty());
    }
    // Past the checksum: the payload decoder alone must refuse every truncation with a reason.
    const auto payload = std::span(bytes).subspan(kWireHeaderSize);
    for (size_t n = 0; n < payload.size(); ++n) {
        error.clear();
        EXPECT_FALSE(decodeDeltaPayload(payload.first(n), f, error)) << n;
        EXPECT_NE(error.find("delta frame"), std::string::npos);
    }
}

TEST_F(DeltaFixture, LyingCountsCannotMakeTheDecoderAllocate) {
    std::vector<uint8_t> payload{2, 5, 0}; // flags: created primitives follow; frame 5, back 0
    for (uint8_t b : {0xff, 0xff, 0xff, 0xff, 0x0f})
        payload.push_back(b); // 4 billion of them
    DeltaFrame f;
    std::string error;
    EXPECT_FALSE(decodeDeltaPayload(payload, f, error));
    EXPECT_NE(error.find("created primitive count"), std::string::npos) << error;
}

TEST(Snapshot, RoundTripAndValidation) {
    std::mt19937 rng(5);
    Snapshot s;
    s.session = 9;
    s.frame = 1234;
    s.canvasWidth = 2800;
    s.canvasHeight = 2100;
    s.scene = R"({"strokes": []})";
    s.layers = {{1, true, 1.0f}, {4, true, 0.35f}};
    const std::vector<CanvasRect> tiles{{0, 0, 1500, 1100}, {1300, 1000, 1500, 1100}};
    s.grid = RegionGrid(tiles, 16, 256);
    ASSERT_GE(s.grid.count(), 4u);
    s.regions = {0, 2, 3};
    s.sums = {1, 2, 3, 4};
    s.versions = {1000, 1100, 1200, 1234};
    s.records.resize(2);
    for (uint32_t i = 1; i < 3000; ++i)
        s.records[i % 2].push_back(wire::quantize(randomPrimitive(rng, i)));
    const auto bytes = encodeSnapshot(s);
    Snapshot out;
    std::string error;
    ASSERT_TRUE(decodeSnapshot(bytes, out, error)) << error;
    EXPECT_EQ(out.session, 9u);
    EXPECT_EQ(out.frame, 1234u);
    EXPECT_EQ(out.canvasWidth, 2800);
    EXPECT_EQ(out.scene, s.scene);
    EXPECT_EQ(out.layers, s.layers);
    EXPECT_EQ(out.grid, s.grid);
    EXPECT_EQ(out.regions, s.regions);
    EXPECT_EQ(out.sums, s.sums);
    EXPECT_EQ(out.versions, s.versions);
    ASSERT_EQ(out.records.size(), 2u);
    for (size_t l = 0; l < 2; ++l) {
        ASSERT_EQ(out.records[l].size(), s.records[l].size());
        EXPECT_EQ(std::memcmp(out.records[l].data(), s.records[l].data(),
                              s.records[l].size() * sizeof(Primitive)),
                  0);
    }
    // A truncated message, and a well-framed but damaged body, are refused and `out` is kept.
    EXPECT_FALSE(decodeSnapshot(std::span(bytes).first(bytes.size() - 3), out, error));
    auto damaged = bytes;
    damaged[kWireHeaderSize + 30] ^= 0x55;
    sealMessage(MessageType::Snapshot, damaged);
    EXPECT_FALSE(decodeSnapshot(damaged, out, error));
    EXPECT_NE(error.find("snapshot"), std::string::npos) << error;
    EXPECT_EQ(out.frame, 1234u);
    EXPECT_EQ(out.records[0].size(), s.records[0].size());
}

TEST(Snapshot, ARegionHeldThatIsNoRegionOfTheGridIsRefused) {
    Snapshot s;
    s.canvasWidth = 800, s.canvasHeight = 600;
    const std::vector<CanvasRect> tiles{{0, 0, 800, 600}};
    s.grid = RegionGrid(tiles, 16, 64);
    s.regions = {s.grid.count()}; // one past the last
    s.sums = {0, 0};
    s.versions = {0, 0};
    Snapshot out;
    std::string error;
    EXPECT_FALSE(decodeSnapshot(encodeSnapshot(s), out, error));
    EXPECT_NE(error.find("regions held"), std::string::npos) << error;
    s.regions = {0};
    s.versions = {5, 0}; // a part after the snapshot's frame 0
    EXPECT_FALSE(decodeSnapshot(encodeSnapshot(s), out, error));
    EXPECT_NE(error.find("after the snapshot"), std::string::npos) << error;
}

TEST(Snapshot, HashesDependOnEveryPart) {
    const std::vector<WireLayer> layers{{1, true, 1.0f}};
    const std::vector<uint8_t> overlay{1, 2};
    Primitive p;
    p.id = 4;
    auto hash = [&](std::vector<WireLayer> ls, std::vector<uint8_t> o, Primitive r,
                    uint32_t layer = 1) {
        return combineStateHash(headerDigest(ls, {1, 1, 1}, o), recordHash(layer, r));
    };
    const uint64_t base = hash(layers, overlay, p);
    EXPECT_EQ(base, hash(layers, overlay, p));
    EXPECT_NE(base, hash({{1, false, 1.0f}}, overlay, p));
    EXPECT_NE(base, hash(layers, {1, 3}, p));
    EXPECT_NE(base, hash(layers, overlay, p, 2));
    Primitive moved = p;
    moved.x = 1;
    EXPECT_NE(base, hash(layers, overlay, moved));
    Primitive flagged = p;
    flagged.flags = kPrimitiveAlive | kPrimitiveNew; // flags are not replicated state
    EXPECT_EQ(hash(layers, overlay, wire::quantize(p)),
              hash(layers, overlay, wire::quantize(flagged)));
}

} // namespace
} // namespace npr
