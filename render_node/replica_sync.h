// ReplicaSync: the clone pattern on a node. A snapshot of the regions it holds, then the
// frames after it in order: the parts of a frame wait until the frame's commit arrives (the
// last part the node receives of it) and are applied together. Parts that arrive while a
// snapshot is on its way wait for it; a lost part or a part the replica cannot apply asks for
// a snapshot again.
#pragma once

#include "protocol/delta.h"
#include "protocol/snapshot.h"

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace npr {

class MasterChannel;
class ReplicaMirror;

class ReplicaSync {
  public:
    /// `applied` is called after every frame applied (the node draws it and says READY).
    ReplicaSync(ReplicaMirror& mirror, MasterChannel& channel, int tileId,
                std::function<void()> applied);

    void requestSnapshot();
    /// No valid replica 2 s after the last request (lost, or no master yet): ask again.
    void retryIfLost();
    /// Loads a snapshot (not a duplicate of what the replica holds), holds its regions, calls
    /// `loaded`, then applies the frames that waited for it. Returns how many were applied,
    /// -1 for a duplicate or a snapshot that did not load. Needs the GL context current.
    int snapshot(Snapshot&& snapshot, const std::function<void()>& loaded);
    /// A part as it arrived; true when it completed a frame that was applied (and `applied`
    /// called).
    bool part(bool global, uint32_t region, const std::vector<uint8_t>& bytes);
    /// A gap or an inconsistency made the frame drawn last unusable.
    bool lostFrame() { return std::exchange(lost_, false); }

    uint64_t snapshots() const { return snapshots_; }
    uint64_t resyncs() const { return resyncs_; }

  private:
    /// Applies the held parts of `frame` (its commit among them); drops older ones.
    bool commit(uint64_t frame);
    /// The frames held that were committed to this node, in order (after a snapshot).
    int commitHeld();
    void resynchronise(const std::string& why);
    DeltaFrame& take();
    void release(size_t count);

    ReplicaMirror& mirror_;
    MasterChannel& channel_;
    int tile_;
    std::function<void()> applied_;
    std::deque<DeltaFrame> held_;   ///< parts in arrival order, waiting for their commit
    std::vector<DeltaFrame> spare_; ///< decoded parts to reuse: no allocation once warm
    std::vector<const DeltaFrame*> frame_;
    bool waiting_ = false, lost_ = false;
    uint64_t snapshots_ = 0, resyncs_ = 0;
    std::chrono::steady_clock::time_point requested_{};
};

} // namespace npr
