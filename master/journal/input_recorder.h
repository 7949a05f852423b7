// InputRecorder: where the canvas's inputs are reported as they are applied (the journal).
#pragma once

#include "canvas/canvas.h"
#include "tools/source_image.h"

#include <glm/vec2.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace npr {

/// Where inputs are reported as they are applied (the session runner, the master window's
/// mouse, and later the touch input). Sources number the contact spaces (0 session, 1 mouse).
class InputRecorder {
  public:
    virtual ~InputRecorder() = default;
    virtual void contactDown(int source, uint32_t contact, glm::vec2 position, int user) = 0;
    virtual void contactMove(int source, uint32_t contact, glm::vec2 position) = 0;
    virtual void contactUp(int source, uint32_t contact) = 0;
    virtual void parametersChanged(const ParameterBuffer& parameters) = 0;
    virtual void layerAdded(const std::string& name, const LayerDefaults& defaults) = 0;
    /// op: removeLayer, activateLayer, showLayer, hideLayer, moveLayer (with `to`).
    virtual void layerOp(const char* op, uint32_t layer, int to = 0) = 0;
    virtual void imageLoaded(const std::filesystem::path& file,
                             const SourceImageOptions& options) = 0;
};

} // namespace npr
