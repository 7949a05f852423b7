// ReplicaMirror: the replica's layers on the GPU.
#include "replica_mirror.h"

#include <algorithm>

namespace npr {

bool ReplicaMirror::load(Snapshot&& snapshot, std::string& why) {
    gpu_.clear();
    if (!replica_.load(std::move(snapshot), why))
        return false;
    for (const ReplicaLayer& l : replica_.layers()) {
        auto& g = gpu_[l.info.id];
        g = std::make_unique<GpuLayer>();
        g->reset(l.records);
        g->lines().reset(l.lines);
        g->flush();
    }
    return true;
}

Replica::Result ReplicaMirror::apply(std::span<const DeltaFrame* const> parts, std::string& why) {
    const Replica::Result r = replica_.apply(parts, why);
    if (r == Replica::Result::Applied)
        mirror(parts);
    return r;
}

void ReplicaMirror::mirror(std::span<const DeltaFrame* const> parts) {
    for (const DeltaFrame* d : parts)
        if (d->global && d->hasLayers) {
            std::erase_if(gpu_, [&](const auto& entry) {
                return std::none_of(d->layers.begin(), d->layers.end(),
                                    [&](const WireLayer& l) { return l.id == entry.first; });
            });
            for (const WireLayer& l : d->layers)
                if (!gpu_[l.id])
                    gpu_[l.id] = std::make_unique<GpuLayer>();
        }
    // As the replica applied them: departures before arrivals.
    for (const DeltaFrame* d : parts)
        if (!d->removed.empty()) {
            GpuLayer& g = *gpu_[d->layer];
            for (uint32_t id : d->removed)
                g.remove(id);
        }
    for (const DeltaFrame* d : parts)
        for (size_t i = 0; i < d->created.size(); ++i)
            gpu_[d->createdLayer[i]]->create(d->created[i]);
    for (const DeltaFrame* d : parts)
        if (!d->updated.empty()) {
            GpuLayer& g = *gpu_[d->layer];
            ReplicaLayer* l = replica_.findLayer(d->layer);
            for (const PrimitiveUpdate& u : d->updated)
                if (const Primitive* p = l->find(u.state.id))
                    g.update(*p);
        }
    mirrorLines(parts);
    for (auto& [id, g] : gpu_)
        g->flush();
}

void ReplicaMirror::mirrorLines(std::span<const DeltaFrame* const> parts) {
    const auto sync = [&](uint32_t layer, uint32_t id) {
        const ReplicaLayer* l = replica_.findLayer(layer);
        const Line* line = l ? l->findLine(id) : nullptr;
        if (line && gpu_[layer])
            gpu_[layer]->lines().update(*line);
    };
    for (const DeltaFrame* d : parts) {
        for (uint32_t id : d->removedLines)
            for (auto& [layer, g] : gpu_) {
                const ReplicaLayer* l = replica_.findLayer(layer);
                if (!l || !l->findLine(id))
                    g->lines().remove(id);
            }
        for (size_t i = 0; i < d->createdLines.size(); ++i)
            sync(d->createdLineLayer[i], d->createdLines[i].id);
        for (const LineUpdate& u : d->updatedLines)
            sync(u.layer, u.state.id);
    }
}

const std::vector<GpuLayerRef>& ReplicaMirror::drawList() {
    drawList_.clear();
    for (const ReplicaLayer& l : replica_.layers())
        drawList_.push_back({gpu_[l.info.id].get(), l.info.visible, l.info.opacity});
    return drawList_;
}

} // namespace npr
