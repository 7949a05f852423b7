// CanvasMirror.
#include "app/canvas_mirror.h"

namespace npr {

GpuLayer& CanvasMirror::layer(const Canvas& canvas, uint32_t id) {
    auto& slot = layers_[id];
    if (!slot) {
        slot = std::make_unique<GpuLayer>();
        if (const Layer* l = canvas.findLayer(id))
            slot->reset(l->primitives.liveRecords());
    }
    return *slot;
}

void CanvasMirror::reset(const Canvas& canvas) {
    layers_.clear();
    for (const auto& l : canvas.layers())
        layer(canvas, l->id).flush();
}

void CanvasMirror::apply(const Canvas& canvas, const ChangeSet& c) {
    if (c.layersChanged)
        std::erase_if(layers_,
                      [&](const auto& entry) { return canvas.findLayer(entry.first) == nullptr; });
    for (size_t i = 0; i < c.created.size(); ++i) {
        const uint32_t id = i < c.createdLayer.size() ? c.createdLayer[i] : c.layer;
        const bool fresh = !layers_.count(id);
        GpuLayer& g = layer(canvas, id);
        if (!fresh)
            g.create(c.created[i]); // a fresh mirror read the layer whole already
    }
    if (!c.updated.empty() || !c.removed.empty()) {
        GpuLayer& g = layer(canvas, c.layer);
        for (const PrimitiveUpdate& u : c.updated)
            g.update(u.state);
        for (uint32_t id : c.removed)
            g.remove(id);
    }
    for (const auto& l : canvas.layers())
        layer(canvas, l->id).flush();
}

std::vector<GpuLayerRef> CanvasMirror::refs(const Canvas& canvas) const {
    std::vector<GpuLayerRef> out;
    const ParameterBuffer& p = canvas.parameters();
    for (const auto& l : canvas.layers()) {
        auto it = layers_.find(l->id);
        if (it == layers_.end())
            continue;
        const bool active = canvas.hasActiveLayer() && canvas.activeLayer().id == l->id;
        out.push_back({it->second.get(), l->visible,
                       p.dimInactiveLayers && !active ? p.inactiveLayerOpacity : 1.0f});
    }
    return out;
}

} // namespace npr
