// Sampling the buffers for a whole run of primitives at once: the step's inner loop, vectorised.
#pragma once

#include "canvas/buffer_stack.h"
#include "primitives/primitive.h"

#include <cstdint>
#include <vector>

namespace npr {

/// New field values for n primitives, read from the persistent buffers at each primitive's
/// position: the same arithmetic as samplePrimitive. The taps and the finishing arithmetic run
/// in vector lanes; each record's four taps are summed from contiguous loads of a cell's
/// channels (a vector loop would need a gather per channel and tap). AVX-512 and AVX2 clones
/// are chosen at run time where the CPU has them. Floating-point contraction is off
/// project-wide, so every clone gives the same bits and a replay matches on any machine.
struct SampledFields {
    float* size;
    float* angle;
    float* shape;
    uint32_t* rgba;
    /// Where set, sampleTile and sampleBandTile also give findChanged's answer here, when
    /// TileSamplerScratch::changedFound says so after the call: the records are compared as their
    /// fields are finished, not in a pass of their own.
    uint32_t* changed = nullptr;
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

/// The persistent fields a tile's records can have changed in: kFieldColour, kFieldSize,
/// kFieldAngle and kFieldShape for each of colour, size, orientation and shape marked dirty
/// there (a buffer's write marks the tiles a cell of margin around it, so a clean buffer holds
/// what every record in the tile was last sampled from).
inline uint8_t dirtyFields(const BufferStack& s, int tile) {
    return uint8_t(s.marks(tile) & (kMarkColour | kMarkSize | kMarkOrientation | kMarkShape));
}
inline constexpr uint8_t kSampledFields = kFieldColour | kFieldSize | kFieldAngle | kFieldShape;

/// sampleBatch for only the fields in `fields` (of kSampledFields): each is read from its own
/// buffer with the same bits, and the others are copied from the records. A colour dab so
/// reads no cells of size, orientation or shape.
void sampleSome(const BufferStack& stack, const LayerDefaults& defaults,
                const Primitive* primitives, uint32_t count, const SampledFields& out,
                uint8_t fields);

/// How sampleTile copies a tile's cells into its block: float by float, a cell at a time with
/// AVX2, or sixteen cells at a time with AVX-512. The best the CPU has is the default; all
/// give the same bits, and tests run each.
enum class TileCopy { Plain, Avx2, Avx512 };
/// Switches the copy; false (and nothing changed) if the CPU lacks it.
bool useTileCopy(TileCopy copy);

/// changed[j] non-zero for each of n records whose fields differ from the sampled ones (as
/// changedFields compares them), or that keep a directly set property (kPrimitiveDirect), else
/// 0: the records a step must settle where nothing erases, moves or is set directly.
void findChanged(const Primitive* records, uint32_t count, const SampledFields& sampled,
                 uint32_t* changed);

/// The scratch of sampleTile and sampleBandTile, one per thread: one tile's cells and the
/// one-cell margin its records reach, every channel of a cell side by side (13 KB, for
/// sampleTile), and the per-record work of one chunk (23 KB, which with a band tile's cells
/// mostly stays in the first-level cache).
struct TileSamplerScratch {
    static constexpr int kSide = kTileCells + 2; ///< the tile and a cell of margin each side
    static constexpr int kCells = kSide * kSide;
    static constexpr int kChunk = 256; ///< records sampled per pass over the block
    /// Per cell: RYB, size, orientation x and y, shape, and erase (0 where not sampled).
    alignas(64) float cells[kCells * 8];
    alignas(64) float motion[kCells * 2];
    alignas(64) int32_t index[kChunk]; ///< the record's top-left tap in `cells`
    alignas(64) float w00[kChunk], w10[kChunk], w01[kChunk], w11[kChunk];
    /// The chunk's records a column a word (x, y, size, angle, shape, rgba, id, flags), and
    /// their sums a column a channel (RYB, size, orientation x and y, shape, erase).
    alignas(64) uint32_t words[kChunk * 8];
    alignas(64) float sums[kChunk * 8];
    alignas(64) float motionSums[kChunk * 2];
    /// What the block sums request as they go, a cache line a record (the caller sets it to the
    /// next tile's records). Requested all at once before the tile, the records were still
    /// being loaded when they were sampled and the step at a million took about a fifth longer
    /// (perhaps a burst of 80 or so requests outruns the core's miss buffers; not measured).
    const char* ahead = nullptr;
    size_t aheadBytes = 0;
    /// Whether the last sampleTile or sampleBandTile wrote SampledFields::changed (not where
    /// erase or motion act, nor where it sampled tap by tap).
    bool changedFound = false;
    /// Where changedFound: whether any record changed (if not, there is nothing to settle).
    bool anyChanged = false;
    /// Requests the rest of `ahead` at once (what a tile of fewer records than the next left).
    void requestRest() {
        for (size_t off = 0; off < aheadBytes; off += 64)
            __builtin_prefetch(ahead + off, 0, 3);
        aheadBytes = 0;
    }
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

/// Consecutive tiles of one tile row copied as one block: 16 * count + 2 cells a row, 18 rows.
/// A block's 18 short rows of every buffer sit a buffer row apart, out of the hardware
/// prefetcher's reach; a band reads each buffer row in one long run, so it streams.
struct TileBand {
    int first = -1, count = 0;
    bool instant = false; ///< erase and motion were copied
    std::vector<float, CellAllocator<float>> cells, motion;
    std::vector<uint32_t> any; ///< per tile: non-zero if erase or motion is near it
};

/// Copies tiles [first, first + count) (one tile row) into `band`, erase and motion too when
/// `instant`.
void packBand(const BufferStack& stack, int first, int count, bool instant, TileBand& band);

/// sampleTile for the records of the band's tile i (tile band.first + i), sampled from the
/// band rather than from a block of their own: the same bits, and the same answer.
bool sampleBandTile(const BufferStack& stack, const LayerDefaults& defaults, const TileBand& band,
                    int i, const Primitive* primitives, uint32_t count, const SampledFields& out,
                    const InstantFields* instant, TileSamplerScratch& scratch);

} // namespace npr
