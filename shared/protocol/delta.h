// Delta frames: what one master tick changed, in as few bytes as the fields allow. Creations
// carry whole records; updates carry the changed fields behind a mask; removals only ids.
// Ids in each list are coded as zigzag varint differences from the previous id, so the
// typical update (a colour or an angle) costs 6 to 8 bytes.
#pragma once

#include "primitives/primitive.h"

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
struct DeltaView {
    uint32_t session = 0; ///< the master's run: a node that sees another one resynchronises
    uint64_t frame = 0;   ///< consecutive: a node that misses one asks for a snapshot
    uint64_t stateHash =
        0; ///< the replicated state after this frame, when the master sent it (0: not)
    const std::vector<WireLayer>* layers = nullptr; ///< the whole list, when it or the look changed
    std::array<float, 3> background{1, 1, 1}; ///< RGB behind every layer (sent with the layers)
    std::span<const uint8_t> parameters;      ///< the parameter buffer, when it changed
    bool hasOverlay = false;                  ///< the overlay changed: `overlay` is all of it
    std::span<const uint8_t> overlay;         ///< encodeOverlay's bytes (empty: no interface)
    std::span<const Primitive> created;
    std::span<const uint32_t> createdLayer; ///< per created record; empty: all in `layer`
    uint32_t layer = 0;                     ///< the layer of the updates and removals
    std::span<const PrimitiveUpdate> updated;
    std::span<const uint32_t> removed;
};

/// A decoded frame; reused from frame to frame so decoding allocates nothing once warm.
struct DeltaFrame {
    uint32_t session = 0;
    uint64_t frame = 0, stateHash = 0;
    bool hasLayers = false, hasParameters = false, hasOverlay = false;
    std::vector<WireLayer> layers;
    std::array<float, 3> background{1, 1, 1};
    std::vector<uint8_t> parameters;
    std::vector<uint8_t>
        overlay; ///< encodeOverlay's bytes, when hasOverlay (decodeOverlay reads them)
    std::vector<Primitive> created; ///< quantised, alive
    std::vector<uint32_t> createdLayer;
    uint32_t layer = 0;
    /// Only the masked fields of `state` are meaningful, and its id.
    std::vector<PrimitiveUpdate> updated;
    std::vector<uint32_t> removed;
};

/// Appends the framed delta message to `out` (cleared first).
void encodeDelta(const DeltaView& delta, std::vector<uint8_t>& out);
/// Decodes a whole framed delta message; false with the reason for anything malformed.
bool decodeDelta(std::span<const uint8_t> bytes, DeltaFrame& out, std::string& error);
/// Decodes a delta payload (the bytes after the message header).
bool decodeDeltaPayload(std::span<const uint8_t> payload, DeltaFrame& out, std::string& error);

/// Writes the masked fields of `update` over `record` (the replica's copy), quantised as on
/// the wire.
void applyUpdate(Primitive& record, const PrimitiveUpdate& update);

} // namespace npr
