// ReplicaSync: the clone pattern on a node. A snapshot, then the deltas after it in order;
// deltas that arrive while a snapshot is on its way wait for it, and a gap in the frame
// numbers or a delta the replica cannot apply asks for a snapshot again.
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
    /// `applied` is called after every delta applied (the node draws it and says READY).
    ReplicaSync(ReplicaMirror& mirror, MasterChannel& channel, int tileId,
                std::function<void()> applied);

    void requestSnapshot();
    /// No valid replica 2 s after the last request (lost, or no master yet): ask again.
    void retryIfLost();
    /// Loads a snapshot (not a duplicate of what the replica holds), calls `loaded`, then
    /// applies the deltas that waited for it. Returns how many were applied, -1 for a
    /// duplicate. Needs the GL context current.
    int snapshot(Snapshot&& snapshot, const std::function<void()>& loaded);
    /// True when the delta was applied (and `applied` called); held while waiting.
    bool delta(const std::vector<uint8_t>& bytes);
    /// A gap or an inconsistency made the frame drawn last unusable.
    bool lostFrame() { return std::exchange(lost_, false); }

    uint64_t snapshots() const { return snapshots_; }
    uint64_t resyncs() const { return resyncs_; }

  private:
    bool apply(const std::vector<uint8_t>& bytes);
    void resynchronise(const std::vector<uint8_t>& bytes, const std::string& why);

    ReplicaMirror& mirror_;
    MasterChannel& channel_;
    int tile_;
    std::function<void()> applied_;
    std::deque<std::vector<uint8_t>> pending_;
    DeltaFrame frame_; ///< reused: decoded every frame
    bool waiting_ = false, lost_ = false;
    uint64_t snapshots_ = 0, resyncs_ = 0;
    std::chrono::steady_clock::time_point requested_{};
};

} // namespace npr
