// Undo and redo: tool applications and layer operations, by copy-on-write of buffer tiles.
//
// A paint record covers one gesture group: from the first contact that touches the canvas
// while none is down to the step after the last one lifts (several hands at once make one
// record). While it is open, every tile of the active layer's persistent buffers is copied the
// first time a dab writes it, and every tile of its primitive store the first time the step
// (or a creation, a removal, a move) changes it. At close the same tiles are copied as they
// are after, so undo writes the "before" copies back and redo the "after" ones; untouched
// tiles cost nothing. A layer operation is a record of its own that knows its inverse; a
// removed layer is kept aside (spilled) until its record falls off the history.
#pragma once

#include "canvas/buffer.h"
#include "canvas/layer.h"
#include "canvas/primitive_store.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace npr {

struct UndoOptions {
    int levels = 64;                        ///< records kept (at least 50 is the promise)
    size_t memoryBytes = size_t(512) << 20; ///< the oldest go first beyond this
};

template <class T> struct TileImages {
    std::vector<int> tiles;
    std::vector<T> before, after; ///< kTileCells^2 cells per tile
    size_t bytes() const {
        return tiles.size() * sizeof(int) + (before.size() + after.size()) * sizeof(T);
    }
};

struct UndoRecord {
    enum class Kind : uint8_t {
        Paint,
        AddLayer,
        RemoveLayer,
        MoveLayer,
        ActivateLayer,
        LayerVisibility
    };
    Kind kind = Kind::Paint;
    uint32_t layer = 0;
    // Paint.
    TileImages<glm::vec3> colour;
    TileImages<float> size, shape;
    TileImages<glm::vec2> orientation;
    std::vector<int> primitiveTiles;
    std::vector<std::vector<Primitive>> primitivesBefore, primitivesAfter;
    std::vector<int> pendingTiles; ///< dirty when the record closed (the step had not seen them)
    bool lines = false;            ///< the layer's lines changed: all of them before and after
    std::vector<Line> linesBefore, linesAfter;
    // Layer operations.
    std::unique_ptr<Layer>
        kept; ///< the layer while it is out of the canvas (removed, or its addition undone)
    int from = 0, to = 0; ///< indices (add, remove, move)
    uint32_t other = 0;   ///< ActivateLayer: the layer active before
    bool flag = false;    ///< RemoveLayer: it was active; LayerVisibility: visible before
    size_t bytes = 0;

    UndoRecord() = default;
    UndoRecord(const UndoRecord&) = delete;
    UndoRecord& operator=(const UndoRecord&) = delete;
    ~UndoRecord(); ///< deletes a kept layer's spill file
    const char* name() const;
};

/// The history: records before the cursor can be undone, those after it redone.
class UndoHistory {
  public:
    explicit UndoHistory(UndoOptions options) : options_(options) {}

    const UndoOptions& options() const { return options_; }
    bool open() const { return openLayer_ != nullptr; }
    /// Starts a paint record on `layer` (its stack must be in memory).
    void begin(Layer& layer);
    /// Closes the paint record (nothing is kept if nothing was written).
    void end();
    /// A finished record; the ones that could have been redone are dropped.
    void push(std::unique_ptr<UndoRecord> record);

    UndoRecord* toUndo() { return cursor_ ? records_[cursor_ - 1].get() : nullptr; }
    UndoRecord* toRedo() { return cursor_ < records_.size() ? records_[cursor_].get() : nullptr; }
    void undone() { --cursor_, ++moves_; }
    void redone() { ++cursor_, ++moves_; }
    /// Undos and redos so far (the journal checkpoints after each: its replay never needs a
    /// record from before its checkpoint).
    uint64_t moves() const { return moves_; }

    size_t undoable() const { return cursor_; }
    size_t redoable() const { return records_.size() - cursor_; }
    size_t bytes() const { return bytes_; }
    /// Records dropped to stay within the levels and the memory.
    uint64_t dropped() const { return dropped_; }

  private:
    void trim();

    UndoOptions options_;
    std::vector<std::unique_ptr<UndoRecord>> records_;
    size_t cursor_ = 0, bytes_ = 0;
    uint64_t dropped_ = 0, moves_ = 0;
    Layer* openLayer_ = nullptr;
    TileLog<glm::vec3> colourLog_;
    TileLog<float> sizeLog_, shapeLog_;
    TileLog<glm::vec2> orientationLog_;
    PrimitiveTileLog primitiveLog_;
    LineLog lineLog_;
};

} // namespace npr
