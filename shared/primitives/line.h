// Lines: flexible primitives of up to 64 control points, each reading the buffers where it lies.
//
// A line does not fit the 32-byte primitive record (which is also the vertex layout), so lines
// have records of their own: an id from the same counter as the primitives (ids increase, so
// lines sorted by id are in z order), a stroke texture stretched along the whole line, and a
// fixed array of control points. Each point holds what the buffers say at its place: the width
// (size buffer), the colour (colour buffer), the nib angle (orientation buffer) and the taper
// (shape buffer). The renderer draws the chain as a textured ribbon (docs/LINES.md).
#pragma once

#include <array>
#include <cstdint>

namespace npr {

inline constexpr int kLineMaxPoints = 64;

/// One control point: 24 bytes, the fields of a primitive without its identity.
struct LinePoint {
    float x = 0, y = 0; ///< canvas pixels
    float size = 0;     ///< the ribbon's width here, canvas pixels
    float angle = 0;    ///< the nib's angle here, radians (see lineHalfWidths)
    float shape = 0;    ///< the taper: 0 keeps the width to the ends, 1 draws them to a point
    uint32_t rgba = 0;  ///< straight-alpha RGBA8, red in the low byte
    bool operator==(const LinePoint&) const = default;
};
static_assert(sizeof(LinePoint) == 24);

/// A line record: flat, no allocation; the points past `count` are unused (and zero).
struct Line {
    uint32_t id = 0;
    uint16_t texture = 0; ///< index into the stroke textures
    uint8_t count = 0;    ///< control points in use, 1..kLineMaxPoints
    uint8_t flags = 0;    ///< kPrimitiveAlive, kPrimitiveNew (primitives/primitive.h)
    std::array<LinePoint, kLineMaxPoints> points{};
    bool operator==(const Line&) const = default;
};

/// A changed line: which of its points changed and how, and the whole record after the change.
/// A point added since the last report is sent with every field (kFieldAll).
struct LineUpdate {
    uint32_t layer = 0;                          ///< the layer's id
    uint64_t points = 0;                         ///< bit i: point i changed
    std::array<uint8_t, kLineMaxPoints> masks{}; ///< per changed point: PrimitiveField bits
    Line state;
};

/// A line's axis-aligned bounds: its points' box grown by what the ribbon can reach beyond
/// them (a mitred corner is held within 2.5 half widths of its point: 1.25 times the widest
/// point, and a pixel), canvas pixels.
struct LineBounds {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
LineBounds lineBounds(const Line& line);

/// Half the ribbon's width at each point, the taper and the nib applied: width / 2, times
/// (1 - shape * (1 - sin(pi u))) at the point's arc-length fraction u (shape 1 draws the ends
/// to a point, 0 keeps the width), times (0.35 + 0.65 |cos(direction - angle)|): a line is at
/// full width where it runs along the orientation buffer's direction and narrows to 35% where
/// it runs across it, like a broad nib turned by the orientation tool. Also each point's arc-length
/// fraction (0 at the first point, 1 at the last). The same arithmetic on every machine (no
/// contraction), so tiles match.
void lineHalfWidths(const Line& line, float* halfWidth, float* arc);

} // namespace npr
