// The canvas's wire view.
#include "broadcast/wire_view.h"

#include "protocol/line_wire.h"
#include "protocol/quantize.h"

#include <glm/common.hpp>

#include <algorithm>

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

void FrameEncoder::reset(const Canvas& canvas) {
    router_.rebuild(canvas);
    for (uint32_t r = 0; r <= grid().global(); ++r)
        router_.published(r, 0);
    layers_ = wireLayers(canvas);
    background_ = background(canvas);
}

void FrameEncoder::setOverlay(const std::vector<uint8_t>& overlay) {
    if (overlay == overlay_)
        return;
    overlay_ = overlay;
    overlayChanged_ = true;
}

uint64_t FrameEncoder::headerDigest() const {
    return npr::headerDigest(layers_, background_, overlay_);
}

uint64_t FrameEncoder::heldHash(const std::vector<uint8_t>& holds) const {
    uint64_t sum = router_.sum(grid().global());
    for (uint32_t r = 0; r < grid().global(); ++r)
        if (r < holds.size() && holds[r])
            sum += router_.sum(r);
    return combineStateHash(headerDigest(), sum);
}

uint64_t FrameEncoder::stateHash() const {
    return combineStateHash(headerDigest(), router_.total());
}

WirePart& FrameEncoder::nextPart(uint32_t region) {
    if (used_ == parts_.size())
        parts_.emplace_back();
    WirePart& p = parts_[used_++];
    p.region = region;
    p.topic = region == grid().global() ? globalTopic() : regionTopic(region);
    p.commits.clear();
    p.commitAll = false;
    return p;
}

namespace {

DeltaView viewOf(const RoutedPart& p, const ChangeSet& c) {
    DeltaView d;
    d.created = p.created;
    d.createdLayer = p.createdLayer;
    d.layer = c.layer;
    d.updated = p.updated;
    d.removed = p.removed;
    d.createdLines = p.createdLines;
    d.createdLineLayer = p.createdLineLayer;
    d.updatedLines = p.updatedLines;
    d.removedLines = p.removedLines;
    return d;
}

} // namespace

bool FrameEncoder::headerUpdate(const Canvas& canvas, const ChangeSet& c) {
    // The parameter buffer itself stays on the master (nothing a node draws reads it); what it
    // sets that nodes show, the layers' opacity and the background, goes out when it changed.
    if (!c.layersChanged && !c.parametersChanged)
        return false;
    std::vector<WireLayer> layers = wireLayers(canvas);
    const std::array<float, 3> b = background(canvas);
    if (layers == layers_ && b == background_)
        return false;
    layers_ = std::move(layers);
    background_ = b;
    router_.headerChanged();
    return true;
}

std::span<const WirePart> FrameEncoder::encode(const Canvas& canvas, const ChangeSet& c,
                                               uint32_t session, bool check,
                                               std::span<const NodeRegions> nodes) {
    used_ = 0;
    const bool layers = headerUpdate(canvas, c), overlay = overlayChanged_;
    if (overlay)
        router_.headerChanged();
    router_.route(canvas, c, check);
    for (uint32_t r : router_.changedRegions())
        nextPart(r);
    const bool global = router_.globalTouched();
    if (global)
        nextPart(grid().global());
    assignCommits(nodes, global && !router_.checkOnly(grid().global()));
    for (size_t i = 0; i < used_; ++i) {
        WirePart& part = parts_[i];
        DeltaView d = viewOf(router_.part(part.region), c);
        d.session = session;
        d.frame = canvas.frame();
        d.global = part.region == grid().global();
        d.previous = router_.version(part.region);
        d.hasSum = router_.checked(part.region);
        d.sum = router_.sum(part.region);
        d.commits = part.commits;
        d.commitAll = part.commitAll;
        if (d.global) {
            d.headerDigest = headerDigest();
            if (layers)
                d.layers = &layers_, d.background = background_;
            d.hasOverlay = overlay;
            d.overlay = overlay_;
        }
        encodeDelta(d, part.bytes, &part.sizes);
        router_.published(part.region, canvas.frame());
    }
    overlayChanged_ = false;
    return {parts_.data(), used_};
}

void FrameEncoder::assignCommits(std::span<const NodeRegions> nodes, bool global) {
    if (used_ == 0)
        return;
    if (global) { // every node receives the global part, published last
        parts_[used_ - 1].commitAll = true;
        return;
    }
    for (const NodeRegions& n : nodes) {
        size_t last = used_;
        for (size_t i = 0; i < used_; ++i)
            if (parts_[i].region < n.holds->size() && (*n.holds)[parts_[i].region] &&
                !router_.checkOnly(parts_[i].region)) // a sum alone draws nothing
                last = i;
        if (last < used_)
            parts_[last].commits.push_back(n.id);
    }
}

Snapshot makeSnapshot(const Canvas& canvas, const FrameEncoder& encoder, uint32_t session,
                      std::string scene, const std::vector<uint32_t>& regions) {
    const RegionRouter& router = encoder.router();
    const uint32_t global = encoder.grid().global();
    std::vector<uint8_t> holds(size_t(global) + 1, 0);
    for (uint32_t r : regions)
        holds[r] = 1;
    holds[global] = 1;
    Snapshot s;
    s.session = session;
    s.frame = canvas.frame();
    s.canvasWidth = canvas.config().width;
    s.canvasHeight = canvas.config().height;
    s.scene = std::move(scene);
    s.layers = wireLayers(canvas);
    s.background = background(canvas);
    s.overlay = encoder.overlay();
    s.grid = encoder.grid();
    s.regions = regions;
    for (uint32_t r : regions)
        s.sums.push_back(router.sum(r)), s.versions.push_back(router.version(r));
    s.sums.push_back(router.sum(global));
    s.versions.push_back(router.version(global));
    for (const auto& l : canvas.layers()) {
        std::vector<Primitive> records = l->primitives.liveRecords();
        std::erase_if(records, [&](const Primitive& p) { return !holds[router.homeOf(p.id)]; });
        for (Primitive& p : records)
            p = wire::quantize(p);
        s.records.push_back(std::move(records));
        std::vector<Line>& lines = s.lines.emplace_back();
        for (const Line& line : l->lines.lines()) {
            const auto in = router.lineRegionsOf(line.id);
            if (std::any_of(in.begin(), in.end(), [&](uint32_t r) { return holds[r] != 0; }))
                lines.push_back(quantizeLine(line));
        }
    }
    return s;
}

uint64_t replicatedHash(const Canvas& canvas, std::span<const uint8_t> overlay) {
    uint64_t sum = 0;
    for (const auto& l : canvas.layers()) {
        l->primitives.forEach(
            [&](const Primitive& p) { sum += recordHash(l->id, wire::quantize(p)); });
        for (const Line& line : l->lines.lines())
            sum += lineHash(l->id, quantizeLine(line));
    }
    return combineStateHash(headerDigest(wireLayers(canvas), background(canvas), overlay), sum);
}

} // namespace npr
