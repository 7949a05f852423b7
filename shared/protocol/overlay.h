// The overlay: the interface drawn over the canvas (palettes, pie menus, sliders, the layer
// panel) as a flat list of shapes in canvas pixels. The master builds it from its interface
// state and broadcasts it with the deltas when it changes; every tile draws the part it shows,
// so a palette appears on the wall wherever the hand is, across tile seams.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

enum class OverlayKind : uint8_t {
    Disc,     ///< a: radius
    Sector,   ///< a ring sector: a inner radius, b outer radius, angle start, c sweep (radians)
    Box,      ///< a rounded rectangle: a, b half width and height, c corner radius, turned by angle
    Gradient, ///< a box whose fill runs from `from` to `to` (RYB) along its width
    Label,    ///< text `label`, b high (a: half width, filled in by whoever lays it out), turned by
              ///< angle
};
inline constexpr int kOverlayKindCount = 5;

struct OverlayShape {
    OverlayKind kind = OverlayKind::Disc;
    glm::vec2 centre{0.0f}; ///< canvas pixels
    float angle = 0.0f;     ///< radians, clockwise on screen (canvas y runs down)
    float a = 0.0f, b = 0.0f, c = 0.0f;
    float outline = 0.0f;           ///< width of the outline inside the edge, canvas pixels
    uint32_t fill = 0;              ///< RGBA8, red in the low byte, straight alpha
    uint32_t line = 0;              ///< outline colour
    glm::vec3 from{0.0f}, to{0.0f}; ///< Gradient: RYB at the left and right ends
    uint16_t label = 0;             ///< Label: index into Overlay::labels

    bool operator==(const OverlayShape&) const = default;
};

/// Shapes are drawn in order (later ones on top); labels are the texts shapes refer to.
struct Overlay {
    std::vector<OverlayShape> shapes;
    std::vector<std::string> labels;

    bool operator==(const Overlay&) const = default;
    void clear() { shapes.clear(), labels.clear(); }
    /// The index of `text` in labels, added if new.
    uint16_t label(const std::string& text);
};

inline constexpr size_t kMaxOverlayShapes = 16384;
inline constexpr size_t kMaxOverlayLabels = 1024;
inline constexpr size_t kMaxOverlayLabelBytes = 128;

/// The overlay's bytes (little-endian, versioned); carried opaque by deltas and snapshots.
void encodeOverlay(const Overlay& overlay, std::vector<uint8_t>& out);
/// Strict: false with the reason for a wrong version, a count over the limits, an unknown
/// kind, a value that is not finite, a label index past the labels, or bytes left over.
bool decodeOverlay(std::span<const uint8_t> bytes, Overlay& out, std::string& error);

/// RGBA8 packing of the overlay's colours.
uint32_t packRgba(glm::vec3 rgb, float alpha = 1.0f);

} // namespace npr
