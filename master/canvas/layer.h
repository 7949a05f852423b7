// Layer: one layer's primitives, its buffer stack (or where it is spilled) and its look.
#pragma once

#include "canvas/buffer_stack.h"
#include "canvas/line_store.h"
#include "canvas/primitive_store.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace npr {

struct Layer {
    Layer(uint32_t id, std::string name, const BufferGeometry& geometry,
          const LayerDefaults& defaults)
        : id(id), name(std::move(name)), defaults(defaults), primitives(geometry) {}

    uint32_t id; ///< stable, never reused within a canvas
    std::string name;
    bool visible = true;
    LayerDefaults defaults;
    PrimitiveStore primitives;
    LineStore lines;
    /// In memory only while the layer is active; otherwise spilled to `spillFile`.
    std::unique_ptr<BufferStack> stack;
    std::filesystem::path spillFile;
    uint64_t stackHash = 0; ///< content hash of the spilled stack, so hashing needs no disk read

    /// A stack read back (opened, or no longer spilled) gets direct mode's buffers when a
    /// primitive was set directly, so an indirect dab over it can hand it back to the buffer.
    void readyDirectBuffers() {
        bool any = false;
        primitives.forEach([&](const Primitive& p) { any = any || (p.flags & kPrimitiveDirect); });
        if (any && stack)
            stack->makeDirect();
    }
};

} // namespace npr
