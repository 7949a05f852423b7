// GpuLayer: one layer's primitives kept on the GPU in z order, one instance buffer per kind,
// updated from change sets with only the changed ranges uploaded; and its lines (GpuLines).
#pragma once

#include "primitives/primitive.h"
#include "render/gpu_lines.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace npr {

class GpuLayer {
  public:
    GpuLayer();
    ~GpuLayer();
    GpuLayer(const GpuLayer&) = delete;
    GpuLayer& operator=(const GpuLayer&) = delete;

    /// Replaces everything (a snapshot, a document, a layer switched in).
    void reset(std::span<const Primitive> sortedById);
    /// A new primitive: ids only grow, so it goes at the end of its kind's array.
    void create(const Primitive& p);
    /// New field values for an existing primitive (found by id).
    void update(const Primitive& p);
    void remove(uint32_t id);
    /// Uploads what changed since the last flush and squeezes out removed records once they
    /// are a quarter of an array. New records go up as one range at the end; scattered updates
    /// go up as one small list that a compute shader writes into place, so a frame where 1% of
    /// 100k primitives changed moves about 40 KB, not the whole layer.
    void flush();

    size_t size() const;
    /// The layer's lines; flush() uploads them too.
    GpuLines& lines() { return lines_; }
    const GpuLines& lines() const { return lines_; }
    /// Bytes uploaded by the last flush (for benchmarks and stats).
    size_t uploadedBytes() const { return uploaded_; }

    struct KindView {
        unsigned buffer;
        int count;
    };
    KindView kind(PrimitiveKind k) const {
        return {kinds_[size_t(k)].buffer, int(kinds_[size_t(k)].records.size())};
    }

  private:
    struct Kind {
        std::vector<Primitive> records; ///< sorted by id; removed ones have alpha 0 until compacted
        unsigned buffer = 0;
        size_t capacity = 0;           ///< records the GPU buffer holds
        size_t uploadedSize = 0;       ///< records the GPU has (valid up to here)
        std::vector<uint32_t> changed; ///< indices below uploadedSize written since the flush
        bool full = true;              ///< re-upload everything at the next flush
        size_t removed = 0;
    };
    Primitive* find(uint32_t id, Kind** owner);
    static void touch(Kind& k, size_t index);
    void scatter(Kind& k);

    std::array<Kind, kPrimitiveKindCount> kinds_;
    GpuLines lines_;
    unsigned scatterProgram_ = 0, scatterIndices_ = 0, scatterRecords_ = 0;
    int uScatterCount_ = -1;
    size_t scatterCapacity_ = 0;
    std::vector<Primitive> scatterStaging_;
    size_t uploaded_ = 0;
};

} // namespace npr
