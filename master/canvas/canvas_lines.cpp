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

void Canvas::sortLinePoints(const Layer& layer) {
    LinePass& lp = linePass_;
    const auto lines = layer.lines.lines();
    const size_t tileCount = size_t(geometry_.tileCount());
    const size_t visits = lineVisits_.size(), slots = visits * kLineMaxPoints;
    const int threads = int(scratch_.size());
    lp.mask.assign(slots, 0);
    lp.erase.assign(slots, 0.0f);
    lp.code.resize(slots); // each slot's tile first, its place in tile order after
    lp.counts.assign(size_t(threads) * tileCount, 0);
    size_t total = 0;
    // A counting sort by tile, in parallel: each thread counts its run of lines, the runs'
    // places follow one another within each tile (so the order is the same for any number of
    // threads), and each thread places its own points.
#pragma omp parallel num_threads(threads) if (visits > 64)
    {
        const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
        const size_t k0 = visits * size_t(tid) / size_t(nt),
                     k1 = visits * size_t(tid + 1) / size_t(nt);
        uint32_t* count = &lp.counts[size_t(tid) * tileCount];
        for (size_t k = k0; k < k1; ++k) {
            const Line& line = lines[lineVisits_[k]];
            for (int j = 0; j < line.count; ++j) {
                const int t = geometry_.tileAt(line.points[size_t(j)].x, line.points[size_t(j)].y);
                lp.code[k * kLineMaxPoints + size_t(j)] = uint32_t(t);
                ++count[t];
            }
        }
#pragma omp barrier
#pragma omp single
        {
            lp.tiles.clear();
            lp.tileStart.resize(tileCount + 1);
            uint32_t running = 0;
            for (size_t t = 0; t < tileCount; ++t) {
                lp.tileStart[t] = running;
                for (int h = 0; h < nt; ++h) {
                    uint32_t& c = lp.counts[size_t(h) * tileCount + t];
                    const uint32_t n = c;
                    c = running; // now where thread h's points of tile t go
                    running += n;
                }
                if (running != lp.tileStart[t])
                    lp.tiles.push_back(int(t));
            }
            lp.tileStart[tileCount] = running;
            total = running;
            lp.order.resize(total);
            lp.probe.resize(total);
        }
        for (size_t k = k0; k < k1; ++k) {
            const Line& line = lines[lineVisits_[k]];
            for (int j = 0; j < line.count; ++j) {
                const size_t slot = k * kLineMaxPoints + size_t(j);
                const uint32_t pos = count[lp.code[slot]]++;
                lp.probe[pos] = probeOf(line, line.points[size_t(j)]);
                lp.order[pos] = uint32_t(slot);
            }
        }
    }
    (void)total;
    std::swap(lp.code, lp.order);
}

void Canvas::sampleLineTile(Layer& layer, int t, LineScratch& sc) {
    LinePass& lp = linePass_;
    const BufferStack& stack = *layer.stack;
    const LayerDefaults& defaults = layer.defaults;
    const uint32_t a = lp.tileStart[size_t(t)], n = lp.tileStart[size_t(t) + 1] - a;
    sc.size.resize(n), sc.angle.resize(n), sc.shape.resize(n), sc.rgba.resize(n);
    const SampledFields fields{sc.size.data(), sc.angle.data(), sc.shape.data(), sc.rgba.data()};
    if (!sc.block)
        sc.block = std::make_unique<TileSamplerScratch>();
    bool instant = (stack.marks(t) & kMarkInstant) != 0;
    if (instant) {
        sc.erase.resize(n), sc.motionX.resize(n), sc.motionY.resize(n);
        const InstantFields fieldsNow{sc.erase.data(), sc.motionX.data(), sc.motionY.data()};
        instant = sampleTile(stack, defaults, t, &lp.probe[a], n, fields, &fieldsNow, *sc.block);
    } else {
        sampleTile(stack, defaults, t, &lp.probe[a], n, fields, nullptr, *sc.block);
    }
    const auto lines = layer.lines.lines();
    const float maxX = float(geometry_.canvasWidth), maxY = float(geometry_.canvasHeight);
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t slot = lp.code[a + i];
        Line& line = lines[lineVisits_[slot / kLineMaxPoints]];
        LinePoint& p = line.points[slot % kLineMaxPoints];
        float size = sc.size[i], angle = sc.angle[i], shape = sc.shape[i];
        uint32_t rgba = sc.rgba[i];
        uint8_t mask = 0;
        if (instant && (sc.erase[i] != 0.0f || sc.motionX[i] != 0.0f || sc.motionY[i] != 0.0f)) {
            lp.erase[slot] = sc.erase[i];
            // Each point moves by the motion under it: a line dragged through an attractor
            // bends.
            const float nx = std::clamp(p.x + sc.motionX[i], 0.0f, maxX);
            const float ny = std::clamp(p.y + sc.motionY[i], 0.0f, maxY);
            if (nx != p.x || ny != p.y) {
                p.x = nx, p.y = ny, mask = kFieldPosition;
                const Primitive probe = probeOf(line, p);
                sampleBatch(stack, defaults, &probe, 1, {&size, &angle, &shape, &rgba});
            }
        }
        mask |= changedFields(p, size, angle, shape, rgba);
        if (!mask)
            continue;
        p.size = size, p.angle = angle, p.shape = shape, p.rgba = rgba;
        lp.mask[slot] = mask;
    }
}

void Canvas::settleLine(Layer& layer, size_t visit, LineScratch& sc) {
    const LinePass& lp = linePass_;
    const size_t index = lineVisits_[visit];
    Line& line = layer.lines.lines()[index];
    const float* erase = &lp.erase[visit * kLineMaxPoints];
    const uint8_t* masks = &lp.mask[visit * kLineMaxPoints];
    sc.visited += line.count;
    const float highest = *std::max_element(erase, erase + line.count);
    if (highest > 0.0f && hashUnit(config_.seed, frame_, line.id) < highest) {
        line.flags &= uint8_t(~kPrimitiveAlive);
        if (!(line.flags & kPrimitiveNew))
            sc.removed.push_back(line.id);
        return;
    }
    if (line.flags & kPrimitiveNew)
        return; // reported whole
    LinePending& pending = layer.lines.pending(index);
    for (int j = 0; j < line.count; ++j) {
        if (!masks[j])
            continue;
        pending.points |= uint64_t(1) << j;
        pending.masks[size_t(j)] |= masks[j];
    }
}

void Canvas::stepLines(Layer& layer, ChangeSet& out) {
    LineStore& store = layer.lines;
    const BufferStack& stack = *layer.stack;
    lineVisits_.clear();
    const auto lines = store.lines();
    // Nothing dirty: no point to look at (an idle canvas costs no scan of its lines).
    for (size_t i = 0; i < lines.size() && out.dirtyTiles > 0; ++i) {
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
        sortLinePoints(layer);
        const int tiles = int(linePass_.tiles.size()), visits = int(lineVisits_.size());
        const int threads = int(lineScratch_.size());
        const bool parallel = linePass_.code.size() > 2048;
#pragma omp parallel num_threads(threads) if (parallel)
        {
            const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
            LineScratch& sc = lineScratch_[size_t(tid)];
            // Each thread takes a run of tiles holding its share of the points.
            const auto share = [&](int part) {
                const uint64_t target =
                    uint64_t(linePass_.code.size()) * uint64_t(part) / uint64_t(nt);
                int k = 0;
                while (k < tiles &&
                       linePass_.tileStart[size_t(linePass_.tiles[size_t(k)])] < target)
                    ++k;
                return k;
            };
            for (int k = share(tid), end = share(tid + 1); k < end; ++k)
                sampleLineTile(layer, linePass_.tiles[size_t(k)], sc);
#pragma omp barrier
            // In thread order, which is id order: the removals come out sorted.
            for (int k = int(int64_t(visits) * tid / nt); k < int(int64_t(visits) * (tid + 1) / nt);
                 ++k)
                settleLine(layer, size_t(k), sc);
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
