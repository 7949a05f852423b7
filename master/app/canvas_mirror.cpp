// CanvasMirror.
#include "app/canvas_mirror.h"

namespace npr {

GpuLayer& CanvasMirror::layer(const Canvas& canvas, uint32_t id) {
    auto& slot = layers_[id];
    if (!slot) {
        slot = std::make_unique<GpuLayer>();
        if (const Layer* l = canvas.findLayer(id)) {
            slot->reset(l->primitives.liveRecords());
            slot->lines().reset(l->lines.lines());
        }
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
    applyLines(canvas, c);
    for (const auto& l : canvas.layers())
        layer(canvas, l->id).flush();
}

void CanvasMirror::applyLines(const Canvas& canvas, const ChangeSet& c) {
    for (size_t i = 0; i < c.createdLines.size(); ++i) {
        const uint32_t id = i < c.createdLineLayer.size() ? c.createdLineLayer[i] : c.layer;
        const bool fresh = !layers_.count(id);
        GpuLayer& g = layer(canvas, id);
        if (!fresh)
            g.lines().create(c.createdLines[i]);
    }
    for (const LineUpdate& u : c.updatedLines)
        if (canvas.findLayer(u.layer))
            layer(canvas, u.layer).lines().update(u.state);
    if (!c.removedLines.empty()) {
        GpuLines& g = layer(canvas, c.layer).lines();
        for (uint32_t id : c.removedLines)
            g.remove(id);
    }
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
