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
    std::string error;
    if (bytes.empty() || !decodeOverlay(bytes, overlay_, error))
        overlay_.clear();
    ++overlayVersion_;
}

void Replica::load(Snapshot&& s) {
    session_ = s.session;
    frame_ = s.frame;
    width_ = s.canvasWidth;
    height_ = s.canvasHeight;
    scene_ = std::move(s.scene);
    parameters_ = std::move(s.parameters);
    setOverlay(s.overlay);
    background_ = s.background;
    layers_.clear();
    for (size_t i = 0; i < s.layers.size(); ++i)
        layers_.push_back({s.layers[i], std::move(s.records[i]), 0});
    valid_ = true;
}

ReplicaLayer* Replica::findLayer(uint32_t id) {
    for (ReplicaLayer& l : layers_)
        if (l.info.id == id)
            return &l;
    return nullptr;
}

Replica::Result Replica::apply(const DeltaFrame& d, std::string& why) {
    if (!valid_)
        return why = "no snapshot yet", Result::Gap;
    if (d.session != session_)
        return why = "a new master run", valid_ = false, Result::Gap;
    if (d.frame <= frame_)
        return Result::Stale;
    if (d.frame != frame_ + 1)
        return why = "frame " + std::to_string(d.frame) + " after " + std::to_string(frame_),
               valid_ = false, Result::Gap;
    const auto inconsistent = [&](std::string what) {
        why = "frame " + std::to_string(d.frame) + ": " + std::move(what);
        valid_ = false;
        return Result::Inconsistent;
    };
    if (d.hasLayers) {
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
    if (d.hasParameters)
        parameters_ = d.parameters;
    if (d.hasOverlay)
        setOverlay(d.overlay);
    for (size_t i = 0; i < d.created.size(); ++i) {
        ReplicaLayer* l = findLayer(d.createdLayer[i]);
        if (!l)
            return inconsistent("a primitive created in unknown layer " +
                                std::to_string(d.createdLayer[i]));
        if (l->records.empty() || l->records.back().id < d.created[i].id) {
            l->records.push_back(d.created[i]);
            continue;
        }
        // Older than the newest: an undo brought it back. Into its place by id (or over its
        // removed record, still there until the layer is compacted).
        const auto it = std::lower_bound(l->records.begin(), l->records.end(), d.created[i].id,
                                         [](const Primitive& r, uint32_t id) { return r.id < id; });
        if (it != l->records.end() && it->id == d.created[i].id) {
            if (it->flags != 0)
                return inconsistent("created primitive " + std::to_string(d.created[i].id) +
                                    " exists already");
            *it = d.created[i];
            --l->removed;
        } else {
            l->records.insert(it, d.created[i]);
        }
    }
    if (!d.updated.empty() || !d.removed.empty()) {
        ReplicaLayer* l = findLayer(d.layer);
        if (!l)
            return inconsistent("changes to unknown layer " + std::to_string(d.layer));
        for (const PrimitiveUpdate& u : d.updated) {
            Primitive* p = l->find(u.state.id);
            if (!p)
                return inconsistent("an update of unknown primitive " + std::to_string(u.state.id));
            applyUpdate(*p, u);
        }
        for (uint32_t id : d.removed) {
            Primitive* p = l->find(id);
            if (!p)
                return inconsistent("the removal of unknown primitive " + std::to_string(id));
            p->flags = 0;
            ++l->removed;
        }
        if (l->removed * 4 > l->records.size()) {
            std::erase_if(l->records, [](const Primitive& p) { return p.flags == 0; });
            l->removed = 0;
        }
    }
    frame_ = d.frame;
    if (d.stateHash && d.stateHash != stateHash())
        return inconsistent("state hash differs from the master's");
    return Result::Applied;
}

uint64_t Replica::stateHash() const {
    std::vector<WireLayer> infos;
    infos.reserve(layers_.size());
    for (const ReplicaLayer& l : layers_)
        infos.push_back(l.info);
    ReplicatedHasher h(frame_, infos, background_, parameters_);
    for (const ReplicaLayer& l : layers_) {
        for (const Primitive& p : l.records)
            if (p.flags)
                h.addRecord(p);
        h.endLayer();
    }
    return h.digest();
}

} // namespace npr
