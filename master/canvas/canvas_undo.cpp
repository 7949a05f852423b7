// Canvas undo and redo: gesture groups, layer operations kept aside, tiles swapped back.
#include "canvas/canvas.h"

#include <algorithm>
#include <cstring>

namespace npr {

namespace {
/// Sets a flag for the life of a scope.
struct Flag {
    bool& flag;
    bool old;
    explicit Flag(bool& f) : flag(f), old(f) { flag = true; }
    ~Flag() { flag = old; }
};

template <class T> void writeTiles(Buffer<T>& buffer, const TileImages<T>& images, bool before) {
    constexpr size_t n = size_t(kTileCells * kTileCells);
    const std::vector<T>& cells = before ? images.before : images.after;
    for (size_t i = 0; i < images.tiles.size(); ++i)
        buffer.writeTile(images.tiles[i], cells.data() + i * n);
}
} // namespace

void Canvas::enableUndo(const UndoOptions& options) {
    undo_ = std::make_unique<UndoHistory>(options);
    if (gestures_ > 0 && active_)
        undo_->begin(*active_);
}

void Canvas::gestureBegan() {
    if (++gestures_ == 1)
        closeAfterStep_ = false;
    if (undo_ && !undo_->open() && active_ && !replaying_)
        undo_->begin(*active_);
}

void Canvas::gestureEnded() {
    if (gestures_ > 0 && --gestures_ == 0)
        closeAfterStep_ = true; // after the step that shows the last dabs
}

void Canvas::closePaint() {
    if (undo_ && undo_->open())
        undo_->end();
}

void Canvas::recordLayerOp(std::unique_ptr<UndoRecord> record) {
    undo_->push(std::move(record));
    if (gestures_ > 0 && active_)
        undo_->begin(*active_); // hands still down paint on, in a record of their own
}

std::unique_ptr<Layer> Canvas::detachLayer(uint32_t id) {
    Flag quiet(replaying_);
    const int index = layerIndex(id);
    if (index < 0)
        return nullptr;
    Layer& layer = *layers_[size_t(index)];
    if (active_ == &layer) {
        if (layers_.size() == 1)
            return nullptr;
        activateLayer(layers_[size_t(index > 0 ? index - 1 : index + 1)]->id);
    }
    forgetPendingOf(id);
    auto out = std::move(layers_[size_t(index)]);
    layers_.erase(layers_.begin() + index);
    changes_.layersChanged = true;
    return out;
}

void Canvas::attachLayer(std::unique_ptr<Layer> layer, int index) {
    if (!layer)
        return;
    index = std::clamp(index, 0, int(layers_.size()));
    Layer* raw = layer.get();
    layers_.insert(layers_.begin() + index, std::move(layer));
    if (!active_) {
        Flag quiet(replaying_);
        restore(*raw);
        active_ = raw;
        parameters_.activeLayer = raw->id;
    }
    // Its primitives go to the wall again (they left with the layer).
    const std::vector<Primitive> records = raw->primitives.liveRecords();
    for (const Primitive& p : records) {
        changes_.created.push_back(p);
        changes_.createdLayer.push_back(raw->id);
    }
    for (Line& line : raw->lines.lines()) {
        line.flags = kPrimitiveAlive;
        changes_.createdLines.push_back(line);
        changes_.createdLineLayer.push_back(raw->id);
    }
    changes_.layersChanged = true;
}

bool Canvas::undo() {
    return travel(true);
}
bool Canvas::redo() {
    return travel(false);
}

bool Canvas::travel(bool back) {
    if (!undo_)
        return false;
    closePaint();
    UndoRecord* r = back ? undo_->toUndo() : undo_->toRedo();
    if (!r)
        return false;
    {
        Flag quiet(replaying_);
        apply(*r, back);
    }
    if (back)
        undo_->undone();
    else
        undo_->redone();
    if (gestures_ > 0 && active_)
        undo_->begin(*active_);
    return true;
}

void Canvas::apply(UndoRecord& r, bool undoing) {
    using K = UndoRecord::Kind;
    switch (r.kind) {
    case K::Paint: {
        Layer* layer = findLayer(r.layer);
        if (!layer)
            return;
        if (layer != active_)
            activateLayer(layer->id);
        swapPaint(*layer, r, undoing);
        return;
    }
    case K::AddLayer:
        if (undoing) {
            r.kept = detachLayer(r.layer);
            if (r.flag && findLayer(r.other))
                activateLayer(r.other);
        } else {
            attachLayer(std::move(r.kept), r.to);
            if (r.flag && findLayer(r.layer))
                activateLayer(r.layer);
        }
        return;
    case K::RemoveLayer:
        if (undoing) {
            attachLayer(std::move(r.kept), r.from);
            if (r.flag && findLayer(r.layer))
                activateLayer(r.layer);
        } else {
            r.kept = detachLayer(r.layer);
        }
        return;
    case K::MoveLayer:
        if (findLayer(r.layer))
            moveLayer(r.layer, undoing ? r.from : r.to);
        return;
    case K::ActivateLayer: {
        const uint32_t id = undoing ? r.other : r.layer;
        if (findLayer(id))
            activateLayer(id);
        return;
    }
    case K::LayerVisibility:
        if (findLayer(r.layer))
            setLayerVisible(r.layer, undoing ? r.flag : !r.flag);
        return;
    }
}

void Canvas::swapLines(Layer& layer, const std::vector<Line>& target) {
    // Compared by id with what the lines are now: what the wall must be told.
    // A line with changes not reported yet is sent whole whatever it becomes.
    const auto now = layer.lines.lines();
    size_t a = 0, b = 0;
    while (a < now.size() || b < target.size()) {
        if (b == target.size() || (a < now.size() && now[a].id < target[b].id)) {
            if (!(now[a].flags & kPrimitiveNew))
                changes_.removedLines.push_back(now[a].id);
            ++a;
            continue;
        }
        Line line = target[b];
        line.flags = kPrimitiveAlive;
        if (a == now.size() || target[b].id < now[a].id || (now[a].flags & kPrimitiveNew)) {
            changes_.createdLines.push_back(line);
            changes_.createdLineLayer.push_back(layer.id);
        } else if (!(now[a] == line) || layer.lines.pending(a).points) {
            LineUpdate u;
            u.layer = layer.id;
            u.points = line.count >= 64 ? ~uint64_t(0) : (uint64_t(1) << line.count) - 1;
            u.masks.fill(kFieldAll);
            u.state = line;
            changes_.updatedLines.push_back(u);
        }
        if (a < now.size() && now[a].id == target[b].id)
            ++a;
        ++b;
    }
    layer.lines.replace(target);
}

void Canvas::swapPaint(Layer& layer, UndoRecord& r, bool toBefore) {
    BufferStack& s = *layer.stack;
    writeTiles(s.colour, r.colour, toBefore);
    writeTiles(s.size, r.size, toBefore);
    writeTiles(s.orientation, r.orientation, toBefore);
    writeTiles(s.shape, r.shape, toBefore);
    // The records of those tiles as they are and as they become, compared by id: what the
    // wall must be told (removed, created again, changed).
    PrimitiveStore& store = layer.primitives;
    std::vector<Primitive> now, then;
    for (size_t i = 0; i < r.primitiveTiles.size(); ++i) {
        const auto current = store.tile(r.primitiveTiles[i]);
        now.insert(now.end(), current.begin(), current.end());
        const auto& target = toBefore ? r.primitivesBefore[i] : r.primitivesAfter[i];
        then.insert(then.end(), target.begin(), target.end());
    }
    const auto byId = [](const Primitive& a, const Primitive& b) { return a.id < b.id; };
    std::sort(now.begin(), now.end(), byId);
    std::sort(then.begin(), then.end(), byId);
    size_t a = 0, b = 0;
    std::vector<Primitive> created;
    while (a < now.size() || b < then.size()) {
        if (b == then.size() || (a < now.size() && now[a].id < then[b].id)) {
            if (!(now[a].flags & kPrimitiveNew))
                changes_.removed.push_back(now[a].id); // never shown: nothing to take back
            ++a;
        } else if (a == now.size() || then[b].id < now[a].id) {
            Primitive p = then[b++];
            p.flags = kPrimitiveAlive;
            created.push_back(p);
        } else {
            Primitive p = then[b];
            p.flags = kPrimitiveAlive;
            Primitive q = now[a];
            q.flags = kPrimitiveAlive;
            if (std::memcmp(&p, &q, sizeof(Primitive)) != 0) {
                if (now[a].flags & kPrimitiveNew)
                    created.push_back(p);
                else
                    changes_.updated.push_back({kFieldAll, p});
            }
            ++a, ++b;
        }
    }
    for (size_t i = 0; i < r.primitiveTiles.size(); ++i)
        store.replaceTile(r.primitiveTiles[i],
                          toBefore ? r.primitivesBefore[i] : r.primitivesAfter[i]);
    // Kept sorted: the wall inserts records older than its newest where they belong.
    std::vector<Primitive> merged;
    std::vector<uint32_t> mergedLayer;
    size_t i = 0, k = 0;
    while (i < changes_.created.size() || k < created.size()) {
        if (k == created.size() ||
            (i < changes_.created.size() && changes_.created[i].id < created[k].id)) {
            merged.push_back(changes_.created[i]);
            mergedLayer.push_back(changes_.createdLayer[i]);
            ++i;
        } else {
            merged.push_back(created[k++]);
            mergedLayer.push_back(layer.id);
        }
    }
    changes_.created = std::move(merged);
    changes_.createdLayer = std::move(mergedLayer);
    if (r.lines)
        swapLines(layer, toBefore ? r.linesBefore : r.linesAfter);
    // Tiles the step had not revisited when the record closed: revisited now (after undo the
    // records already agree with the buffers, so nothing changes; after redo they catch up).
    // Marked in every persistent buffer: a tile marked in some samples only their fields
    // (dirtyFields), and the record does not say which buffers the pending dabs wrote.
    for (int t : r.pendingTiles) {
        s.colour.markTileDirty(t);
        s.size.markTileDirty(t);
        s.orientation.markTileDirty(t);
        s.shape.markTileDirty(t);
    }
}

} // namespace npr
