// The replica.
#include "replica.h"

#include <algorithm>
#include <utility>

namespace npr {

const Primitive* ReplicaLayer::find(uint32_t id) const {
    auto it = std::lower_bound(records.begin(), records.end(), id,
                               [](const Primitive& p, uint32_t v) { return p.id < v; });
    return it != records.end() && it->id == id && it->flags ? &*it : nullptr;
}
Primitive* ReplicaLayer::find(uint32_t id) {
    return const_cast<Primitive*>(std::as_const(*this).find(id));
}

size_t Replica::primitiveCount() const {
    size_t n = 0;
    for (const ReplicaLayer& l : layers_)
        n += l.records.size() - l.removed;
    return n;
}

void Replica::setOverlay(std::span<const uint8_t> bytes) {
    // The decoders checked these bytes already; empty is no interface.
    overlayBytes_.assign(bytes.begin(), bytes.end());
    std::string error;
    if (bytes.empty() || !decodeOverlay(bytes, overlay_, error))
        overlay_.clear();
    ++overlayVersion_;
}

Replica::Result Replica::fail(uint64_t frame, std::string& why, Result r) {
    why = "frame " + std::to_string(frame) + ": " + why;
    valid_ = false;
    return r;
}

void Replica::recomputeSums() {
    std::fill(sums_.begin(), sums_.end(), 0);
    for (const ReplicaLayer& l : layers_) {
        for (const Primitive& p : l.records)
            if (p.flags)
                sums_[grid_.home(p)] += recordHash(l.info.id, p);
        for (const Line& line : l.lines)
            sums_[grid_.lineHome(line)] += lineHash(l.info.id, line);
    }
}

uint64_t Replica::ownHeaderDigest() const {
    std::vector<WireLayer> infos;
    infos.reserve(layers_.size());
    for (const ReplicaLayer& l : layers_)
        infos.push_back(l.info);
    return headerDigest(infos, background_, overlayBytes_);
}

bool Replica::load(Snapshot&& s, std::string& why) {
    valid_ = false;
    session_ = s.session;
    frame_ = s.frame;
    width_ = s.canvasWidth;
    height_ = s.canvasHeight;
    scene_ = std::move(s.scene);
    setOverlay(s.overlay);
    background_ = s.background;
    layers_.clear();
    for (size_t i = 0; i < s.layers.size(); ++i)
        layers_.push_back({s.layers[i], std::move(s.records[i]), 0,
                           i < s.lines.size() ? std::move(s.lines[i]) : std::vector<Line>()});
    grid_ = std::move(s.grid);
    regions_ = std::move(s.regions);
    for (uint32_t r : regions_)
        if (r >= grid_.count())
            return why = "snapshot: region " + std::to_string(r) + " is not one of the grid's",
                   false;
    holds_.assign(size_t(grid_.global()) + 1, 0);
    versions_.assign(holds_.size(), 0);
    sums_.assign(holds_.size(), 0);
    for (size_t i = 0; i < regions_.size(); ++i)
        holds_[regions_[i]] = 1, versions_[regions_[i]] = s.versions[i];
    holds_[grid_.global()] = 1;
    versions_[grid_.global()] = s.versions.back();
    for (const ReplicaLayer& l : layers_)
        for (const Primitive& p : l.records)
            if (!holds_[grid_.home(p)])
                return why = "snapshot: primitive " + std::to_string(p.id) +
                             " belongs to a region not asked for",
                       false;
    std::vector<uint32_t> touched;
    for (const ReplicaLayer& l : layers_)
        for (const Line& line : l.lines) {
            grid_.lineRegions(line, touched);
            if (std::none_of(touched.begin(), touched.end(), [&](uint32_t r) { return holds_[r]; }))
                return why = "snapshot: line " + std::to_string(line.id) +
                             " lies in no region asked for",
                       false;
        }
    recomputeSums();
    for (size_t i = 0; i <= regions_.size(); ++i) {
        const uint32_t r = i < regions_.size() ? regions_[i] : grid_.global();
        if (sums_[r] != s.sums[i])
            return why = "snapshot: region " + std::to_string(r) + "'s records differ from its sum",
                   false;
    }
    valid_ = true;
    return true;
}

ReplicaLayer* Replica::findLayer(uint32_t id) {
    for (ReplicaLayer& l : layers_)
        if (l.info.id == id)
            return &l;
    return nullptr;
}

Replica::Result Replica::checkParts(std::span<const DeltaFrame* const> parts,
                                    std::string& why) const {
    const uint64_t frame = parts.front()->frame;
    bool committed = false;
    for (const DeltaFrame* p : parts) {
        const uint32_t r = homeOf(*p);
        if (p->frame != frame)
            return why = "parts of frames " + std::to_string(frame) + " and " +
                         std::to_string(p->frame) + " together",
                   Result::Gap;
        if (!holds(r))
            return why = "a part of region " + std::to_string(r) + ", which it does not hold",
                   Result::Inconsistent;
        if (p->previous != versions_[r])
            return why = "frame " + std::to_string(frame) + ": region " + std::to_string(r) +
                         "'s part of frame " + std::to_string(p->previous) +
                         " did not arrive (it holds frame " + std::to_string(versions_[r]) + ")",
                   Result::Gap;
        if (p->commit && p->session != (session_ & 0xffff))
            return why = "a new master run", Result::Gap;
        committed = committed || p->commit;
    }
    if (!committed)
        return why = "frame " + std::to_string(frame) + " without its commit", Result::Gap;
    return Result::Applied;
}

bool Replica::applyHeader(const DeltaFrame& d) {
    bool gone = false;
    if (d.hasLayers) {
        for (const ReplicaLayer& l : layers_)
            gone = gone || std::none_of(d.layers.begin(), d.layers.end(),
                                        [&](const WireLayer& w) { return w.id == l.info.id; });
        std::vector<ReplicaLayer> next;
        next.reserve(d.layers.size());
        for (const WireLayer& info : d.layers) {
            ReplicaLayer* old = findLayer(info.id);
            next.push_back(old ? std::move(*old) : ReplicaLayer{});
            next.back().info = info;
        }
        layers_ = std::move(next);
        background_ = d.background;
    }
    if (d.hasOverlay)
        setOverlay(d.overlay);
    return gone;
}

Replica::Result Replica::apply(std::span<const DeltaFrame* const> parts, std::string& why) {
    if (!valid_)
        return why = "no snapshot yet", Result::Gap;
    if (parts.empty() || parts.front()->frame <= frame_)
        return Result::Stale;
    if (const Result r = checkParts(parts, why); r != Result::Applied)
        return valid_ = false, r;
    bool layerGone = false;
    for (const DeltaFrame* d : parts)
        if (d->global)
            layerGone = applyHeader(*d) || layerGone;
    if (!removeAll(parts, why) || !createAll(parts, why) || !updateAll(parts, why) ||
        !applyLines(parts, why))
        return fail(parts.front()->frame, why, Result::Inconsistent);
    if (layerGone) // its records went with it, unlisted: the sums start again
        recomputeSums();
    frame_ = parts.front()->frame;
    for (const DeltaFrame* d : parts)
        versions_[homeOf(*d)] = frame_;
    if (!checkSums(parts, why))
        return fail(frame_, why, Result::Inconsistent);
    return Result::Applied;
}

Replica::Result Replica::check(const DeltaFrame& d, std::string& why) {
    if (!valid_)
        return why = "no snapshot yet", Result::Gap;
    const uint32_t r = homeOf(d);
    if (!holds(r))
        return why = "a check of region " + std::to_string(r) + ", which it does not hold",
               valid_ = false, Result::Inconsistent;
    if (d.frame <= versions_[r])
        return Result::Stale;
    if (d.previous != versions_[r])
        return why = "region " + std::to_string(r) + "'s part of frame " +
                     std::to_string(d.previous) + " did not arrive",
               valid_ = false, Result::Gap;
    const DeltaFrame* one = &d;
    if (!checkSums(std::span(&one, 1), why))
        return fail(d.frame, why, Result::Inconsistent);
    versions_[r] = d.frame;
    return Result::Applied;
}

uint64_t Replica::stateHash() const {
    uint64_t sum = 0;
    for (uint32_t r = 0; r < sums_.size(); ++r)
        if (holds_[r])
            sum += sums_[r];
    return combineStateHash(ownHeaderDigest(), sum);
}

} // namespace npr
