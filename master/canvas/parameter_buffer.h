// ParameterBuffer: the small fixed-size record of tool, palette and layer state.
#pragma once

#include "tools/tool_settings.h"

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

inline constexpr int kMaxUsers = 8;
/// ParameterBuffer::shownBuffer: 0 the canvas alone, 1 + BufferView (canvas/buffer_view.h).
inline constexpr uint8_t kShownBufferMax = 5;

/// The palette writes it, tools read it, and (from the wall issue on) it is broadcast like any
/// other state. Fixed size, so it serialises to a fixed number of bytes.
struct ParameterBuffer {
    std::array<ToolSettings, kMaxUsers> users{};
    uint32_t activeLayer = 0;           ///< id of the layer tools paint into
    float inactiveLayerOpacity = 0.35f; ///< how inactive layers are shown when dimmed
    bool dimInactiveLayers = false;     ///< show inactive layers at reduced opacity
    glm::vec3 background{1.0f};         ///< RGB behind all layers
    /// The buffer view laid over the canvas (toggled from the palette's menu): 0 none, else
    /// 1 + the BufferView of the active layer.
    uint8_t shownBuffer = 0;

    /// Version 2 added each user's `direct` and `shownBuffer`; version 1 still reads (journals
    /// written before it), as direct off and no view.
    static constexpr uint32_t kVersion = 2;
    /// Little-endian, fixed layout: version, then every field in declaration order.
    std::vector<uint8_t> serialize() const;
    /// Strict decode: false (with the reason) for a wrong size, version or out-of-range value.
    static bool deserialize(std::span<const uint8_t> bytes, ParameterBuffer& out,
                            std::string& error);
    static size_t serializedSize();
    static size_t serializedSize(uint32_t version);

    bool operator==(const ParameterBuffer&) const;
};

nlohmann::json toJson(const ToolSettings& settings);
/// Reads the fields present over `settings`; collects every problem into `errors`.
void fromJson(const nlohmann::json& j, ToolSettings& settings, std::vector<std::string>& errors,
              const std::string& where);
nlohmann::json toJson(const ParameterBuffer& parameters);
void fromJson(const nlohmann::json& j, ParameterBuffer& parameters,
              std::vector<std::string>& errors, const std::string& where);

} // namespace npr
