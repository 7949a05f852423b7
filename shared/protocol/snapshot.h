// Snapshots: the whole replicated state at one frame, zstd-compressed, for a node that joins
// late, restarts or missed a delta. And the state hash both sides compute over that state.
#pragma once

#include "protocol/delta.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

struct Snapshot {
    uint32_t session = 0;
    uint64_t frame = 0; ///< the state after this frame's delta
    int canvasWidth = 0, canvasHeight = 0;
    /// What the nodes load before drawing (textures, background picture), as JSON text; the
    /// master writes it, the node reads it (render_node/scene).
    std::string scene;
    std::vector<WireLayer> layers;               ///< bottom to top
    std::array<float, 3> background{1, 1, 1};    ///< RGB behind every layer
    std::vector<uint8_t> parameters;             ///< the parameter buffer
    std::vector<uint8_t> overlay;                ///< encodeOverlay's bytes (empty: no interface)
    std::vector<std::vector<Primitive>> records; ///< per layer, sorted by id, quantised
};

/// The framed snapshot message.
std::vector<uint8_t> encodeSnapshot(const Snapshot& snapshot, int zstdLevel = 3);
/// Decodes and validates (sizes, counts, ids increasing within a layer, known kinds).
bool decodeSnapshot(std::span<const uint8_t> bytes, Snapshot& out, std::string& error);

/// The replicated state's hash: frame, layer list, parameter bytes and every layer's records
/// (quantised, in id order). Master and replica feed it the same values.
class ReplicatedHasher {
  public:
    ReplicatedHasher(uint64_t frame, std::span<const WireLayer> layers,
                     const std::array<float, 3>& background, std::span<const uint8_t> parameters);
    ~ReplicatedHasher();
    ReplicatedHasher(const ReplicatedHasher&) = delete;
    ReplicatedHasher& operator=(const ReplicatedHasher&) = delete;
    /// One layer's live records, in the order of `layers`, each already quantised.
    void addRecords(std::span<const Primitive> records);
    void addRecord(const Primitive& record);
    void endLayer();
    uint64_t digest();

  private:
    void* state_;
};

} // namespace npr
