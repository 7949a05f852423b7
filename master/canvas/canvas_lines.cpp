// Canvas lines: starting and extending lines, and their share of the step.
#include "canvas/canvas.h"

#include "canvas/primitive_sampler.h"
#include "core/hash.h"

#include <omp.h>

#include <algorithm>

namespace npr {

namespace {

/// A point as a record the batch sampler reads: its place, the line's id (the jitter of a
/// line is the same along it) and its angle (kept where the orientation buffer is empty).
Primitive probeOf(const Line& line, const LinePoint& p) {
    Primitive r;
    r.x = p.x;
    r.y = p.y;
    r.angle = p.angle;
    r.id = line.id;
    return r;
}

uint8_t changedPointFields(const LinePoint& p, float size, float angle, float shape,
                           uint32_t rgba) {
    uint8_t mask = 0;
    if (rgba != p.rgba)
        mask |= kFieldColour;
    if (size != p.size)
        mask |= kFieldSize;
    if (angle != p.angle)
        mask |= kFieldAngle;
    if (shape != p.shape)
        mask |= kFieldShape;
    return mask;
}

} // namespace

void Canvas::samplePoint(const Layer& layer, const Line& line, LinePoint& point) {
    Primitive probe = probeOf(line, point);
    samplePrimitive(*layer.stack, layer.defaults, probe);
    point.size = probe.size;
    point.angle = probe.angle;
    point.shape = probe.shape;
    point.rgba = probe.rgba;
}

uint32_t Canvas::beginLine(uint16_t texture, glm::vec2 at) {
    Layer& layer = activeLayer();
    Line line;
    line.id = nextPrimitiveId_++;
    line.texture = texture;
    line.count = 1;
    LinePoint& p = line.points[0];
    p.x = std::clamp(at.x, 0.0f, float(geometry_.canvasWidth));
    p.y = std::clamp(at.y, 0.0f, float(geometry_.canvasHeight));
    samplePoint(layer, line, p);
    layer.lines.add(line);
    return line.id;
}

uint32_t Canvas::extendLine(uint32_t id, uint16_t texture, glm::vec2 at) {
    Layer& layer = activeLayer();
    Line* line = layer.lines.find(id);
    if (!line)
        return extendLine(beginLine(texture, at), texture, at);
    if (line->count >= kLineMaxPoints) {
        const LinePoint last = line->points[size_t(line->count - 1)];
        return extendLine(beginLine(line->texture, {last.x, last.y}), line->texture, at);
    }
    layer.lines.beforeWrite();
    const size_t index = layer.lines.indexOf(line);
    const int i = line->count;
    LinePoint& p = line->points[size_t(i)];
    p.x = std::clamp(at.x, 0.0f, float(geometry_.canvasWidth));
    p.y = std::clamp(at.y, 0.0f, float(geometry_.canvasHeight));
    samplePoint(layer, *line, p);
    if (!(line->flags & kPrimitiveNew))
        layer.lines.touch(index, i, kFieldAll);
    ++line->count;
    return id;
}

void Canvas::revisitLine(const BufferStack& stack, const LayerDefaults& defaults, Layer& layer,
                         size_t index, LineScratch& sc) {
    Line& line = layer.lines.lines()[index];
    const uint32_t n = line.count;
    sc.visited += n;
    sc.probe.resize(n);
    sc.size.resize(n), sc.angle.resize(n), sc.shape.resize(n), sc.rgba.resize(n);
    bool instant = false;
    for (uint32_t j = 0; j < n; ++j) {
        const LinePoint& p = line.points[j];
        sc.probe[j] = probeOf(line, p);
        const int t = geometry_.tileAt(p.x, p.y);
        instant = instant || stack.erase.tileDirty(t) || stack.motion.tileDirty(t);
    }
    const SampledFields fields{sc.size.data(), sc.angle.data(), sc.shape.data(), sc.rgba.data()};
    uint64_t moved = 0;
    if (!instant) {
        sampleBatch(stack, defaults, sc.probe.data(), n, fields);
    } else {
        sc.erase.resize(n), sc.motionX.resize(n), sc.motionY.resize(n);
        sampleBatch(stack, defaults, sc.probe.data(), n, fields,
                    {sc.erase.data(), sc.motionX.data(), sc.motionY.data()});
        const float erase = *std::max_element(sc.erase.begin(), sc.erase.end());
        if (erase > 0.0f && hashUnit(config_.seed, frame_, line.id) < erase) {
            line.flags &= uint8_t(~kPrimitiveAlive);
            if (!(line.flags & kPrimitiveNew))
                sc.removed.push_back(line.id);
            return;
        }
        // Each point moves by the motion under it: a line dragged through an attractor bends.
        const float maxX = float(geometry_.canvasWidth), maxY = float(geometry_.canvasHeight);
        for (uint32_t j = 0; j < n; ++j) {
            Primitive& q = sc.probe[j];
            const float nx = std::clamp(q.x + sc.motionX[j], 0.0f, maxX);
            const float ny = std::clamp(q.y + sc.motionY[j], 0.0f, maxY);
            if (nx != q.x || ny != q.y)
                q.x = nx, q.y = ny, moved |= uint64_t(1) << j;
        }
        if (moved)
            sampleBatch(stack, defaults, sc.probe.data(), n, fields);
    }
    LinePending& pending = layer.lines.pending(index);
    const bool fresh = line.flags & kPrimitiveNew;
    for (uint32_t j = 0; j < n; ++j) {
        LinePoint& p = line.points[j];
        uint8_t mask = changedPointFields(p, sc.size[j], sc.angle[j], sc.shape[j], sc.rgba[j]);
        if (moved >> j & 1)
            mask |= kFieldPosition, p.x = sc.probe[j].x, p.y = sc.probe[j].y;
        if (!mask)
            continue;
        p.size = sc.size[j], p.angle = sc.angle[j], p.shape = sc.shape[j], p.rgba = sc.rgba[j];
        if (fresh)
            continue; // reported whole
        if (!pending.points)
            pending.countBefore = line.count;
        pending.points |= uint64_t(1) << j;
        pending.masks[j] |= mask;
    }
}

void Canvas::stepLines(Layer& layer, ChangeSet& out) {
    LineStore& store = layer.lines;
    const BufferStack& stack = *layer.stack;
    lineVisits_.clear();
    const auto lines = store.lines();
    for (size_t i = 0; i < lines.size(); ++i) {
        const Line& line = lines[i];
        for (int j = 0; j < line.count; ++j)
            if (stack.tileDirty(
                    geometry_.tileAt(line.points[size_t(j)].x, line.points[size_t(j)].y))) {
                lineVisits_.push_back(uint32_t(i));
                break;
            }
    }
    if (!lineVisits_.empty()) {
        if (undo_ && undo_->open())
            store.beforeWrite();
        if (lineScratch_.size() < scratch_.size())
            lineScratch_.resize(scratch_.size());
        for (LineScratch& sc : lineScratch_)
            sc.removed.clear(), sc.visited = 0;
        const LayerDefaults defaults = layer.defaults;
        const int visits = int(lineVisits_.size()), threads = int(lineScratch_.size());
#pragma omp parallel num_threads(threads) if (visits > 32)
        {
            const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
            LineScratch& sc = lineScratch_[size_t(tid)];
            const int begin = int(int64_t(visits) * tid / nt),
                      end = int(int64_t(visits) * (tid + 1) / nt);
            for (int k = begin; k < end; ++k)
                revisitLine(stack, defaults, layer, lineVisits_[size_t(k)], sc);
        }
        for (uint32_t i : lineVisits_)
            if (store.pending(i).points)
                store.markDirty(i);
        for (const LineScratch& sc : lineScratch_) {
            out.removedLines.insert(out.removedLines.end(), sc.removed.begin(), sc.removed.end());
            out.visited += sc.visited;
        }
        store.compact();
    }
    const size_t before = out.createdLines.size();
    store.takeChanges(layer.id, out.createdLines, out.updatedLines);
    out.createdLineLayer.resize(before, 0);
    out.createdLineLayer.resize(out.createdLines.size(), layer.id);
}

} // namespace npr
