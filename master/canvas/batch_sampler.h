// Sampling the buffers for a whole run of primitives at once: the step's inner loop, vectorised.
#pragma once

#include "canvas/buffer_stack.h"
#include "primitives/primitive.h"

#include <cstdint>

namespace npr {

/// New field values for n primitives, read from the persistent buffers at each primitive's
/// position: the same arithmetic as samplePrimitive, lane by lane. The loop is written for the
/// compiler to vectorise (gathers for the bilinear taps); an AVX2 clone is chosen at run time
/// where the CPU has it. Floating-point contraction is off project-wide, so every clone gives
/// the same bits and a replay matches on any machine.
struct SampledFields {
    float* size;
    float* angle;
    float* shape;
    uint32_t* rgba;
};
void sampleBatch(const BufferStack& stack, const LayerDefaults& defaults,
                 const Primitive* primitives, uint32_t count, const SampledFields& out);

/// The instantaneous buffers at each primitive, sampled in the same pass.
struct InstantFields {
    float* erase;
    float* motionX;
    float* motionY;
};
/// sampleBatch that also samples the erase and motion buffers (for tiles where they were
/// written). The persistent fields are read at the primitives' current places; the step
/// resamples the few that move.
void sampleBatch(const BufferStack& stack, const LayerDefaults& defaults,
                 const Primitive* primitives, uint32_t count, const SampledFields& out,
                 const InstantFields& instant);

/// Whether sampleTile copies blocks with AVX2 (the default where the CPU has it) or float by
/// float; both give the same bits, and tests run both. Returns what is now in use.
bool useAvx2TileCopy(bool on);

/// need[j] = 1 for each of n records whose fields differ from the sampled ones, or that keep
/// a directly set property (kPrimitiveDirect), else 0: the records a step must settle where
/// nothing erases, moves or is set directly.
void findChanged(const Primitive* records, uint32_t count, const SampledFields& sampled,
                 uint8_t* need);

/// The scratch of sampleTile, one per thread (about 30 KB, so it stays in the first-level
/// cache): one tile's cells and the one-cell margin its records reach, every channel of a
/// cell side by side, and the per-record work of one chunk.
struct TileSamplerScratch {
    static constexpr int kSide = kTileCells + 2; ///< the tile and a cell of margin each side
    static constexpr int kCells = kSide * kSide;
    static constexpr int kChunk = 256; ///< records sampled per pass over the block
    /// Per cell: RYB, size, orientation x and y, shape, and erase (0 where not sampled).
    alignas(64) float cells[kCells * 8];
    alignas(64) float motion[kCells * 2];
    alignas(64) int32_t index[kChunk]; ///< the record's top-left tap in `cells`
    alignas(64) float w00[kChunk], w10[kChunk], w01[kChunk], w11[kChunk];
    alignas(64) float sums[kChunk * 8];
    alignas(64) float motionSums[kChunk * 2];
};

/// A tile of fewer records than this is sampled tap by tap: copying its block would cost more.
inline constexpr uint32_t kTileBlockMinimum = 24;

/// sampleBatch for `count` records that all lie in buffer tile `tile` (a PrimitiveStore's
/// tile, or a line pass's run of points), with the same bits. The bilinear taps of scattered
/// records cost a load per channel and tap; a tile's records all read the same 18 by 18 cells,
/// so when the tile holds many, those cells are first copied side by side into `scratch` and
/// each tap becomes one contiguous load of every channel. With `instant`, erase and motion
/// are sampled too; a false return says they are zero everywhere the tile's records can reach
/// (then `instant`'s arrays are left as they were: nothing erases or moves). A tile of few
/// records is sampled tap by tap and answers true.
bool sampleTile(const BufferStack& stack, const LayerDefaults& defaults, int tile,
                const Primitive* primitives, uint32_t count, const SampledFields& out,
                const InstantFields* instant, TileSamplerScratch& scratch);

} // namespace npr
