// ChangeSet: what one step changed, as record snapshots and field masks: the input of a delta
// frame.
#pragma once

#include "primitives/line.h"
#include "primitives/primitive.h"

#include <cstdint>
#include <vector>

namespace npr {

struct ChangeSet {
    uint64_t frame = 0;
    uint32_t layer = 0; ///< id of the layer that was stepped (updates, removals)
    /// Primitives created since the last step, as they are after it, sorted by id. Each is
    /// paired with its layer, which is the stepped layer unless layers were switched.
    std::vector<Primitive> created;
    std::vector<uint32_t> createdLayer;
    std::vector<PrimitiveUpdate> updated; ///< in tile order; never lists a created primitive
    std::vector<uint32_t> removed;        ///< ids
    /// Lines (primitives/line.h): created ones whole, in id order, each with its layer;
    /// updated ones with the points that changed (each update names its layer); removed ones
    /// by id, in the stepped layer.
    std::vector<Line> createdLines;
    std::vector<uint32_t> createdLineLayer;
    std::vector<LineUpdate> updatedLines;
    std::vector<uint32_t> removedLines;
    bool layersChanged = false; ///< added, removed, reordered, shown, hidden, activated
    bool parametersChanged = false;
    uint32_t dirtyTiles = 0; ///< tiles any buffer marked dirty before the step
    uint32_t visited = 0;    ///< primitives revisited by the step

    void clear() {
        created.clear();
        createdLayer.clear();
        updated.clear();
        removed.clear();
        createdLines.clear();
        createdLineLayer.clear();
        updatedLines.clear();
        removedLines.clear();
        layersChanged = parametersChanged = false;
        dirtyTiles = visited = 0;
    }
    bool empty() const {
        return created.empty() && updated.empty() && removed.empty() && createdLines.empty() &&
               updatedLines.empty() && removedLines.empty() && !layersChanged && !parametersChanged;
    }
};

} // namespace npr
