// The canvas as the wall sees it: the layer list, each frame's parts (shared/protocol/delta.h)
// from the change set, snapshots of a node's regions and the replicated-state hash, all
// through shared/protocol's quantisation.
#pragma once

#include "broadcast/region_router.h"
#include "canvas/canvas.h"
#include "protocol/delta.h"
#include "protocol/regions.h"
#include "protocol/snapshot.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// Bottom to top; hidden layers flagged; inactive ones dimmed when the parameters say so.
std::vector<WireLayer> wireLayers(const Canvas& canvas);

/// The background colour the wall shows (clamped to 0..1).
std::array<float, 3> background(const Canvas& canvas);

/// A node as the encoder needs it: its id and which regions it holds (by region, global()
/// last and always held).
struct NodeRegions {
    uint32_t id = 0;
    const std::vector<uint8_t>* holds = nullptr;
};

/// One encoded part of a frame.
struct WirePart {
    uint32_t region = 0; ///< the grid's global() for the global part
    Topic topic{};
    std::vector<uint8_t> bytes;
    DeltaEntrySizes sizes; ///< each entry's bytes (the ideal egress is counted from them)
    std::vector<uint32_t> commits;
    bool commitAll = false;
};

/// Encodes each step's parts: the router's regions first, in increasing order, then the
/// global part when the frame has one; the last part each node receives commits the frame
/// to it.
class FrameEncoder {
  public:
    explicit FrameEncoder(const RegionGrid& grid) : router_(grid) {}

    const RegionGrid& grid() const { return router_.grid(); }
    const RegionRouter& router() const { return router_; }
    /// A new session: where every primitive lives, from the canvas.
    void reset(const Canvas& canvas);
    /// The step that just ran (canvas.frame() is its frame number). `check`: the regions
    /// changed since the last check carry their sums. Returns the parts to publish, in order.
    std::span<const WirePart> encode(const Canvas& canvas, const ChangeSet& changes,
                                     uint32_t session, bool check,
                                     std::span<const NodeRegions> nodes);
    /// The overlay now; the next frame carries it when it changed since the last one sent.
    void setOverlay(const std::vector<uint8_t>& overlay);
    const std::vector<uint8_t>& overlay() const { return overlay_; }
    /// The digest of the header the nodes hold (layers, background, overlay sent so far).
    uint64_t headerDigest() const;
    /// What a node holding `holds` hashes to (every region: the whole replicated state).
    uint64_t heldHash(const std::vector<uint8_t>& holds) const;
    uint64_t stateHash() const;

  private:
    WirePart& nextPart(uint32_t region);
    /// Takes the layer list and background the nodes show from the canvas; true when they
    /// changed (the global part carries them).
    bool headerUpdate(const Canvas& canvas, const ChangeSet& changes);
    void assignCommits(std::span<const NodeRegions> nodes, bool global);

    RegionRouter router_;
    std::vector<WireLayer> layers_;
    std::array<float, 3> background_{1, 1, 1};
    std::vector<uint8_t> overlay_;
    bool overlayChanged_ = false;
    std::vector<WirePart> parts_; ///< reused; the first `used_` are this frame's
    size_t used_ = 0;
    std::vector<size_t> last_; ///< per node: the index of its last part this frame
};

/// The state now of the regions in `regions` (and the global part's), between steps.
Snapshot makeSnapshot(const Canvas& canvas, const FrameEncoder& encoder, uint32_t session,
                      std::string scene, const std::vector<uint32_t>& regions);

/// What a replica holding every region hashes to, computed from scratch (tests check the
/// encoder's running sums against it).
uint64_t replicatedHash(const Canvas& canvas, std::span<const uint8_t> overlay = {});

} // namespace npr
