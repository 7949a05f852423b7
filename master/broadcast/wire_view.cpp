// The canvas's wire view.
#include "broadcast/wire_view.h"

#include "protocol/quantize.h"

#include <glm/common.hpp>

namespace npr {

std::vector<WireLayer> wireLayers(const Canvas& canvas) {
    std::vector<WireLayer> out;
    const ParameterBuffer& p = canvas.parameters();
    for (const auto& l : canvas.layers()) {
        const bool active = canvas.hasActiveLayer() && canvas.activeLayer().id == l->id;
        out.push_back(
            {l->id, l->visible, p.dimInactiveLayers && !active ? p.inactiveLayerOpacity : 1.0f});
    }
    return out;
}

std::array<float, 3> background(const Canvas& canvas) {
    const glm::vec3 b =
        glm::clamp(canvas.parameters().background, glm::vec3(0.0f), glm::vec3(1.0f));
    return {b.x, b.y, b.z};
}

DeltaView DeltaBuilder::build(const Canvas& canvas, const ChangeSet& c, uint32_t session,
                              uint64_t stateHash) {
    DeltaView d;
    d.session = session;
    d.frame = canvas.frame();
    d.stateHash = stateHash;
    if (c.layersChanged || c.parametersChanged) {
        layers_ = wireLayers(canvas);
        d.layers = &layers_;
        d.background = background(canvas);
    }
    if (c.parametersChanged) {
        parameters_ = canvas.parameters().serialize();
        d.parameters = parameters_;
    }
    if (overlayChanged_) {
        d.hasOverlay = true;
        d.overlay = overlay_;
        overlayChanged_ = false;
    }
    d.created = c.created;
    d.createdLayer = c.createdLayer;
    d.layer = c.layer;
    d.updated = c.updated;
    d.removed = c.removed;
    return d;
}

void DeltaBuilder::setOverlay(const std::vector<uint8_t>& overlay) {
    if (overlay == overlay_)
        return;
    overlay_ = overlay;
    overlayChanged_ = true;
}

Snapshot makeSnapshot(const Canvas& canvas, uint32_t session, std::string scene,
                      std::span<const uint8_t> overlay) {
    Snapshot s;
    s.session = session;
    s.frame = canvas.frame();
    s.canvasWidth = canvas.config().width;
    s.canvasHeight = canvas.config().height;
    s.scene = std::move(scene);
    s.layers = wireLayers(canvas);
    s.background = background(canvas);
    s.parameters = canvas.parameters().serialize();
    s.overlay.assign(overlay.begin(), overlay.end());
    for (const auto& l : canvas.layers()) {
        std::vector<Primitive> records = l->primitives.liveRecords();
        for (Primitive& p : records)
            p = wire::quantize(p);
        s.records.push_back(std::move(records));
    }
    return s;
}

uint64_t replicatedHash(const Canvas& canvas) {
    const std::vector<WireLayer> layers = wireLayers(canvas);
    const std::vector<uint8_t> parameters = canvas.parameters().serialize();
    ReplicatedHasher h(canvas.frame(), layers, background(canvas), parameters);
    for (const auto& l : canvas.layers()) {
        for (const Primitive& p : l->primitives.liveRecords())
            h.addRecord(wire::quantize(p));
        h.endLayer();
    }
    return h.digest();
}

} // namespace npr
