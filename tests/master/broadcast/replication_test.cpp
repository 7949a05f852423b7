// Replication in one process, without sockets: the master's deltas, encoded and decoded, keep
// a replica's state hash equal to the master's every frame; a late replica joins from a
// snapshot; a missed delta is detected.
#include "broadcast/wire_view.h"
#include "interface/interface.h"
#include "replica.h"
#include "session/session_runner.h"

#include <gtest/gtest.h>

namespace npr {
namespace {

const std::filesystem::path kData = std::filesystem::path(NPR_SOURCE_DIR) / "tests/data";

Replica replicaOf(const Canvas& canvas, uint64_t session) {
    std::string error;
    Snapshot s;
    EXPECT_TRUE(decodeSnapshot(encodeSnapshot(makeSnapshot(canvas, session, "{}")), s, error))
        << error;
    Replica r;
    r.load(std::move(s));
    return r;
}

TEST(Replication, EveryFrameTheReplicaHashesLikeTheMaster) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    constexpr uint64_t kSession = 42;
    Replica replica = replicaOf(canvas, kSession), late;
    EXPECT_EQ(replica.stateHash(), replicatedHash(canvas));
    DeltaBuilder builder;
    std::vector<uint8_t> bytes;
    DeltaFrame frame;
    std::string error;
    size_t created = 0, updated = 0, removed = 0, layerChanges = 0;
    for (uint64_t f = 0; f < session.length; ++f) {
        runner.applyFrame(f);
        const ChangeSet& changes = canvas.step();
        const uint64_t master = replicatedHash(canvas);
        encodeDelta(builder.build(canvas, changes, kSession, f % 10 == 0 ? master : 0), bytes);
        ASSERT_TRUE(decodeDelta(bytes, frame, error)) << error;
        ASSERT_EQ(replica.apply(frame, error), Replica::Result::Applied)
            << "frame " << f << ": " << error;
        ASSERT_EQ(replica.stateHash(), master) << "frame " << f;
        if (late.valid()) {
            ASSERT_EQ(late.apply(frame, error), Replica::Result::Applied) << error;
        }
        if (f == 60)
            late = replicaOf(canvas, kSession); // joins mid-session from a snapshot
        created += frame.created.size();
        updated += frame.updated.size();
        removed += frame.removed.size();
        layerChanges += frame.hasLayers;
    }
    EXPECT_EQ(late.stateHash(), replicatedHash(canvas));
    EXPECT_EQ(replica.primitiveCount(), late.primitiveCount());
    // The session exercised every kind of change.
    EXPECT_GT(created, 500u);
    EXPECT_GT(updated, 1000u);
    EXPECT_GT(removed, 10u);
    EXPECT_GE(layerChanges, 6u);
    EXPECT_EQ(replica.layers().size(), 2u);
}

TEST(Replication, TheInterfaceReachesTheReplicaWhenItChangesAndInSnapshots) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    ui::Interface ui(canvas);
    ui.addPalette(0, {320, 240}, 0.5f);
    ContactTools tools(canvas);
    Replica replica = replicaOf(canvas, 7);
    DeltaBuilder builder;
    Overlay overlay;
    std::vector<uint8_t> overlayBytes, bytes;
    DeltaFrame frame;
    std::string error;
    size_t carried = 0;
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
        builder.setOverlay(overlayBytes);
        encodeDelta(builder.build(canvas, canvas.step(), 7), bytes);
        ASSERT_TRUE(decodeDelta(bytes, frame, error)) << error;
        carried += frame.hasOverlay;
        ASSERT_EQ(replica.apply(frame, error), Replica::Result::Applied) << error;
        EXPECT_EQ(replica.overlay(), overlay) << "frame " << f;
    }
    EXPECT_EQ(carried, 5u) << "the first frame and the four that moved the palette, no others";
    // A node joining now gets the overlay in its snapshot.
    Snapshot s;
    ASSERT_TRUE(
        decodeSnapshot(encodeSnapshot(makeSnapshot(canvas, 7, "{}", builder.overlay())), s, error))
        << error;
    Replica late;
    late.load(std::move(s));
    EXPECT_EQ(late.overlay(), overlay);
    // A delta whose overlay bytes are malformed is refused whole.
    DeltaView bad;
    bad.frame = 99;
    const uint8_t junk[] = {1, 0, 0, 1, 0, 9};
    bad.hasOverlay = true;
    bad.overlay = junk;
    encodeDelta(bad, bytes);
    EXPECT_FALSE(decodeDelta(bytes, frame, error));
    EXPECT_NE(error.find("overlay"), std::string::npos) << error;
}

TEST(Replication, AMissedOrForeignDeltaAsksForASnapshot) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    Replica replica = replicaOf(canvas, 7);
    DeltaBuilder builder;
    std::vector<uint8_t> bytes;
    DeltaFrame frame;
    std::string error;
    for (uint64_t f = 0; f < 5; ++f) {
        runner.applyFrame(f);
        const ChangeSet& changes = canvas.step();
        encodeDelta(builder.build(canvas, changes, 7), bytes);
        ASSERT_TRUE(decodeDelta(bytes, frame, error)) << error;
        if (f == 2)
            continue; // lost on the way
        const Replica::Result r = replica.apply(frame, error);
        if (f < 2) {
            EXPECT_EQ(r, Replica::Result::Applied);
        }
        if (f == 3) {
            EXPECT_EQ(r, Replica::Result::Gap);
            EXPECT_NE(error.find("frame 4 after 2"), std::string::npos) << error;
        }
    }
    EXPECT_FALSE(replica.valid());
    replica = replicaOf(canvas, 7);
    ASSERT_TRUE(replica.valid());
    EXPECT_EQ(replica.stateHash(), replicatedHash(canvas));
    EXPECT_EQ(replica.apply(frame, error), Replica::Result::Stale); // already in the snapshot
    frame.frame = replica.frame() + 1;
    frame.session = 8; // another master run
    EXPECT_EQ(replica.apply(frame, error), Replica::Result::Gap);
}

TEST(Replication, AHashMismatchIsCaught) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    Replica replica = replicaOf(canvas, 1);
    runner.applyFrame(0);
    runner.applyFrame(1);
    const ChangeSet& changes = canvas.step();
    DeltaBuilder builder;
    std::vector<uint8_t> bytes;
    encodeDelta(builder.build(canvas, changes, 1, replicatedHash(canvas) ^ 1), bytes);
    DeltaFrame frame;
    std::string error;
    ASSERT_TRUE(decodeDelta(bytes, frame, error)) << error;
    EXPECT_EQ(replica.apply(frame, error), Replica::Result::Inconsistent);
    EXPECT_NE(error.find("state hash"), std::string::npos) << error;
}

} // namespace
} // namespace npr
