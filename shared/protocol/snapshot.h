// Snapshots: the replicated state at one frame, zstd-compressed, for a node that joins late,
// restarts or missed a delta: the header state and the records of the regions the node asked
// for (shared/protocol/regions.h). And the header digest both sides hash that state with.
#pragma once

#include "protocol/delta.h"
#include "protocol/regions.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

struct Snapshot {
    uint32_t session = 0;
    uint64_t frame = 0; ///< the state after this frame's parts
    int canvasWidth = 0, canvasHeight = 0;
    /// What the nodes load before drawing (textures, background picture), as JSON text; the
    /// master writes it, the node reads it (render_node/scene).
    std::string scene;
    std::vector<WireLayer> layers;            ///< bottom to top
    std::array<float, 3> background{1, 1, 1}; ///< RGB behind every layer
    std::vector<uint8_t> overlay;             ///< encodeOverlay's bytes (empty: no interface)
    /// The master's grid, or only its digest when the node said it has that grid (the node
    /// puts its own in `grid` before loading).
    bool gridIncluded = true;
    uint64_t gridDigest = 0;
    RegionGrid grid;
    /// The regions it holds (increasing), and the global part; per each of them and then the
    /// global part, the sum of its records and the frame of its last part.
    std::vector<uint32_t> regions;
    std::vector<uint64_t> sums, versions;
    std::vector<std::vector<Primitive>> records; ///< per layer, sorted by id, quantised
    /// Per layer, sorted by id, quantised: the lines of the regions held (a line is in every
    /// region its bounds touch).
    std::vector<std::vector<Line>> lines;
};

/// The framed snapshot message.
std::vector<uint8_t> encodeSnapshot(const Snapshot& snapshot, int zstdLevel = 3);
/// Decodes and validates (sizes, counts, ids increasing within a layer, known kinds, the grid
/// and the regions held).
bool decodeSnapshot(std::span<const uint8_t> bytes, Snapshot& out, std::string& error);

/// The digest of the state outside the records (layer list, background, overlay): with the
/// records' sum it makes the replicated state hash (combineStateHash).
uint64_t headerDigest(std::span<const WireLayer> layers, const std::array<float, 3>& background,
                      std::span<const uint8_t> overlay);

} // namespace npr
