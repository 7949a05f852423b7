// A wall in one process, without sockets: the master's FrameEncoder and one replica per tile
// (and one of the whole canvas), each given the parts of the regions it holds, as the PUB
// socket's topics would, and applying a frame when its commit arrives, as a node does.
#pragma once

#include "broadcast/wire_view.h"
#include "replica.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace npr::test {

struct SimNode {
    uint32_t id = 0;
    CanvasRect rect;
    std::vector<uint8_t> holds; ///< by region, the global part last
    Replica replica;
    uint64_t frames = 0, bytes = 0, checks = 0;
};

class WallSim {
  public:
    /// Tiles by rectangle; ids 0..n-1; node n is the whole canvas.
    WallSim(const Canvas& canvas, std::vector<CanvasRect> tiles, float margin = 256)
        : encoder_(RegionGrid(tiles, 16, margin)) {
        encoder_.reset(canvas);
        tiles.push_back({0, 0, float(canvas.config().width), float(canvas.config().height)});
        for (size_t i = 0; i < tiles.size(); ++i) {
            SimNode& n = nodes_.emplace_back();
            n.id = uint32_t(i);
            n.rect = tiles[i];
            n.holds.assign(encoder_.grid().global() + 1, 0);
            for (uint32_t r : encoder_.grid().around(n.rect))
                n.holds[r] = 1;
            n.holds.back() = 1;
        }
        for (SimNode& n : nodes_)
            join(n, canvas);
    }

    FrameEncoder& encoder() { return encoder_; }
    std::vector<SimNode>& nodes() { return nodes_; }
    SimNode& whole() { return nodes_.back(); }

    /// A node (re)joins from a snapshot of its regions, through the codec.
    void join(SimNode& n, const Canvas& canvas) {
        std::vector<uint32_t> regions;
        for (uint32_t r = 0; r < encoder_.grid().global(); ++r)
            if (n.holds[r])
                regions.push_back(r);
        Snapshot s;
        std::string error;
        ASSERT_TRUE(decodeSnapshot(
            encodeSnapshot(makeSnapshot(canvas, encoder_, kSession, "{}", regions)), s, error))
            << error;
        ASSERT_TRUE(n.replica.load(std::move(s), error)) << error;
    }

    /// Encodes the step's parts and hands every node its own; each applies the frame when its
    /// commit arrives and must end on the master's hash of what it holds.
    void frame(const Canvas& canvas, const ChangeSet& changes, bool check = true) {
        std::vector<NodeRegions> views;
        for (SimNode& n : nodes_)
            views.push_back({n.id, &n.holds});
        const auto parts = encoder_.encode(canvas, changes, kSession, check, views);
        for (SimNode& n : nodes_) {
            ASSERT_NO_FATAL_FAILURE(deliver(n, parts, canvas.frame()));
        }
        for (SimNode& n : nodes_) {
            ASSERT_EQ(n.replica.stateHash(), encoder_.heldHash(n.holds))
                << "node " << n.id << " at frame " << canvas.frame();
        }
    }

    /// The parts a node holds, in the order published, handled as a node does: a sum alone
    /// is compared on arrival; the others wait for the commit, then apply together.
    static void deliver(SimNode& n, std::span<const WirePart> parts, uint64_t frame) {
        std::vector<DeltaFrame> got;
        got.reserve(parts.size());
        std::string error;
        for (const WirePart& p : parts) {
            if (!n.holds[p.region])
                continue;
            DeltaFrame& d = got.emplace_back();
            ASSERT_TRUE(decodeDelta(p.bytes, d, error)) << error;
            d.region = p.region;
            n.bytes += p.bytes.size();
            if (d.checkOnly()) {
                ASSERT_EQ(n.replica.check(d, error), Replica::Result::Applied)
                    << "node " << n.id << ", check of region " << p.region << ": " << error;
                ++n.checks;
                got.pop_back();
                continue;
            }
            if (!d.commitsTo(n.id))
                continue;
            std::vector<const DeltaFrame*> ptrs;
            for (const DeltaFrame& f : got)
                ptrs.push_back(&f);
            ASSERT_EQ(n.replica.apply(ptrs, error), Replica::Result::Applied)
                << "node " << n.id << ", frame " << frame << ": " << error;
            ++n.frames;
            got.clear();
        }
        ASSERT_TRUE(got.empty()) << "node " << n.id << ": parts of frame " << frame
                                 << " without a commit";
    }

    static constexpr uint32_t kSession = 42;

  private:
    FrameEncoder encoder_;
    std::vector<SimNode> nodes_;
};

/// Four overlapping tiles of a canvas, as configs/small-2x2.json lays them out.
inline std::vector<CanvasRect> twoByTwo(float w, float h, float overlap) {
    const float tw = (w + overlap) / 2, th = (h + overlap) / 2;
    return {{0, 0, tw, th}, {w - tw, 0, tw, th}, {0, h - th, tw, th}, {w - tw, h - th, tw, th}};
}

} // namespace npr::test
