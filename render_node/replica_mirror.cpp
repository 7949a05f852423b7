// ReplicaMirror: the replica's layers on the GPU.
#include "replica_mirror.h"

#include <algorithm>

namespace npr {

void ReplicaMirror::load(Snapshot&& snapshot) {
    replica_.load(std::move(snapshot));
    gpu_.clear();
    for (const ReplicaLayer& l : replica_.layers()) {
        auto& g = gpu_[l.info.id];
        g = std::make_unique<GpuLayer>();
        g->reset(l.records);
        g->flush();
    }
}

Replica::Result ReplicaMirror::apply(const DeltaFrame& delta, std::string& why) {
    const Replica::Result r = replica_.apply(delta, why);
    if (r == Replica::Result::Applied)
        mirror(delta);
    return r;
}

void ReplicaMirror::mirror(const DeltaFrame& d) {
    if (d.hasLayers) {
        std::erase_if(gpu_, [&](const auto& entry) {
            return std::none_of(d.layers.begin(), d.layers.end(),
                                [&](const WireLayer& l) { return l.id == entry.first; });
        });
        for (const WireLayer& l : d.layers)
            if (!gpu_[l.id])
                gpu_[l.id] = std::make_unique<GpuLayer>();
    }
    for (size_t i = 0; i < d.created.size(); ++i)
        gpu_[d.createdLayer[i]]->create(d.created[i]);
    if (!d.updated.empty() || !d.removed.empty()) {
        GpuLayer& g = *gpu_[d.layer];
        ReplicaLayer* l = replica_.findLayer(d.layer);
        for (const PrimitiveUpdate& u : d.updated)
            if (const Primitive* p = l->find(u.state.id))
                g.update(*p);
        for (uint32_t id : d.removed)
            g.remove(id);
    }
    for (auto& [id, g] : gpu_)
        g->flush();
}

const std::vector<GpuLayerRef>& ReplicaMirror::drawList() {
    drawList_.clear();
    for (const ReplicaLayer& l : replica_.layers())
        drawList_.push_back({gpu_[l.info.id].get(), l.info.visible, l.info.opacity});
    return drawList_;
}

} // namespace npr
