// GpuLines: one layer's lines on the GPU, a slot of 64 vertices per line in z order, updated a
// line at a time.
#pragma once

#include "primitives/line.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace npr {

/// What the line shader reads per control point (std430, 32 bytes): the point, half the
/// ribbon's width there (taper and nib applied: lineHalfWidths), its arc-length fraction, its
/// colour, and which point of which line it is.
struct LineVertex {
    float x = 0, y = 0, halfWidth = 0, u = 0;
    uint32_t rgba = 0, texture = 0, index = 0, count = 0;
};
static_assert(sizeof(LineVertex) == 32);

/// Writes a line's kLineMaxPoints vertices (the unused ones say so by their index).
void lineVertices(const Line& line, LineVertex* out);

class GpuLines {
  public:
    GpuLines();
    ~GpuLines();
    GpuLines(const GpuLines&) = delete;
    GpuLines& operator=(const GpuLines&) = delete;

    void reset(std::span<const Line> sortedById);
    /// A new line; one older than the newest (an undo brought it back) is put where it belongs.
    void create(const Line& line);
    void update(const Line& line);
    void remove(uint32_t id);
    /// Uploads the slots that changed (a line being drawn costs 2 KB a frame), everything after
    /// an insertion or a compaction (when a quarter of the slots are removed lines).
    void flush();

    unsigned buffer() const { return buffer_; }
    /// Slots on the GPU (live and removed lines): the draw has kLineMaxPoints instances each.
    int slots() const { return int(uploadedSlots_); }
    size_t size() const { return lines_.size() - removed_; }
    size_t uploadedBytes() const { return uploaded_; }

  private:
    Line* find(uint32_t id);
    void touch(size_t slot);

    std::vector<Line> lines_; ///< sorted by id; a removed line has no points until compaction
    std::vector<uint32_t> changed_;
    std::vector<LineVertex> staging_;
    unsigned buffer_ = 0;
    size_t capacity_ = 0, uploadedSlots_ = 0, removed_ = 0, uploaded_ = 0;
    bool full_ = true;
};

} // namespace npr
