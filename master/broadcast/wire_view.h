// The canvas as the wall sees it: the layer list, delta frames from change sets, snapshots
// and the replicated-state hash, all through shared/protocol's quantisation.
#pragma once

#include "canvas/canvas.h"
#include "protocol/delta.h"
#include "protocol/snapshot.h"

#include <cstdint>
#include <string>
#include <vector>

namespace npr {

/// Bottom to top; hidden layers flagged; inactive ones dimmed when the parameters say so.
std::vector<WireLayer> wireLayers(const Canvas& canvas);

/// The background colour the wall shows (clamped to 0..1).
std::array<float, 3> background(const Canvas& canvas);

/// Builds delta frames from step results, keeping the layer list and parameter bytes it
/// points into.
class DeltaBuilder {
  public:
    /// The delta of the step that just ran (canvas.frame() is its frame number).
    DeltaView build(const Canvas& canvas, const ChangeSet& changes, uint32_t session,
                    uint64_t stateHash = 0);
    /// The overlay now; the next delta carries it when it changed since the last one sent.
    void setOverlay(const std::vector<uint8_t>& overlay);
    const std::vector<uint8_t>& overlay() const { return overlay_; }

  private:
    std::vector<WireLayer> layers_;
    std::vector<uint8_t> parameters_;
    std::vector<uint8_t> overlay_;
    bool overlayChanged_ = false;
};

/// The whole replicated state now (between steps: nothing may be pending).
Snapshot makeSnapshot(const Canvas& canvas, uint32_t session, std::string scene,
                      std::span<const uint8_t> overlay = {});

/// What a replica that applied every delta so far hashes to.
uint64_t replicatedHash(const Canvas& canvas);

} // namespace npr
