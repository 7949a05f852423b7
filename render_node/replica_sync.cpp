// ReplicaSync: snapshot, held deltas, resynchronisation.
#include "replica_sync.h"

#include "master_channel.h"
#include "replica_mirror.h"

#include <spdlog/spdlog.h>

namespace npr {
namespace {

constexpr size_t kMaxPending = 4096; ///< deltas kept while a snapshot is on its way

} // namespace

ReplicaSync::ReplicaSync(ReplicaMirror& mirror, MasterChannel& channel, int tileId,
                         std::function<void()> applied)
    : mirror_(mirror), channel_(channel), tile_(tileId), applied_(std::move(applied)) {}

void ReplicaSync::requestSnapshot() {
    channel_.requestSnapshot();
    requested_ = std::chrono::steady_clock::now();
    waiting_ = true;
}

void ReplicaSync::retryIfLost() {
    if (!mirror_.valid() && std::chrono::steady_clock::now() - requested_ > std::chrono::seconds(2))
        requestSnapshot();
}

int ReplicaSync::snapshot(Snapshot&& s, const std::function<void()>& loaded) {
    const Replica& replica = mirror_.replica();
    if (!waiting_ && replica.valid() && s.session == replica.session() &&
        s.frame <= replica.frame())
        return -1;
    mirror_.load(std::move(s));
    waiting_ = false;
    ++snapshots_;
    loaded();
    spdlog::info("tile {}: snapshot of frame {} ({} primitives in {} layers)", tile_,
                 replica.frame(), replica.primitiveCount(), replica.layers().size());
    // Deltas that arrived while waiting, in order; older ones are in the snapshot already.
    std::deque<std::vector<uint8_t>> pending;
    pending.swap(pending_);
    int applied = 0;
    for (auto& p : pending) {
        if (!mirror_.valid()) { // a gap among them: keep the rest for the next snapshot
            if (pending_.size() < kMaxPending)
                pending_.push_back(std::move(p));
            continue;
        }
        applied += apply(p) ? 1 : 0;
    }
    return applied;
}

bool ReplicaSync::delta(const std::vector<uint8_t>& bytes) {
    if (mirror_.valid())
        return apply(bytes);
    if (pending_.size() < kMaxPending)
        pending_.push_back(bytes);
    return false;
}

bool ReplicaSync::apply(const std::vector<uint8_t>& bytes) {
    std::string error;
    if (!decodeDelta(bytes, frame_, error)) {
        channel_.malformed(error);
        return false;
    }
    switch (mirror_.apply(frame_, error)) {
    case Replica::Result::Stale:
        return false;
    case Replica::Result::Gap:
    case Replica::Result::Inconsistent:
        resynchronise(bytes, error);
        return false;
    case Replica::Result::Applied:
        break;
    }
    applied_();
    return true;
}

void ReplicaSync::resynchronise(const std::vector<uint8_t>& bytes, const std::string& why) {
    lost_ = true;
    pending_.clear();
    pending_.push_back(bytes); // it may follow the snapshot that comes
    if (waiting_)
        return;
    ++resyncs_;
    spdlog::warn("tile {}: {}: resynchronising from a snapshot", tile_, why);
    requestSnapshot();
}

} // namespace npr
