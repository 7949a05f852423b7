// A palette on the canvas: its place, how it is turned toward its user, the paint on it, and
// where each of its parts lies. Pure geometry and state; the interface drives the gestures.
//
// The palette's own frame: origin at its centre, x to its user's right, y toward its user (so
// at angle 0 it reads upright to someone at the bottom edge of the canvas; at pi to someone
// at the top edge). Canvas = centre + rotate(angle) * scale * local.
//
//   +--------------------------------------------------------+   rim: drag to move and turn
//   |  (o) (o) (o) (o) (o) (o) (o) (o)   paint wells          |
//   |  +-------------------------------------+  [ colour ]    |
//   |  |  mixing area: placed blobs, each    |  [ tool   ]    |  tool: opens the pie menu
//   |  |  mixed one with its gradient bar    |  [ layers ]    |  layers: the layer panel
//   |  +-------------------------------------+  [undo|redo]   |
//   |  radius   =========o-----------------                   |
//   |  strength ====o----------------------    sliders         |
//   |  density  ==============o------------                   |
//   |  size     ======o--------------------                   |
//   +--------------------------------------------------------+
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace npr::ui {

namespace layout {
inline constexpr glm::vec2 kHalf{290.0f, 225.0f}; ///< half the palette's size
inline constexpr float kCorner = 46.0f;
inline constexpr float kRim = 26.0f; ///< width of the grab band along the edge
inline constexpr int kWells = 8;
inline constexpr float kWellY = -160.0f, kWellX0 = -217.0f, kWellStep = 62.0f, kWellRadius = 23.0f;
inline constexpr glm::vec2 kMixCentre{-72.0f, -35.0f}, kMixHalf{188.0f, 88.0f};
inline constexpr float kBlobRadius = 22.0f;
inline constexpr glm::vec2 kGradientOffset{0.0f, 36.0f}, kGradientHalf{46.0f, 8.0f};
inline constexpr size_t kMaxBlobs = 12;
inline constexpr glm::vec2 kButtonHalf{64.0f, 23.0f}, kSmallButtonHalf{31.0f, 21.0f};
inline constexpr glm::vec2 kSwatch{196.0f, -100.0f}, kToolButton{196.0f, -48.0f},
    kLayersButton{196.0f, 4.0f};
inline constexpr glm::vec2 kUndoButton{165.0f, 55.0f}, kRedoButton{229.0f, 55.0f};
inline constexpr int kSliders = 4;
inline constexpr float kSliderY0 = 100.0f, kSliderStep = 28.0f, kSliderX0 = -150.0f,
                       kSliderX1 = 230.0f, kSliderHalfHeight = 13.0f;
inline constexpr float kDragThreshold = 8.0f; ///< canvas px before a touch on paint becomes a drag
// The layer panel, beside the palette's right edge.
inline constexpr float kPanelX0 = 300.0f, kPanelWidth = 270.0f, kPanelY0 = -225.0f,
                       kRowHeight = 40.0f;
inline constexpr int kPanelRows = 10; ///< header plus up to nine layers shown
} // namespace layout

/// The paint wells' colours, RYB: red, orange, yellow, green, blue, violet, white, black.
const std::array<glm::vec3, layout::kWells>& wellColours();

struct Blob {
    uint32_t id = 0;          ///< stable while it lies on the palette
    glm::vec2 at{0.0f};       ///< palette frame
    glm::vec3 colour{0.0f};   ///< RYB
    glm::vec3 original{0.0f}; ///< RYB before the last mix (the gradient's left end)
    bool mixed = false;       ///< has a gradient bar
    bool operator==(const Blob&) const = default;
};

enum class Slider : uint8_t { Radius, Strength, Density, Size };

/// What lies under a point of the palette (in its frame), topmost first.
struct PaletteHit {
    enum Part : uint8_t {
        None,
        Rim,
        Well,
        Blob,
        Gradient,
        Swatch,
        ToolButton,
        LayersButton,
        UndoButton,
        RedoButton,
        Slider,
        Body,
        PanelRow,
        PanelAdd,
        PanelRemove,
        PanelDim,
        PanelEye
    };
    Part part = None;
    int index = 0;  ///< well, blob, slider or row
    float t = 0.0f; ///< gradient or slider position, 0..1
};

struct Palette {
    int user = 0;            ///< the parameter buffer's user slot it writes
    glm::vec2 centre{0.0f};  ///< canvas pixels
    float angle = 0.0f;      ///< radians
    float scale = 1.0f;      ///< canvas pixels per palette unit (a small canvas, a big table)
    std::vector<Blob> blobs; ///< the mixing area
    bool panelOpen = false;  ///< the layer panel beside it

    glm::vec2 toCanvas(glm::vec2 local) const;
    glm::vec2 toLocal(glm::vec2 canvas) const;
    /// What is at a point (palette frame); `layerRows` is the number of layer rows the panel shows.
    PaletteHit hit(glm::vec2 local, int layerRows) const;
    /// The blob whose disc covers `local`, or -1; `except` is skipped.
    int blobAt(glm::vec2 local, int except = -1) const;
    static bool inMixingArea(glm::vec2 local);
    static bool inBody(glm::vec2 local);
    static glm::vec2 wellCentre(int i);
    static float sliderY(int i);
    /// The RYB colour at t (0..1) along a blob's gradient: linear in RYB, as the colour tool mixes.
    static glm::vec3 gradientColour(const Blob& b, float t);
    /// The panel row's top edge (row 0 is the header).
    static float rowTop(int row);
    bool operator==(const Palette&) const = default;
};

/// Slider positions 0..1 and the values they stand for (radius and density on a log scale).
float sliderValue(Slider s, float t);
float sliderPosition(Slider s, float value);
const char* sliderName(Slider s);

/// A turn and move by one grabbing point (rotate-and-translate, Kruger et al. 2005): the
/// palette turns by the angle the point sweeps around the centre and moves so the grabbed
/// point stays under the finger; a pull straight from the centre only moves it.
void rotateAndTranslate(Palette& p, glm::vec2 from, glm::vec2 to);

} // namespace npr::ui
