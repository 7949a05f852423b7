// Canvas: layers of primitives over interaction buffers, and the deterministic step.
#pragma once

#include "canvas/batch_sampler.h"
#include "canvas/change_set.h"
#include "canvas/layer.h"
#include "canvas/parameter_buffer.h"
#include "canvas/stencil.h"
#include "canvas/texture_library.h"
#include "canvas/thread_split.h"
#include "canvas/undo.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace npr {

struct CanvasConfig {
    int width = 2800, height = 2100; ///< canvas pixels
    float bufferScale = 0.5f;        ///< buffer cells per canvas pixel: 1, 0.5 or 0.25
    uint64_t seed = 1;               ///< eraser dice and create placement
    float lineSpacing = 12.0f;       ///< canvas pixels between a line's control points (2..256)
    /// Where inactive layers' buffer stacks are spilled; empty: a fresh folder under the
    /// system's temporary directory, removed with the canvas.
    std::filesystem::path spillDir;
};

/// Empty if the config can make a canvas, else what is wrong with it (size, scale, memory).
std::string validateCanvasConfig(const CanvasConfig& config);

/// A request the canvas cannot carry out (unknown layer, removing the last layer, ...).
class CanvasError : public std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Canvas {
  public:
    explicit Canvas(const CanvasConfig& config);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    const CanvasConfig& config() const { return config_; }
    const BufferGeometry& geometry() const { return geometry_; }
    uint64_t frame() const { return frame_; }
    uint64_t seed() const { return config_.seed; }

    // Layers. The first layer added becomes active. Only the active layer's buffer stack is
    // in memory; activating another spills it to OpenEXR and reads the other one back.
    /// `activate`: it becomes the layer painted into (one undo record for both).
    uint32_t addLayer(std::string name, const LayerDefaults& defaults = {}, bool activate = false);
    void removeLayer(uint32_t id);
    void moveLayer(uint32_t id, int index); ///< 0 is the bottom
    void activateLayer(uint32_t id);
    void setLayerVisible(uint32_t id, bool visible);
    /// A layer by id, or nullptr.
    Layer* findLayer(uint32_t id);
    const Layer* findLayer(uint32_t id) const;
    /// A layer by name, or nullptr.
    Layer* findLayer(const std::string& name);
    int layerIndex(uint32_t id) const;
    const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }
    bool hasActiveLayer() const { return active_ != nullptr; }
    Layer& activeLayer();
    const Layer& activeLayer() const;
    BufferStack& activeStack() { return *activeLayer().stack; }

    ParameterBuffer& parameters() { return parameters_; }
    const ParameterBuffer& parameters() const { return parameters_; }
    void markParametersChanged() { changes_.parametersChanged = true; }

    /// Adds a primitive of the given kind to the active layer at (x, y), reading its
    /// properties from the buffers there at once. Returns its id.
    uint32_t createPrimitive(PrimitiveKind kind, uint16_t texture, float x, float y);

    // Lines (primitives/line.h) in the active layer.
    /// Starts a line of one point at `at` (clamped to the canvas), its fields read from the
    /// buffers there at once. Returns its id (from the primitives' counter: z order).
    uint32_t beginLine(uint16_t texture, glm::vec2 at);
    /// Appends a point at `at` to line `id`; when that line is full (kLineMaxPoints) or gone,
    /// a new line joined to it (starting at its last point) takes the point instead. Returns
    /// the id of the line that now ends at `at`.
    uint32_t extendLine(uint32_t id, uint16_t texture, glm::vec2 at);

    StencilCache& stencils() { return stencils_; }

    /// The stroke and image textures primitives name by index (built-in ones first).
    TextureLibrary& textures() { return textures_; }
    const TextureLibrary& textures() const { return textures_; }

    /// Revisits the primitives of every dirty tile of the active layer (in parallel): erase
    /// dice, motion, then buffer sampling. Clears the instantaneous buffers and dirty flags,
    /// advances the frame and returns what changed.
    const ChangeSet& step();
    /// Forgets what the next step would report (a freshly loaded document has no changes).
    void discardPendingChanges() { changes_ = ChangeSet{}; }
    /// What the next step will report so far (creations, layer changes).
    const ChangeSet& pendingChanges() const { return changes_; }

    /// Hash of everything that defines the canvas: config, frame, parameters, every layer's
    /// metadata, primitives and buffer contents. Equal hashes mean equal canvases.
    uint64_t stateHash() const;
    /// The same without the frame number, the id counter and the users' tool settings: what the
    /// canvas holds and shows. Undoing back to the start gives the content hash of the start.
    uint64_t contentHash() const;

    // Undo and redo (canvas/undo.h). Off until enabled. A gesture group is the time from the
    // first gestureBegan() with none open to the step after the last gestureEnded(); tools
    // call them (ContactTools per contact, the session runner around an image load).
    void enableUndo(const UndoOptions& options = {});
    const UndoHistory* history() const { return undo_.get(); }
    void gestureBegan();
    void gestureEnded();
    /// Steps back (forward) one record; false when there is none. An open gesture group is
    /// closed first, so an undo while painting takes back what was painted so far.
    bool undo();
    bool redo();

    // For documents and layer spill.
    std::filesystem::path spillDir() const { return spillDir_; }
    uint32_t nextPrimitiveId() const { return nextPrimitiveId_; }
    uint32_t nextLayerId() const { return nextLayerId_; }
    /// Restores counters when a document is loaded.
    void restoreCounters(uint64_t frame, uint32_t nextPrimitiveId, uint32_t nextLayerId);
    /// Adopts a fully built layer (document loading); an inactive one must be spilled already.
    void adoptLayer(std::unique_ptr<Layer> layer, bool makeActive);

  private:
    Layer& layerOrThrow(uint32_t id);
    uint64_t hash(bool withCounters) const;
    /// Takes a layer out (activating a neighbour if it was active) without deleting its file.
    std::unique_ptr<Layer> detachLayer(uint32_t id);
    void attachLayer(std::unique_ptr<Layer> layer, int index);
    /// Before a layer operation: an open paint record closes; after it, one reopens if hands
    /// are still on the canvas, and the operation's own record goes in.
    void closePaint();
    /// Drops what the next step would report about a layer's records (the layer left).
    void forgetPendingOf(uint32_t layer);
    void recordLayerOp(std::unique_ptr<UndoRecord> record);
    bool travel(bool back); ///< undo (back) or redo
    void apply(UndoRecord& record, bool undoing);
    void swapPaint(Layer& layer, UndoRecord& record, bool toBefore);
    void swapLines(Layer& layer, const std::vector<Line>& target);
    bool recording() const { return undo_ && !replaying_; }
    void spill(Layer& layer);
    void restore(Layer& layer);

    CanvasConfig config_;
    BufferGeometry geometry_;
    std::filesystem::path spillDir_;
    bool ownsSpillDir_ = false;
    std::vector<std::unique_ptr<Layer>> layers_;
    Layer* active_ = nullptr;
    ParameterBuffer parameters_;
    StencilCache stencils_;
    TextureLibrary textures_;
    ChangeSet changes_, lastChanges_;
    uint64_t frame_ = 0;
    uint32_t nextPrimitiveId_ = 1;
    uint32_t nextLayerId_ = 1;
    std::unique_ptr<UndoHistory> undo_;
    int gestures_ = 0;
    bool closeAfterStep_ = false, replaying_ = false;

    // Step scratch, kept to avoid reallocating every frame.
    std::vector<int> dirtyList_;
    std::vector<size_t> dirtyUpTo_; ///< records in the tiles of dirtyList_ up to each
    ThreadSplit split_{1};          ///< how the step's threads share dirtyList_
    struct StoreOp {
        int tile;
        uint32_t slot;
        bool move; ///< else remove
    };
    struct ThreadScratch {
        std::vector<StoreOp> ops;
        std::vector<uint32_t> removed;
        std::vector<PrimitiveUpdate> updates;
        uint32_t visited = 0;
        // Per-tile scratch of the batch sampler.
        std::vector<float> size, angle, shape, erase, motionX, motionY;
        std::vector<uint32_t> rgba;
        std::unique_ptr<TileSamplerScratch> block;
        TileBand band; ///< a run of dense tiles of one tile row, copied together
        /// Per record: not zero if it needs settling (findChanged's, or the block and band
        /// samplers' answer).
        std::vector<uint32_t> changed;
        /// Makes the per-record fields hold at least n records, and erase and motion too with
        /// `instant`: they only grow, so once a canvas is warm a tile's call is a compare (a
        /// resize to each tile's count was a call and a fill of what it grew by).
        void fit(uint32_t n, bool instant) {
            if (size.size() < n)
                size.resize(n), angle.resize(n), shape.resize(n), rgba.resize(n), changed.resize(n);
            if (instant && erase.size() < n)
                erase.resize(n), motionX.resize(n), motionY.resize(n);
        }
        /// A sparse batch is sampled once it holds this many records.
        static constexpr uint32_t kBatchRecords = 512;
        /// Copies of the records of the sparse tiles gathered: the first batchCount (the vector
        /// keeps room for a batch and a tile, so a tile's copy is no call), and each copy's
        /// record in the store (which does not move until the step's end), where it settles.
        std::vector<Primitive> batch;
        std::vector<Primitive*> batchSource;
        uint32_t batchCount = 0;
        /// A sparse tile of the batch: where its records are in `batch`, and what was written
        /// there.
        struct BatchTile {
            int tile;
            uint32_t base;  ///< its first record's index in `batch`
            uint8_t fields; ///< dirtyFields
            bool instant;   ///< erase or motion marks it
            bool direct;    ///< direct mode's buffers mark it
            /// Only the records over the cells marked are in `batch` (else all, in slot order:
            /// settleTile takes the tile whole where erase, motion or direct mode may act).
            bool culled;
        };
        std::vector<BatchTile> batchTiles; ///< those tiles, in order
        /// Tiles whose erase and motion were marked but the copy found zero: the step's end
        /// need not zero them again.
        std::vector<int> instantZero;
    };
    std::vector<ThreadScratch> scratch_;

    // The step's phases, defined in canvas_step.cpp and inlined into step(): the hot path keeps
    // the code it had as one function.
    struct StepContext;
    inline uint32_t collectDirtyTiles(const BufferStack& stack, const PrimitiveStore& store);
    inline void revisitDirtyTiles(const StepContext& step);
    inline void revisitRun(const StepContext& step, ThreadScratch& sc, int begin, int end,
                           bool ahead);
    inline void prefetchDirtyTile(const StepContext& step, int ahead) const;
    inline void prefetchSparseTiles(const StepContext& step, int next, int later) const;
    inline void revisitTile(const StepContext& step, ThreadScratch& sc, int t);
    inline int denseRun(const StepContext& step, int k, int end) const;
    inline void revisitBand(const StepContext& step, ThreadScratch& sc, int k, int count);
    inline void batchTile(const StepContext& step, ThreadScratch& sc, int t);
    inline void revisitSparse(const StepContext& step, ThreadScratch& sc);
    inline void settleBatch(ThreadScratch& sc, size_t first, size_t end);
    inline void settleTile(const StepContext& step, ThreadScratch& sc, int t, uint32_t base,
                           bool instant, bool changedFound, bool anyChanged = true);
    inline bool sampleDenseTile(const StepContext& step, ThreadScratch& sc,
                                const Primitive* records, uint32_t n, int t);
    inline void applyStoreOps(PrimitiveStore& store);
    inline void gatherStepResults(ChangeSet& out) const;
    inline void skipZeroing(BufferStack& stack);

    // The step of the active layer's lines (canvas_lines.cpp): a line is revisited when a
    // tile under one of its points is dirty; it is erased whole, once per step, by the highest
    // erase probability under its points. The points of every revisited line are sampled in
    // tile order, as the primitives are: a line wanders across the buffers, and a tile's
    // cells stay in cache while every point on it is sampled and written back. Then each line
    // gathers what its points did (their change masks, the erase dice).
    struct LinePass {
        std::vector<uint32_t> tileStart; ///< counting sort: where each tile's points begin
        std::vector<int> tiles;          ///< tiles with points, increasing
        std::vector<uint32_t> code;      ///< per point in tile order: visit * 64 + point
        std::vector<uint32_t> order;     ///< scratch of the sort
        std::vector<uint32_t> counts;    ///< per thread and tile, during the sort
        std::vector<Primitive> probe;    ///< the points as records, in tile order
        std::vector<uint8_t> mask;       ///< per visit * 64 + point: the fields it changed
        std::vector<float> erase;        ///< per visit * 64 + point: the erase probability
    };
    struct LineScratch {
        std::vector<float> size, angle, shape, erase, motionX, motionY;
        std::vector<uint32_t> rgba;
        std::unique_ptr<TileSamplerScratch> block; ///< made on first use
        std::vector<uint32_t> removed;
        uint32_t visited = 0;
    };
    LinePass linePass_;
    std::vector<LineScratch> lineScratch_;
    std::vector<uint32_t> lineVisits_;
    void stepLines(Layer& layer, ChangeSet& out);
    void sortLinePoints(const Layer& layer);
    void sampleLineTile(Layer& layer, int tile, LineScratch& sc);
    void settleLine(Layer& layer, size_t visit, LineScratch& sc);
    /// Samples the buffers into point `i` of `line` (a new point); returns the fields changed.
    void samplePoint(const Layer& layer, const Line& line, LinePoint& point);
};

} // namespace npr
