// BufferStack: construction, end-of-step clearing, channel layout for EXR and hashing.
#include "canvas/buffer_stack.h"

#include "core/hash.h"

namespace npr {

const char* const BufferStack::kChannelNames[kChannelCount] = {
    "colour.R", "colour.Y", "colour.B", "size", "orientation.x", "orientation.y", "shape"};

BufferStack::BufferStack(const BufferGeometry& geometry, const LayerDefaults& defaults)
    : colour(geometry, defaults.colour), size(geometry, defaults.size),
      orientation(geometry, defaults.orientation), shape(geometry, defaults.shape),
      motion(geometry), erase(geometry), geometry_(geometry), dirty_(geometry.tileCount()) {
    colour.setDirtyList(&dirty_, kMarkColour);
    size.setDirtyList(&dirty_, kMarkSize);
    orientation.setDirtyList(&dirty_, kMarkOrientation);
    shape.setDirtyList(&dirty_, kMarkShape);
    motion.setDirtyList(&dirty_, kMarkMotion);
    erase.setDirtyList(&dirty_, kMarkErase);
}

DirectBuffers& BufferStack::makeDirect() {
    if (!direct_) {
        direct_ = std::make_unique<DirectBuffers>(geometry_);
        direct_->colour.setDirtyList(&dirty_, kMarkDirect);
        direct_->size.setDirtyList(&dirty_, kMarkDirect);
        direct_->orientation.setDirtyList(&dirty_, kMarkDirect);
        direct_->shape.setDirtyList(&dirty_, kMarkDirect);
    }
    return *direct_;
}

void BufferStack::markAllDirty() {
    colour.markAllDirty();
    size.markAllDirty();
    orientation.markAllDirty();
    shape.markAllDirty();
}

[[gnu::always_inline]] inline void BufferStack::finishTile(int t) {
    // Only the buffers that marked the tile hold a flag there (each mark sets both).
    const uint8_t m = marks(t);
    if (m & kMarkColour)
        colour.clearTile(t);
    if (m & kMarkSize)
        size.clearTile(t);
    if (m & kMarkOrientation)
        orientation.clearTile(t);
    if (m & kMarkShape)
        shape.clearTile(t);
    if (m & kMarkMotion)
        motion.zeroTile(t);
    if (m & kMarkErase)
        erase.zeroTile(t);
    if (m & kMarkDirect) {
        direct_->colour.zeroTile(t);
        direct_->size.zeroTile(t);
        direct_->orientation.zeroTile(t);
        direct_->shape.zeroTile(t);
    }
}

void BufferStack::finishStep() {
    const int* list = dirty_.tiles.data();
    const int tiles = int(dirty_.tiles.size());
    if (tiles <= 256) { // a few dabs: no parallel region to start
        for (int k = 0; k < tiles; ++k)
            finishTile(list[k]);
    } else {
#pragma omp parallel for schedule(static)
        for (int k = 0; k < tiles; ++k)
            finishTile(list[k]);
    }
    dirty_.clear();
}

void BufferStack::toInterleaved(std::vector<float>& out) const {
    const size_t n = geometry_.cellCount();
    out.resize(n * kChannelCount);
    auto c = colour.cells();
    auto s = size.cells();
    auto o = orientation.cells();
    auto h = shape.cells();
    for (size_t i = 0; i < n; ++i) {
        float* p = &out[i * kChannelCount];
        p[0] = c[i].x;
        p[1] = c[i].y;
        p[2] = c[i].z;
        p[3] = s[i];
        p[4] = o[i].x;
        p[5] = o[i].y;
        p[6] = h[i];
    }
}

void BufferStack::fromInterleaved(std::span<const float> in) {
    const size_t n = geometry_.cellCount();
    auto c = colour.cells();
    auto s = size.cells();
    auto o = orientation.cells();
    auto h = shape.cells();
    for (size_t i = 0; i < n && (i + 1) * kChannelCount <= in.size(); ++i) {
        const float* p = &in[i * kChannelCount];
        c[i] = {p[0], p[1], p[2]};
        s[i] = p[3];
        o[i] = {p[4], p[5]};
        h[i] = p[6];
    }
    markAllDirty();
}

uint64_t BufferStack::contentHash() const {
    StateHasher h;
    h.value(geometry_.width);
    h.value(geometry_.height);
    h.span(colour.cells());
    h.span(size.cells());
    h.span(orientation.cells());
    h.span(shape.cells());
    return h.digest();
}

} // namespace npr
