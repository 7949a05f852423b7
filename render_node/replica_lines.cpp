// The replica's lines: a frame's creations, updates and departures, which may come in several
// parts (one per held region the line touches), and their share of the sums.
#include "replica.h"

#include "protocol/line_wire.h"

#include <algorithm>

namespace npr {

Line* ReplicaLayer::findLine(uint32_t id) {
    auto it = std::lower_bound(lines.begin(), lines.end(), id,
                               [](const Line& l, uint32_t v) { return l.id < v; });
    return it != lines.end() && it->id == id ? &*it : nullptr;
}
const Line* ReplicaLayer::findLine(uint32_t id) const {
    return const_cast<ReplicaLayer*>(this)->findLine(id);
}

void Replica::placeLine(uint32_t layer, const Line& line, int sign) {
    const uint64_t h = lineHash(layer, line);
    uint64_t& sum = sums_[grid_.lineHome(line)];
    sum = sign > 0 ? sum + h : sum - h;
}

namespace {

/// The layer holding line `id` (removals name the stepped layer; an undo's may be another).
ReplicaLayer* layerOfLine(std::vector<ReplicaLayer>& layers, uint32_t id, uint32_t first) {
    for (ReplicaLayer& l : layers)
        if (l.info.id == first && l.findLine(id))
            return &l;
    for (ReplicaLayer& l : layers)
        if (l.findLine(id))
            return &l;
    return nullptr;
}

} // namespace

bool Replica::applyLines(std::span<const DeltaFrame* const> parts, std::string& why) {
    // Lines some part of the frame still carries: a removal of one of them is its departure
    // from one region while it stays in another.
    std::vector<uint32_t> kept;
    for (const DeltaFrame* d : parts) {
        for (const Line& l : d->createdLines)
            kept.push_back(l.id);
        for (const LineUpdate& u : d->updatedLines)
            kept.push_back(u.state.id);
    }
    std::sort(kept.begin(), kept.end());
    for (const DeltaFrame* d : parts)
        for (uint32_t id : d->removedLines) {
            if (std::binary_search(kept.begin(), kept.end(), id))
                continue;
            ReplicaLayer* l = layerOfLine(layers_, id, d->layer);
            if (!l)
                continue; // gone already: it left two held regions at once
            Line* line = l->findLine(id);
            placeLine(l->info.id, *line, -1);
            l->lines.erase(l->lines.begin() + (line - l->lines.data()));
        }
    for (const DeltaFrame* d : parts)
        for (size_t i = 0; i < d->createdLines.size(); ++i) {
            ReplicaLayer* l = findLayer(d->createdLineLayer[i]);
            if (!l)
                return why = "a line created in unknown layer " +
                             std::to_string(d->createdLineLayer[i]),
                       false;
            const Line& line = d->createdLines[i];
            if (Line* old = l->findLine(line.id)) { // from another held region, or it arrives
                placeLine(l->info.id, *old, -1);    // in one more
                *old = line;
            } else {
                l->lines.insert(
                    std::lower_bound(l->lines.begin(), l->lines.end(), line.id,
                                     [](const Line& a, uint32_t v) { return a.id < v; }),
                    line);
            }
            placeLine(l->info.id, line, +1);
        }
    for (const DeltaFrame* d : parts)
        for (const LineUpdate& u : d->updatedLines) {
            ReplicaLayer* l = findLayer(u.layer);
            Line* line = l ? l->findLine(u.state.id) : nullptr;
            if (!line)
                return why = "an update of unknown line " + std::to_string(u.state.id), false;
            placeLine(l->info.id, *line, -1);
            const bool whole = applyLineUpdate(*line, u);
            placeLine(l->info.id, *line, +1);
            if (!whole)
                return why = "line " + std::to_string(u.state.id) +
                             " grew by a point that came without all its fields",
                       false;
        }
    return true;
}

} // namespace npr
