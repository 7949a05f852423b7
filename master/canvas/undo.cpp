// The undo history: open and close paint records, keep within the levels and the memory.
#include "canvas/undo.h"

#include "canvas/buffer_stack.h"

#include <filesystem>

namespace npr {

UndoRecord::~UndoRecord() {
    if (kept && !kept->spillFile.empty()) {
        std::error_code ec;
        std::filesystem::remove(kept->spillFile, ec);
    }
}

const char* UndoRecord::name() const {
    switch (kind) {
    case Kind::Paint:
        return "painting";
    case Kind::AddLayer:
        return "adding a layer";
    case Kind::RemoveLayer:
        return "removing a layer";
    case Kind::MoveLayer:
        return "moving a layer";
    case Kind::ActivateLayer:
        return "activating a layer";
    case Kind::LayerVisibility:
        return "showing or hiding a layer";
    }
    return "?";
}

namespace {

template <class T> void take(TileLog<T>& log, Buffer<T>& buffer, TileImages<T>& out) {
    out.tiles = std::move(log.tiles);
    out.before = std::move(log.before);
    out.after.resize(out.before.size());
    constexpr size_t n = size_t(kTileCells * kTileCells);
    for (size_t i = 0; i < out.tiles.size(); ++i)
        buffer.copyTile(out.tiles[i], out.after.data() + i * n);
    log = TileLog<T>{};
    buffer.setTileLog(nullptr);
}

} // namespace

void UndoHistory::begin(Layer& layer) {
    openLayer_ = &layer;
    BufferStack& s = *layer.stack;
    s.colour.setTileLog(&colourLog_);
    s.size.setTileLog(&sizeLog_);
    s.orientation.setTileLog(&orientationLog_);
    s.shape.setTileLog(&shapeLog_);
    layer.primitives.setTileLog(&primitiveLog_);
    layer.lines.setLog(&lineLog_);
}

void UndoHistory::end() {
    if (!openLayer_)
        return;
    Layer& layer = *openLayer_;
    openLayer_ = nullptr;
    auto r = std::make_unique<UndoRecord>();
    r->layer = layer.id;
    BufferStack& s = *layer.stack;
    // Tiles the step has not revisited yet (a layer operation closed the record between a
    // dab and the step): their records as they are, and a note to revisit them on redo.
    for (int t = 0; t < s.geometry().tileCount(); ++t)
        if (s.colour.tileDirty(t) || s.size.tileDirty(t) || s.orientation.tileDirty(t) ||
            s.shape.tileDirty(t)) {
            r->pendingTiles.push_back(t);
            layer.primitives.beforeWrite(t);
        }
    take(colourLog_, s.colour, r->colour);
    take(sizeLog_, s.size, r->size);
    take(orientationLog_, s.orientation, r->orientation);
    take(shapeLog_, s.shape, r->shape);
    r->primitiveTiles = std::move(primitiveLog_.tiles);
    r->primitivesBefore = std::move(primitiveLog_.before);
    for (int t : r->primitiveTiles) {
        const auto records = layer.primitives.tile(t);
        r->primitivesAfter.emplace_back(records.begin(), records.end());
    }
    primitiveLog_ = PrimitiveTileLog{};
    layer.primitives.setTileLog(nullptr);
    if (lineLog_.saved) {
        r->lines = true;
        r->linesBefore = std::move(lineLog_.before);
        r->linesAfter.assign(layer.lines.lines().begin(), layer.lines.lines().end());
    }
    lineLog_ = LineLog{};
    layer.lines.setLog(nullptr);
    if (r->colour.tiles.empty() && r->size.tiles.empty() && r->orientation.tiles.empty() &&
        r->shape.tiles.empty() && r->primitiveTiles.empty() && !r->lines)
        return; // a touch that changed nothing
    size_t bytes = r->colour.bytes() + r->size.bytes() + r->orientation.bytes() + r->shape.bytes();
    for (size_t i = 0; i < r->primitiveTiles.size(); ++i)
        bytes +=
            (r->primitivesBefore[i].size() + r->primitivesAfter[i].size()) * sizeof(Primitive) +
            2 * sizeof(std::vector<Primitive>);
    bytes += (r->linesBefore.size() + r->linesAfter.size()) * sizeof(Line);
    r->bytes = bytes + sizeof(UndoRecord);
    push(std::move(r));
}

void UndoHistory::push(std::unique_ptr<UndoRecord> record) {
    while (records_.size() > cursor_) {
        bytes_ -= records_.back()->bytes;
        records_.pop_back();
    }
    if (!record->bytes)
        record->bytes = sizeof(UndoRecord);
    bytes_ += record->bytes;
    records_.push_back(std::move(record));
    ++cursor_;
    trim();
}

void UndoHistory::trim() {
    while (records_.size() > 1 &&
           (records_.size() > size_t(options_.levels) || bytes_ > options_.memoryBytes)) {
        bytes_ -= records_.front()->bytes;
        records_.erase(records_.begin());
        --cursor_;
        ++dropped_;
    }
}

} // namespace npr
