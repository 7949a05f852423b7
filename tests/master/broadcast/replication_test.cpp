// Replication in one process, without sockets: the master's frame parts, encoded and decoded,
// keep every tile's replica on the master's hash of the regions it holds, every frame; a tile
// holds only what lies near it; a late replica joins from a snapshot of its regions; a lost
// part or a wrong sum is caught.
#include "interface/interface.h"
#include "protocol/quantize.h"
#include "session/session_runner.h"
#include "wall_sim.h"

#include <gtest/gtest.h>

#include <cmath>

namespace npr {
namespace {

using test::WallSim;

const std::filesystem::path kData = std::filesystem::path(NPR_SOURCE_DIR) / "tests/data";

TEST(Replication, EveryFrameEveryTileHashesLikeTheMaster) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    WallSim wall(canvas, test::twoByTwo(640, 480, 40), 64);
    size_t created = 0, layerChanges = 0;
    for (uint64_t f = 0; f < session.length; ++f) {
        runner.applyFrame(f);
        const ChangeSet& changes = canvas.step();
        created += changes.created.size();
        layerChanges += changes.layersChanged;
        ASSERT_NO_FATAL_FAILURE(wall.frame(canvas, changes, f % 10 == 0)) << "frame " << f;
        if (f == 60) { // a tile joins again mid-session from a snapshot of its regions
            ASSERT_NO_FATAL_FAILURE(wall.join(wall.nodes()[1], canvas));
        }
    }
    // The whole-canvas replica holds the master's whole state; its running sums are right.
    EXPECT_EQ(wall.whole().replica.stateHash(), replicatedHash(canvas));
    EXPECT_EQ(wall.encoder().stateHash(), replicatedHash(canvas));
    size_t live = 0;
    for (const auto& l : canvas.layers())
        live += l->primitives.liveCount();
    EXPECT_EQ(wall.whole().replica.primitiveCount(), live);
    // Each tile holds less than the whole canvas, and all of it together more than once (the
    // overlaps and margins), but not four times.
    size_t held = 0;
    for (size_t t = 0; t < 4; ++t) {
        const Replica& r = wall.nodes()[t].replica;
        EXPECT_LT(r.primitiveCount(), live) << "tile " << t;
        EXPECT_GT(r.primitiveCount(), 0u) << "tile " << t;
        held += r.primitiveCount();
    }
    EXPECT_GT(held, live);
    EXPECT_LT(held, live * 3);
    // Regions were checked, some by a part holding only the sum.
    uint64_t checks = 0;
    for (const auto& n : wall.nodes())
        checks += n.checks;
    EXPECT_GT(checks, 0u);
    // The session exercised every kind of change.
    EXPECT_GT(created, 500u);
    EXPECT_GE(layerChanges, 6u);
}

TEST(Replication, TheInterfaceReachesEveryReplicaWhenItChangesAndInSnapshots) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    ui::Interface ui(canvas);
    ui.addPalette(0, {320, 240}, 0.5f);
    ContactTools tools(canvas);
    WallSim wall(canvas, test::twoByTwo(640, 480, 40), 64);
    Overlay overlay;
    std::vector<uint8_t> overlayBytes;
    const glm::vec2 rim = ui.palettes()[0].toCanvas({0, -ui::layout::kHalf.y + 8});
    for (uint64_t f = 0; f < 20; ++f) {
        if (f == 5)
            ui.down(tools, 0, 1, rim);
        if (f > 5 && f < 10)
            ui.move(tools, 0, 1, rim + glm::vec2(float(f - 5) * 10.0f, 0.0f)); // moves the palette
        if (f == 10)
            ui.up(tools, 0, 1);
        ui.buildOverlay(overlay);
        encodeOverlay(overlay, overlayBytes);
        wall.encoder().setOverlay(overlayBytes);
        ASSERT_NO_FATAL_FAILURE(wall.frame(canvas, canvas.step()));
        for (const auto& n : wall.nodes())
            EXPECT_EQ(n.replica.overlay(), overlay) << "frame " << f << ", node " << n.id;
    }
    // A node joining now gets the overlay in its snapshot.
    ASSERT_NO_FATAL_FAILURE(wall.join(wall.nodes()[2], canvas));
    EXPECT_EQ(wall.nodes()[2].replica.overlay(), overlay);
    // A part whose overlay bytes are malformed is refused whole.
    DeltaView bad;
    bad.frame = 99;
    bad.global = true;
    const uint8_t junk[] = {1, 0, 0, 1, 0, 9};
    bad.hasOverlay = true;
    bad.overlay = junk;
    std::vector<uint8_t> bytes;
    encodeDelta(bad, bytes);
    DeltaFrame frame;
    std::string error;
    EXPECT_FALSE(decodeDelta(bytes, frame, error));
    EXPECT_NE(error.find("overlay"), std::string::npos) << error;
}

/// A frame's parts for one node, decoded, as a node would get them.
std::vector<DeltaFrame> partsFor(std::span<const WirePart> parts,
                                 const std::vector<uint8_t>& holds) {
    std::vector<DeltaFrame> out;
    for (const WirePart& p : parts)
        if (holds[p.region]) {
            std::string error;
            EXPECT_TRUE(decodeDelta(p.bytes, out.emplace_back(), error)) << error;
            out.back().region = p.region;
        }
    return out;
}

Replica::Result applyTo(Replica& r, const std::vector<DeltaFrame>& parts, std::string& error) {
    std::vector<const DeltaFrame*> ptrs;
    for (const DeltaFrame& d : parts)
        ptrs.push_back(&d);
    return r.apply(ptrs, error);
}

TEST(Replication, ALostPartOrAForeignRunAsksForASnapshot) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    WallSim wall(canvas, test::twoByTwo(640, 480, 40), 64);
    test::SimNode& node = wall.whole(); // every region
    const NodeRegions view{node.id, &node.holds};
    std::string error;
    std::vector<DeltaFrame> lost;
    for (uint64_t f = 0; f < 40; ++f) {
        runner.applyFrame(f);
        const auto parts = wall.encoder().encode(canvas, canvas.step(), WallSim::kSession, false,
                                                 std::span(&view, 1));
        std::vector<DeltaFrame> got = partsFor(parts, node.holds);
        if (got.size() > 1 && lost.empty()) { // one region's part of this frame is lost
            lost.push_back(got.front());
            got.erase(got.begin());
            EXPECT_EQ(applyTo(node.replica, got, error), Replica::Result::Applied) << error;
            continue;
        }
        if (got.empty())
            continue;
        if (lost.empty()) {
            ASSERT_EQ(applyTo(node.replica, got, error), Replica::Result::Applied) << error;
            continue;
        }
        const Replica::Result r = applyTo(node.replica, got, error);
        if (r == Replica::Result::Gap)
            break;
    }
    ASSERT_FALSE(lost.empty()) << "no frame had two parts";
    EXPECT_FALSE(node.replica.valid()) << "the lost part went unnoticed";
    EXPECT_NE(error.find("did not arrive"), std::string::npos) << error;
    ASSERT_NO_FATAL_FAILURE(wall.join(node, canvas));
    EXPECT_EQ(node.replica.stateHash(), replicatedHash(canvas));
    EXPECT_EQ(applyTo(node.replica, lost, error), Replica::Result::Stale); // in the snapshot
    // The next frame of another master run is refused.
    runner.applyFrame(40);
    const auto parts = wall.encoder().encode(canvas, canvas.step(), WallSim::kSession + 1, false,
                                             std::span(&view, 1));
    std::vector<DeltaFrame> got = partsFor(parts, node.holds);
    ASSERT_FALSE(got.empty());
    EXPECT_EQ(applyTo(node.replica, got, error), Replica::Result::Gap);
    EXPECT_NE(error.find("master run"), std::string::npos) << error;
}

TEST(Replication, ARegionWhoseRecordsDifferFromTheMastersIsCaught) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    WallSim wall(canvas, test::twoByTwo(640, 480, 40), 64);
    test::SimNode& node = wall.whole();
    const NodeRegions view{node.id, &node.holds};
    std::string error;
    for (uint64_t f = 0; f < session.length; ++f) {
        runner.applyFrame(f);
        const auto parts = wall.encoder().encode(canvas, canvas.step(), WallSim::kSession, true,
                                                 std::span(&view, 1));
        std::vector<DeltaFrame> got = partsFor(parts, node.holds);
        if (f < 50) {
            ASSERT_EQ(applyTo(node.replica, got, error), Replica::Result::Applied) << error;
            continue;
        }
        // A colour the master never sent: the region's sum says so.
        for (DeltaFrame& d : got)
            if (!d.updated.empty() && d.hasSum) {
                d.updated[0].mask |= kFieldColour;
                d.updated[0].state.rgba ^= 0x00010000u;
                EXPECT_EQ(applyTo(node.replica, got, error), Replica::Result::Inconsistent);
                EXPECT_NE(error.find("differ from the master's"), std::string::npos) << error;
                return;
            }
        EXPECT_EQ(applyTo(node.replica, got, error), Replica::Result::Applied) << error;
    }
    FAIL() << "no checked part with an update";
}

// The bounds the ideal egress is counted with: the rotated quad's box, for every angle the
// wire can carry (extentOf looks its cosines up by the quantised angle).
TEST(RegionRouter, ExtentsAreTheRotatedQuadsBoxAtEveryWireAngle) {
    for (uint32_t k = 0; k < uint32_t(wire::kAngleSteps); k += 7) {
        Primitive p;
        p.kind = PrimitiveKind::Stroke, p.size = 100, p.shape = 0.5f, p.x = 500, p.y = 400;
        p.angle = float(k) * wire::kTurn / wire::kAngleSteps;
        const Primitive q = wire::quantize(p);
        const Extent e = extentOf(q);
        const HalfSize h = halfSize(q);
        const float c = std::abs(std::cos(q.angle)), sn = std::abs(std::sin(q.angle));
        EXPECT_NEAR(e.x1 - q.x, c * h.x + sn * h.y, 1e-3f) << k;
        EXPECT_NEAR(e.y1 - q.y, sn * h.x + c * h.y, 1e-3f) << k;
        EXPECT_NEAR(q.x - e.x0, e.x1 - q.x, 1e-3f) << k;
    }
}

} // namespace
} // namespace npr
