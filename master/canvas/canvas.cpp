// Canvas: layer management, primitive creation and hashes (the step: canvas_step.cpp).
#include "canvas/canvas.h"

#include "canvas/layer_spill.h"
#include "canvas/primitive_sampler.h"
#include "core/hash.h"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <unistd.h>

namespace npr {
namespace {

std::filesystem::path makeSpillDir() {
    static std::atomic<int> counter{0};
    auto dir = std::filesystem::temp_directory_path() /
               ("npr-canvas-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace

std::string validateCanvasConfig(const CanvasConfig& c) {
    if (c.width <= 0 || c.height <= 0 || c.width > 32768 || c.height > 32768)
        return "size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
               " is outside 1..32768";
    if (c.bufferScale != 1.0f && c.bufferScale != 0.5f && c.bufferScale != 0.25f)
        return "buffer scale must be 1, 0.5 or 0.25";
    if (!(c.lineSpacing >= 2.0f && c.lineSpacing <= 256.0f))
        return "lineSpacing must be in 2..256 canvas pixels";
    // One layer's buffer stack takes 40 bytes a cell; 2^26 cells (2.5 GiB) is the ceiling.
    const double cells = double(c.width) * c.height * c.bufferScale * c.bufferScale;
    if (cells > double(1 << 26))
        return "buffers of " + std::to_string(size_t(cells)) +
               " cells exceed the limit of 67108864 (lower the size or bufferScale)";
    return {};
}

Canvas::Canvas(const CanvasConfig& config)
    : config_(config),
      geometry_(BufferGeometry::make(config.width, config.height, config.bufferScale)) {
    if (const std::string problem = validateCanvasConfig(config); !problem.empty())
        throw CanvasError("canvas: " + problem);
    if (config.spillDir.empty()) {
        spillDir_ = makeSpillDir();
        ownsSpillDir_ = true;
    } else {
        spillDir_ = config.spillDir;
        std::filesystem::create_directories(spillDir_);
    }
    scratch_.resize(size_t(std::max(1, omp_get_max_threads())));
    for (ThreadScratch& sc : scratch_)
        sc.block = std::make_unique<TileSamplerScratch>();
    split_ = ThreadSplit(int(scratch_.size()));
}

Canvas::~Canvas() {
    std::error_code ec;
    for (auto& layer : layers_)
        if (!layer->spillFile.empty())
            std::filesystem::remove(layer->spillFile, ec);
    if (ownsSpillDir_)
        std::filesystem::remove_all(spillDir_, ec);
}

uint32_t Canvas::addLayer(std::string name, const LayerDefaults& defaults, bool activate) {
    const bool record = recording();
    if (record)
        closePaint();
    const uint32_t previous = active_ ? active_->id : 0;
    const uint32_t id = nextLayerId_++;
    auto layer = std::make_unique<Layer>(id, std::move(name), geometry_, defaults);
    layer->stack = std::make_unique<BufferStack>(geometry_, defaults);
    Layer* raw = layer.get();
    layers_.push_back(std::move(layer));
    if (!active_) {
        active_ = raw;
        parameters_.activeLayer = id;
    } else {
        spill(*raw);
    }
    changes_.layersChanged = true;
    if (activate && active_ != raw) {
        const bool quiet = replaying_;
        replaying_ = true;
        activateLayer(id);
        replaying_ = quiet;
    }
    if (record) {
        auto r = std::make_unique<UndoRecord>();
        r->kind = UndoRecord::Kind::AddLayer;
        r->layer = id;
        r->to = int(layers_.size()) - 1;
        r->other = previous;
        r->flag = activate;
        recordLayerOp(std::move(r));
    }
    return id;
}

void Canvas::adoptLayer(std::unique_ptr<Layer> layer, bool makeActive) {
    nextLayerId_ = std::max(nextLayerId_, layer->id + 1);
    Layer* raw = layer.get();
    layers_.push_back(std::move(layer));
    if (makeActive) {
        active_ = raw;
        parameters_.activeLayer = raw->id;
    }
    changes_.layersChanged = true;
}

Layer& Canvas::layerOrThrow(uint32_t id) {
    Layer* layer = findLayer(id);
    if (!layer)
        throw CanvasError("no layer with id " + std::to_string(id));
    return *layer;
}

void Canvas::removeLayer(uint32_t id) {
    Layer& layer = layerOrThrow(id);
    if (layers_.size() == 1)
        throw CanvasError("cannot remove the only layer \"" + layer.name + "\"");
    const int index = layerIndex(id);
    if (recording()) {
        // Kept aside (spilled) while its record can still bring it back.
        closePaint();
        auto r = std::make_unique<UndoRecord>();
        r->kind = UndoRecord::Kind::RemoveLayer;
        r->layer = id;
        r->from = index;
        r->flag = active_ == &layer;
        r->kept = detachLayer(id);
        recordLayerOp(std::move(r));
        return;
    }
    if (active_ == &layer) {
        Layer& next = *layers_[size_t(index > 0 ? index - 1 : index + 1)];
        activateLayer(next.id);
    }
    std::error_code ec;
    if (!layer.spillFile.empty())
        std::filesystem::remove(layer.spillFile, ec);
    layers_.erase(layers_.begin() + index);
    forgetPendingOf(id);
    changes_.layersChanged = true;
}

void Canvas::moveLayer(uint32_t id, int index) {
    const int from = layerIndex(id);
    if (from < 0)
        throw CanvasError("no layer with id " + std::to_string(id));
    index = std::clamp(index, 0, int(layers_.size()) - 1);
    if (index == from)
        return;
    if (recording())
        closePaint();
    auto layer = std::move(layers_[size_t(from)]);
    layers_.erase(layers_.begin() + from);
    layers_.insert(layers_.begin() + index, std::move(layer));
    changes_.layersChanged = true;
    if (recording()) {
        auto r = std::make_unique<UndoRecord>();
        r->kind = UndoRecord::Kind::MoveLayer;
        r->layer = id;
        r->from = from;
        r->to = index;
        recordLayerOp(std::move(r));
    }
}

void Canvas::activateLayer(uint32_t id) {
    Layer& target = layerOrThrow(id);
    if (active_ == &target)
        return;
    const bool record = recording();
    if (record)
        closePaint();
    const uint32_t previous = active_ ? active_->id : 0;
    // Read the target first: if its file is unreadable the current layer stays active.
    restore(target);
    if (active_) {
        // The outgoing layer is not stepped again while inactive: report its new primitives now.
        const size_t before = changes_.created.size();
        active_->primitives.takeNew(changes_.created);
        changes_.createdLayer.resize(before, 0);
        changes_.createdLayer.resize(changes_.created.size(), active_->id);
        const size_t linesBefore = changes_.createdLines.size();
        active_->lines.takeChanges(active_->id, changes_.createdLines, changes_.updatedLines);
        changes_.createdLineLayer.resize(linesBefore, 0);
        changes_.createdLineLayer.resize(changes_.createdLines.size(), active_->id);
        spill(*active_);
    }
    active_ = &target;
    parameters_.activeLayer = id;
    changes_.layersChanged = true;
    changes_.parametersChanged = true;
    if (record) {
        auto r = std::make_unique<UndoRecord>();
        r->kind = UndoRecord::Kind::ActivateLayer;
        r->layer = id;
        r->other = previous;
        recordLayerOp(std::move(r));
    }
}

void Canvas::setLayerVisible(uint32_t id, bool visible) {
    Layer& layer = layerOrThrow(id);
    if (layer.visible == visible)
        return;
    if (recording())
        closePaint();
    layer.visible = visible;
    changes_.layersChanged = true;
    if (recording()) {
        auto r = std::make_unique<UndoRecord>();
        r->kind = UndoRecord::Kind::LayerVisibility;
        r->layer = id;
        r->flag = !visible;
        recordLayerOp(std::move(r));
    }
}

Layer* Canvas::findLayer(uint32_t id) {
    for (auto& layer : layers_)
        if (layer->id == id)
            return layer.get();
    return nullptr;
}
const Layer* Canvas::findLayer(uint32_t id) const {
    return const_cast<Canvas*>(this)->findLayer(id);
}
Layer* Canvas::findLayer(const std::string& name) {
    for (auto& layer : layers_)
        if (layer->name == name)
            return layer.get();
    return nullptr;
}

int Canvas::layerIndex(uint32_t id) const {
    for (size_t i = 0; i < layers_.size(); ++i)
        if (layers_[i]->id == id)
            return int(i);
    return -1;
}

Layer& Canvas::activeLayer() {
    if (!active_)
        throw CanvasError("the canvas has no layer");
    return *active_;
}
const Layer& Canvas::activeLayer() const {
    return const_cast<Canvas*>(this)->activeLayer();
}

void Canvas::spill(Layer& layer) {
    if (!layer.stack)
        return;
    if (layer.spillFile.empty())
        layer.spillFile = spillDir_ / ("layer-" + std::to_string(layer.id) + ".exr");
    writeBufferStack(layer.spillFile, *layer.stack);
    layer.stackHash = layer.stack->contentHash();
    layer.stack.reset();
    spdlog::debug("spilled layer {} to {}", layer.name, layer.spillFile.string());
}

void Canvas::restore(Layer& layer) {
    if (layer.stack)
        return;
    auto stack = readBufferStack(layer.spillFile, geometry_);
    // Restored values are identical to what was spilled, so no primitive needs revisiting.
    stack->finishStep();
    layer.stack = std::move(stack);
    layer.readyDirectBuffers();
}

uint32_t Canvas::createPrimitive(PrimitiveKind kind, uint16_t texture, float x, float y) {
    Layer& layer = activeLayer();
    Primitive p;
    p.x = std::clamp(x, 0.0f, float(geometry_.canvasWidth));
    p.y = std::clamp(y, 0.0f, float(geometry_.canvasHeight));
    p.id = nextPrimitiveId_++;
    p.kind = kind;
    p.texture = texture;
    samplePrimitive(*layer.stack, layer.defaults, p);
    layer.primitives.add(p);
    return p.id;
}

void Canvas::forgetPendingOf(uint32_t layer) {
    for (size_t i = changes_.created.size(); i-- > 0;)
        if (changes_.createdLayer[i] == layer) {
            changes_.created.erase(changes_.created.begin() + long(i));
            changes_.createdLayer.erase(changes_.createdLayer.begin() + long(i));
        }
    for (size_t i = changes_.createdLines.size(); i-- > 0;)
        if (changes_.createdLineLayer[i] == layer) {
            changes_.createdLines.erase(changes_.createdLines.begin() + long(i));
            changes_.createdLineLayer.erase(changes_.createdLineLayer.begin() + long(i));
        }
    std::erase_if(changes_.updatedLines, [&](const LineUpdate& u) { return u.layer == layer; });
}

void Canvas::restoreCounters(uint64_t frame, uint32_t nextPrimitiveId, uint32_t nextLayerId) {
    frame_ = frame;
    nextPrimitiveId_ = nextPrimitiveId;
    nextLayerId_ = nextLayerId;
}

uint64_t Canvas::stateHash() const {
    return hash(true);
}
uint64_t Canvas::contentHash() const {
    return hash(false);
}

uint64_t Canvas::hash(bool withCounters) const {
    StateHasher h;
    h.value(config_.width);
    h.value(config_.height);
    h.value(config_.bufferScale);
    h.value(config_.seed);
    h.value(config_.lineSpacing);
    if (withCounters) {
        h.value(frame_);
        h.value(nextPrimitiveId_);
    }
    // The content leaves out the users' tool settings (what the hands hold, not the painting).
    ParameterBuffer parameters = parameters_;
    if (!withCounters)
        parameters.users = {};
    const auto params = parameters.serialize();
    h.bytes(params.data(), params.size());
    h.value(textures_.contentHash());
    for (const auto& layer : layers_) {
        h.value(layer->id);
        h.string(layer->name);
        h.value(uint8_t(layer->visible));
        h.value(layer->defaults);
        for (Primitive p : layer->primitives.liveRecords()) {
            p.flags = kPrimitiveAlive;
            h.value(p);
        }
        for (const Line& l : layer->lines.lines()) {
            h.value(l.id);
            h.value(l.texture);
            h.value(l.count);
            h.bytes(l.points.data(), sizeof(LinePoint) * l.count);
        }
        h.value(layer->stack ? layer->stack->contentHash() : layer->stackHash);
    }
    return h.digest();
}

} // namespace npr
