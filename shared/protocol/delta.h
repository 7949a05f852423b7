// Delta frames: what one master tick changed, in as few bytes as the fields allow. Creations
// carry whole records; updates carry the changed fields behind a mask; removals only ids.
// Ids in each list are coded as zigzag varint differences from the previous id, so the
// typical update (a colour or an angle) costs 6 to 8 bytes.
#pragma once

#include "primitives/line.h"
#include "primitives/primitive.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// A layer as the wall sees it: bottom to top in a delta's or a snapshot's list.
struct WireLayer {
    uint32_t id = 0;
    bool visible = true;
    float opacity = 1.0f; ///< inactive layers are dimmed when the parameter buffer says so
    bool operator==(const WireLayer&) const = default;
};

/// What an encoder reads: views into the master's change set, nothing copied.
///
/// A frame travels as parts (shared/protocol/regions.h): one per region that changed, each on
/// its region's topic, and, when the frame changes the layers, the overlay or the records too
/// large for a region, a global part every node receives. Each part names the frame of its
/// region's previous part, so a node sees a lost one; the last part a node receives of a
/// frame says so (the commit), and the node applies the frame's parts together.
struct DeltaView {
    /// The master's run (its low 16 bits in commits): another one means resynchronise.
    uint32_t session = 0;
    uint64_t frame = 0;
    bool global = false;   ///< the global part; otherwise a region's (its topic says which)
    uint64_t previous = 0; ///< the frame of this region's previous part (0: none yet)
    bool hasSum = false;   ///< a check: the part's records sum (and the header digest) now
    uint64_t sum = 0;
    uint64_t headerDigest = 0; ///< the global part's, with the sum
    /// The nodes (by id) for which this is the frame's last part; commitAll: every node.
    bool commitAll = false;
    std::span<const uint32_t> commits;
    // The global part's.
    const std::vector<WireLayer>* layers = nullptr; ///< the whole list, when it or the look changed
    std::array<float, 3> background{1, 1, 1}; ///< RGB behind every layer (sent with the layers)
    bool hasOverlay = false;                  ///< the overlay changed: `overlay` is all of it
    std::span<const uint8_t> overlay;         ///< encodeOverlay's bytes (empty: no interface)
    // Every part's.
    std::span<const Primitive> created;
    std::span<const uint32_t> createdLayer; ///< per created record; empty: all in `layer`
    uint32_t layer = 0;                     ///< the layer of the updates and removals
    std::span<const PrimitiveUpdate> updated;
    std::span<const uint32_t> removed;
    /// Lines (primitives/line.h): whole ones with their layers, updates (each names its layer)
    /// with the points that changed, removals in `layer`.
    std::span<const Line> createdLines;
    std::span<const uint32_t> createdLineLayer; ///< per created line; empty: all in `layer`
    std::span<const LineUpdate> updatedLines;
    std::span<const uint32_t> removedLines;
};

/// The encoded size of each entry of a part, in the order of its lists (what filtering
/// record by record would send).
struct DeltaEntrySizes {
    std::vector<uint16_t> created, updated, removed;
};

/// A decoded part; reused from frame to frame so decoding allocates nothing once warm.
struct DeltaFrame {
    uint32_t region = 0; ///< from the topic (the global part: the grid's global())
    uint64_t frame = 0;
    bool global = false;
    uint64_t previous = 0;
    bool hasSum = false;
    uint64_t sum = 0, headerDigest = 0;
    bool commit = false, commitAll = false;
    uint32_t session = 0; ///< with a commit: the low 16 bits of the master's run
    std::vector<uint32_t> commits;
    bool hasLayers = false, hasOverlay = false;
    std::vector<WireLayer> layers;
    std::array<float, 3> background{1, 1, 1};
    std::vector<uint8_t>
        overlay; ///< encodeOverlay's bytes, when hasOverlay (decodeOverlay reads them)
    std::vector<Primitive> created; ///< quantised, alive
    std::vector<uint32_t> createdLayer;
    uint32_t layer = 0;
    /// Only the masked fields of `state` are meaningful, and its id.
    std::vector<PrimitiveUpdate> updated;
    std::vector<uint32_t> removed;
    std::vector<Line> createdLines; ///< quantised, alive
    std::vector<uint32_t> createdLineLayer;
    /// Only the sent points' masked fields are meaningful (and the id and count).
    std::vector<LineUpdate> updatedLines;
    std::vector<uint32_t> removedLines;
    bool hasLines() const {
        return !createdLines.empty() || !updatedLines.empty() || !removedLines.empty();
    }
    /// A part that holds its region's sum and nothing else (the region had no change since it
    /// became due for a check): checked on arrival, not drawn.
    bool checkOnly() const {
        return hasSum && !commit && created.empty() && updated.empty() && removed.empty() &&
               !hasLines() && !hasLayers && !hasOverlay;
    }
    /// Whether the frame's commit names this node.
    bool commitsTo(uint32_t node) const {
        return commit &&
               (commitAll || std::find(commits.begin(), commits.end(), node) != commits.end());
    }
};

/// Writes the framed delta message into `out` (its old contents replaced); with `sizes`, each
/// entry's encoded size too.
void encodeDelta(const DeltaView& delta, std::vector<uint8_t>& out,
                 DeltaEntrySizes* sizes = nullptr);
/// Decodes a whole framed delta message (one part); false with the reason for anything malformed.
bool decodeDelta(std::span<const uint8_t> bytes, DeltaFrame& out, std::string& error);
/// Decodes a delta payload (the bytes after the message header).
bool decodeDeltaPayload(std::span<const uint8_t> payload, DeltaFrame& out, std::string& error);

/// Writes the masked fields of `update` over `record` (the replica's copy), quantised as on
/// the wire.
void applyUpdate(Primitive& record, const PrimitiveUpdate& update);

} // namespace npr
