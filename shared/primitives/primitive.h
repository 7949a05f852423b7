// The primitive record: what one live rendering primitive looks like, 32 bytes, flat POD.
#pragma once

#include <cstdint>

namespace npr {

enum class PrimitiveKind : uint8_t {
    Stroke = 0, ///< a brush-stroke texture, tinted, rotated, scaled, stretched by shape
    Dot = 1,    ///< a pointillism dot: a soft ellipse whose roundness is the shape
    Mosaic = 2, ///< a square mosaic tile with bevel and grout
    Image = 3,  ///< an RGBA picture (a leaf, a teapot)
};
inline constexpr int kPrimitiveKindCount = 4;

const char* toString(PrimitiveKind kind);
/// Parses "stroke", "dot", "mosaic" or "image"; returns false for anything else.
bool parsePrimitiveKind(const char* text, PrimitiveKind& kind);

/// Bits of a change mask: which fields of a primitive changed in a step.
enum PrimitiveField : uint8_t {
    kFieldPosition = 1 << 0,
    kFieldSize = 1 << 1,
    kFieldAngle = 1 << 2,
    kFieldShape = 1 << 3,
    kFieldColour = 1 << 4,
    kFieldStyle = 1 << 5, // kind or texture
    kFieldAll = 0x3f,
};

/// One primitive. An array of these is both the master's state and, later, the GPU instance
/// buffer: a step touches one cache line per primitive instead of one per field, and there are
/// no per-primitive objects or virtual calls anywhere.
struct Primitive {
    float x = 0, y = 0; ///< canvas position, pixels, y down
    float size = 0;     ///< canvas pixels across
    float angle = 0;    ///< radians, counter-clockwise from +x in canvas coordinates
    float shape = 0;    ///< 0..1: stretch for strokes, roundness for dots, bevel for tiles
    uint32_t rgba = 0;  ///< straight-alpha RGBA8, red in the low byte; alpha is opacity
    uint32_t id = 0;    ///< stable across the canvas's life, never reused
    PrimitiveKind kind = PrimitiveKind::Stroke;
    uint8_t flags = 0;    ///< kPrimitiveAlive, ...
    uint16_t texture = 0; ///< index into the kind's texture set
};
static_assert(sizeof(Primitive) == 32, "one primitive is half a cache line");

/// A changed primitive: which fields changed and the whole record after the change.
struct PrimitiveUpdate {
    uint8_t mask;    ///< PrimitiveField bits that changed
    Primitive state; ///< the record after the step
};

inline constexpr uint8_t kPrimitiveAlive = 1;
/// Set between creation and the end of the step that first reports it.
inline constexpr uint8_t kPrimitiveNew = 2;
/// Direct mode: the property was set on the primitive itself and no longer follows the
/// persistent buffer (until an indirect tool of the property paints over it again).
inline constexpr uint8_t kPrimitiveDirectColour = 4;
inline constexpr uint8_t kPrimitiveDirectSize = 8;
inline constexpr uint8_t kPrimitiveDirectAngle = 16;
inline constexpr uint8_t kPrimitiveDirectShape = 32;
inline constexpr uint8_t kPrimitiveDirect =
    kPrimitiveDirectColour | kPrimitiveDirectSize | kPrimitiveDirectAngle | kPrimitiveDirectShape;

inline uint32_t packRgba(float r, float g, float b, float a) {
    auto q = [](float v) {
        v = v < 0.f ? 0.f : (v > 1.f ? 1.f : v);
        return uint32_t(v * 255.0f + 0.5f);
    };
    return q(r) | (q(g) << 8) | (q(b) << 16) | (q(a) << 24);
}

} // namespace npr
