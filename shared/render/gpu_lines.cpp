// GpuLines: slots of line vertices mirrored into one GL buffer.
#include "render/gpu_lines.h"

#include <epoxy/gl.h>

#include <algorithm>

namespace npr {

void lineVertices(const Line& line, LineVertex* out) {
    float half[kLineMaxPoints], arc[kLineMaxPoints];
    const int n = std::clamp(int(line.count), 0, kLineMaxPoints);
    if (n > 0)
        lineHalfWidths(line, half, arc);
    for (int i = 0; i < kLineMaxPoints; ++i) {
        LineVertex& v = out[i];
        v = LineVertex{};
        v.index = uint32_t(i);
        v.count = uint32_t(n);
        v.texture = line.texture;
        if (i >= n)
            continue;
        const LinePoint& p = line.points[size_t(i)];
        v.x = p.x, v.y = p.y, v.halfWidth = half[i], v.u = arc[i], v.rgba = p.rgba;
    }
}

GpuLines::GpuLines() {
    glCreateBuffers(1, &buffer_);
}

GpuLines::~GpuLines() {
    glDeleteBuffers(1, &buffer_);
}

void GpuLines::reset(std::span<const Line> sortedById) {
    lines_.assign(sortedById.begin(), sortedById.end());
    changed_.clear();
    removed_ = 0;
    full_ = true;
}

Line* GpuLines::find(uint32_t id) {
    auto it = std::lower_bound(lines_.begin(), lines_.end(), id,
                               [](const Line& l, uint32_t v) { return l.id < v; });
    return it != lines_.end() && it->id == id ? &*it : nullptr;
}

void GpuLines::touch(size_t slot) {
    if (!full_)
        changed_.push_back(uint32_t(slot));
}

void GpuLines::create(const Line& line) {
    if (lines_.empty() || lines_.back().id < line.id) {
        lines_.push_back(line);
        touch(lines_.size() - 1);
        return;
    }
    if (Line* old = find(line.id)) { // its removed slot, not compacted yet: revived in place
        if (old->count == 0 && removed_)
            --removed_;
        *old = line;
        touch(size_t(old - lines_.data()));
        return;
    }
    lines_.insert(std::lower_bound(lines_.begin(), lines_.end(), line.id,
                                   [](const Line& l, uint32_t v) { return l.id < v; }),
                  line);
    full_ = true;
}

void GpuLines::update(const Line& line) {
    Line* old = find(line.id);
    if (!old || old->count == 0)
        return create(line);
    *old = line;
    touch(size_t(old - lines_.data()));
}

void GpuLines::remove(uint32_t id) {
    Line* old = find(id);
    if (!old || old->count == 0)
        return;
    old->count = 0;
    ++removed_;
    touch(size_t(old - lines_.data()));
}

void GpuLines::flush() {
    uploaded_ = 0;
    if (removed_ * 4 > lines_.size() && removed_ > 0) {
        std::erase_if(lines_, [](const Line& l) { return l.count == 0; });
        removed_ = 0;
        full_ = true;
    }
    constexpr size_t slotBytes = sizeof(LineVertex) * kLineMaxPoints;
    if (lines_.size() > capacity_)
        full_ = true;
    if (full_) {
        if (lines_.size() > capacity_ || capacity_ == 0) {
            capacity_ = std::max<size_t>(16, lines_.size() + lines_.size() / 2);
            glNamedBufferData(buffer_, GLsizeiptr(capacity_ * slotBytes), nullptr, GL_DYNAMIC_DRAW);
        }
        staging_.resize(lines_.size() * kLineMaxPoints);
        for (size_t i = 0; i < lines_.size(); ++i)
            lineVertices(lines_[i], &staging_[i * kLineMaxPoints]);
        if (!lines_.empty())
            glNamedBufferSubData(buffer_, 0, GLsizeiptr(lines_.size() * slotBytes),
                                 staging_.data());
        uploaded_ = lines_.size() * slotBytes;
        uploadedSlots_ = lines_.size();
        full_ = false;
        changed_.clear();
        return;
    }
    std::sort(changed_.begin(), changed_.end());
    changed_.erase(std::unique(changed_.begin(), changed_.end()), changed_.end());
    staging_.resize(kLineMaxPoints);
    for (uint32_t slot : changed_) {
        lineVertices(lines_[slot], staging_.data());
        glNamedBufferSubData(buffer_, GLintptr(slot * slotBytes), GLsizeiptr(slotBytes),
                             staging_.data());
        uploaded_ += slotBytes;
    }
    uploadedSlots_ = lines_.size();
    changed_.clear();
}

} // namespace npr
