// ToolSettings: what one user's tool is and how it is set (radius, strength, mode, colour...).
#pragma once

#include "primitives/primitive.h"

#include <glm/vec3.hpp>

#include <cstdint>

namespace npr {

/// Line draws one line primitive along the contact's path (primitives/line.h), with the create
/// settings' stroke texture. Capture makes a stroke texture of the rectangle a contact drags
/// over the active layer's paint (canvas/texture_library.h) and makes it the user's texture.
/// Blur, Sharpen and Smear process the values a buffer already holds (`buffer`): blur pulls
/// each cell toward its neighbours' mean, sharpen pushes it away, smear drags the values along
/// the contact's path like a finger through wet paint.
enum class ToolKind : uint8_t {
    Colour,
    Size,
    Orientation,
    Shape,
    Motion,
    Eraser,
    Create,
    Line,
    Capture,
    Blur,
    Sharpen,
    Smear
};
inline constexpr int kToolKindCount = 12;

/// The persistent buffer(s) the processing tools work on.
enum class ProcessBuffer : uint8_t { Colour, Size, Orientation, Shape, All };
inline constexpr int kProcessBufferCount = 5;

enum class OrientationMode : uint8_t {
    Follow,   ///< along the tool's path
    Fixed,    ///< a fixed angle
    Radial,   ///< away from the dab centre
    Circular, ///< around the dab centre: the radial vector turned by +90 degrees (see below)
};
inline constexpr int kOrientationModeCount = 4;

enum class MotionMode : uint8_t { Follow, Attract, Repel };
inline constexpr int kMotionModeCount = 3;

enum class SizeMode : uint8_t { Grow, Shrink, Set };
inline constexpr int kSizeModeCount = 3;

/// Everything a tool needs; one per user slot in the parameter buffer.
///
/// Attenuation: a dab of radius R weighs a cell at distance d from its centre by
/// strength * (1 - (d/R)^2)^falloff for d < R and 0 beyond; falloff 0 is a hard-edged brush.
///
/// Handedness: canvas coordinates have x to the right and y down. Circular orientation at a
/// point is its radial direction (x, y) turned to (-y, x): at (cx + 10, cy) radial is (1, 0)
/// and circular is (0, 1), which points down the screen, so circles run clockwise on screen.
struct ToolSettings {
    ToolKind tool = ToolKind::Colour;
    OrientationMode orientationMode = OrientationMode::Follow;
    MotionMode motionMode = MotionMode::Follow;
    SizeMode sizeMode = SizeMode::Grow;

    float radius = 48.0f;  ///< canvas pixels
    float strength = 0.5f; ///< weight at the centre, 0..1
    float falloff = 2.0f;  ///< exponent of the attenuation, >= 0

    glm::vec3 colour{1.0f, 0.0f, 0.0f}; ///< RYB target of the colour tool
    float angle = 0.0f;                 ///< radians, for OrientationMode::Fixed
    float sizeAmount = 2.0f;            ///< pixels per dab (grow, shrink) or target (set)
    float shapeTarget = 0.5f;           ///< target of the shape tool
    float motionStep = 2.0f;            ///< pixels per step for attract and repel
    float eraseProbability = 1.0f;      ///< deletion probability at full weight

    PrimitiveKind createKind = PrimitiveKind::Stroke;
    uint16_t createTexture = 0;
    float density = 20.0f; ///< primitives per 100x100 canvas pixels
    float spacing = 0.0f;  ///< minimum distance between primitives placed by create, pixels
    ProcessBuffer buffer = ProcessBuffer::Colour; ///< blur, sharpen, smear
    /// Direct mode (docs/PAPER-NOTES.md): the colour, size, orientation and shape tools change
    /// the primitives under the dab through instantaneous buffers only, and leave the
    /// persistent buffers as they were.
    bool direct = false;
};

const char* toString(ToolKind kind);
const char* toString(OrientationMode mode);
const char* toString(MotionMode mode);
const char* toString(SizeMode mode);
const char* toString(ProcessBuffer buffer);
bool parseToolKind(const char* text, ToolKind& out);
bool parseOrientationMode(const char* text, OrientationMode& out);
bool parseMotionMode(const char* text, MotionMode& out);
bool parseSizeMode(const char* text, SizeMode& out);
bool parseProcessBuffer(const char* text, ProcessBuffer& out);

} // namespace npr
