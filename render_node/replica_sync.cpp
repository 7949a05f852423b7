// ReplicaSync: snapshot, held parts, commits, resynchronisation.
#include "replica_sync.h"

#include "master_channel.h"
#include "replica_mirror.h"

#include <spdlog/spdlog.h>

namespace npr {
namespace {

constexpr size_t kMaxHeld = 4096; ///< parts kept while a snapshot is on its way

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

DeltaFrame& ReplicaSync::take() {
    if (spare_.empty())
        return held_.emplace_back();
    held_.push_back(std::move(spare_.back()));
    spare_.pop_back();
    return held_.back();
}

void ReplicaSync::release(size_t count) {
    for (size_t i = 0; i < count && !held_.empty(); ++i) {
        spare_.push_back(std::move(held_.front()));
        held_.pop_front();
    }
}

int ReplicaSync::snapshot(Snapshot&& s, const std::function<void()>& loaded) {
    const Replica& replica = mirror_.replica();
    if (!waiting_ && replica.valid() && s.session == replica.session() &&
        s.frame <= replica.frame())
        return -1;
    std::string why;
    if (!s.gridIncluded) {
        if (s.gridDigest != channel_.grid().digest()) { // not the grid it said it has
            spdlog::warn("tile {}: a snapshot without the master's grid: asking for it", tile_);
            channel_.forgetGrid();
            requestSnapshot();
            return -1;
        }
        s.grid = channel_.grid();
    }
    if (!mirror_.load(std::move(s), why)) {
        spdlog::warn("tile {}: {}: asking again", tile_, why);
        requestSnapshot();
        return -1;
    }
    waiting_ = false;
    ++snapshots_;
    channel_.setGrid(replica.grid());
    channel_.hold(replica.regions());
    loaded();
    spdlog::info("tile {}: snapshot of frame {} ({} primitives in {} layers, {} of {} regions)",
                 tile_, replica.frame(), replica.primitiveCount(), replica.layers().size(),
                 replica.regions().size(), replica.grid().count());
    return commitHeld();
}

int ReplicaSync::commitHeld() {
    int applied = 0;
    for (size_t i = 0; i < held_.size() && mirror_.valid();) {
        if (held_[i].checkOnly()) { // waited for the snapshot: compared now (stale if in it)
            std::string why;
            const Replica::Result r = mirror_.check(held_[i], why);
            spare_.push_back(std::move(held_[i]));
            held_.erase(held_.begin() + long(i));
            if (r == Replica::Result::Gap || r == Replica::Result::Inconsistent)
                resynchronise(why);
            continue;
        }
        if (held_[i].frame <= mirror_.replica().frame()) { // in the snapshot already
            if (i == 0) {
                release(1);
                continue;
            }
            ++i;
            continue;
        }
        if (held_[i].commitsTo(channel_.nodeId())) {
            applied += commit(held_[i].frame) ? 1 : 0;
            i = 0;
            continue;
        }
        ++i;
    }
    return applied;
}

bool ReplicaSync::part(bool global, uint32_t region, const std::vector<uint8_t>& bytes) {
    DeltaFrame& d = take();
    std::string error;
    if (!decodeDelta(bytes, d, error) || d.global != global) {
        channel_.malformed(error.empty() ? "a frame part under the wrong topic" : error);
        spare_.push_back(std::move(held_.back()));
        held_.pop_back();
        return false;
    }
    d.region = region;
    spdlog::debug("tile {}: part of frame {} ({} {}), previous {}, commit {} all {} ({} ids), {} "
                  "created, {} updated, {} removed",
                  tile_, d.frame, global ? "global" : "region", region, d.previous, d.commit,
                  d.commitAll, d.commits.size(), d.created.size(), d.updated.size(),
                  d.removed.size());
    const Replica& replica = mirror_.replica();
    // A sum to compare now, nothing to draw; by its region's last part, not the frame: the
    // frame's commit may have come before it.
    if (replica.valid() && d.checkOnly()) {
        std::string why;
        const Replica::Result r = mirror_.check(d, why);
        spare_.push_back(std::move(held_.back()));
        held_.pop_back();
        if (r == Replica::Result::Gap || r == Replica::Result::Inconsistent)
            resynchronise(why);
        return false;
    }
    if (replica.valid() && d.frame <= replica.frame()) { // stale: in the snapshot already
        spare_.push_back(std::move(held_.back()));
        held_.pop_back();
        return false;
    }
    if (held_.size() > kMaxHeld)
        release(held_.size() - kMaxHeld);
    if (!replica.valid() || !d.commitsTo(channel_.nodeId()))
        return false;
    return commit(d.frame);
}

bool ReplicaSync::commit(uint64_t frame) {
    frame_.clear();
    size_t older = 0;
    for (const DeltaFrame& d : held_) {
        if (d.frame < frame)
            ++older;
        else if (d.frame == frame)
            frame_.push_back(&d);
    }
    if (older) {
        // Parts of a frame whose commit never came (it was lost): the replica cannot know
        // what else that frame held.
        resynchronise("frame " + std::to_string(frame) + " after parts of an earlier frame " +
                      "whose commit did not arrive");
        return false;
    }
    std::string error;
    const Replica::Result r = mirror_.apply(frame_, error);
    // The frame's parts go back to the spares; later frames' stay, in order.
    std::deque<DeltaFrame> later;
    for (DeltaFrame& d : held_)
        if (d.frame == frame)
            spare_.push_back(std::move(d));
        else
            later.push_back(std::move(d));
    held_.swap(later);
    switch (r) {
    case Replica::Result::Stale:
        return false;
    case Replica::Result::Gap:
    case Replica::Result::Inconsistent:
        resynchronise(error);
        return false;
    case Replica::Result::Applied:
        break;
    }
    applied_();
    return true;
}

void ReplicaSync::resynchronise(const std::string& why) {
    lost_ = true;
    // Parts after the frame drawn may follow the snapshot that comes: they stay.
    if (waiting_)
        return;
    ++resyncs_;
    spdlog::warn("tile {}: {}: resynchronising from a snapshot", tile_, why);
    requestSnapshot();
}

} // namespace npr
