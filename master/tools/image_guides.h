// A photograph into the buffers other than colour (the paper's future work: "load images into
// buffers other than the color buffer"; Haeberli 1990, Hertzmann 1998): strokes that run
// along the picture's edges, smaller where it has detail, longer where it is directional.
// Everything comes from the picture's structure tensor, computed once at the smaller of the
// picture's and the buffers' resolutions and sampled (bilinearly, as a tensor) for each cell.
#pragma once

#include "canvas/buffer_stack.h"
#include "image/image_io.h"

#include <glm/vec2.hpp>

#include <vector>

namespace npr {

/// `value` moved toward `target` by `strength` (0..1); exactly `target` at 1.
template <class T> void mixInto(T& value, const T& target, float strength) {
    value = strength >= 1.0f ? target : value + strength * (target - value);
}

/// The structure tensor (Jxx, Jxy, Jyy) of a picture's luminance, smoothed by a Gaussian, on
/// the picture's own grid.
struct ImageStructure {
    int width = 0, height = 0;
    std::vector<float> tensor; ///< 3 floats a pixel
    /// The edge energy (the smoothed gradient's magnitude, luminance per pixel) below which 90%
    /// of the pixels lie: "dense detail" is measured against it, so the mapping does not depend
    /// on the picture's contrast.
    float energy90 = 0;
    /// At or below this energy a place is flat: no axis, no coherence, no detail. A thousandth
    /// of energy90, and never below a twentieth of one 8-bit step (a resized flat picture is
    /// not exactly flat).
    float flat = 0;
};

/// What the tensor says at one place.
struct StructureSample {
    glm::vec2 axis{1, 0}; ///< along the edges, a unit vector (its sign means nothing)
    float energy = 0;     ///< luminance per picture pixel
    float coherence = 0;  ///< 0 isotropic or flat, 1 one direction only
};

/// `grey`: one channel (or the first of several); `sigma` in its pixels.
ImageStructure imageStructure(const Image& grey, float sigma);
/// The tensor at a point of the picture (its pixels, centres at +0.5), bilinearly.
StructureSample sampleStructure(const ImageStructure& s, float x, float y);

/// Orientation along the edges, mixed into what the buffer holds by `strength` (0..1); flat
/// places keep what they had.
void writeOrientation(const ImageStructure& s, float strength, Vec2Buffer& orientation);
/// Size from detail: `range[1]` canvas pixels where the picture is flat, down to `range[0]`
/// where its detail is densest; mixed by `strength`.
void writeSize(const ImageStructure& s, float strength, glm::vec2 range, ScalarBuffer& size);
/// Shape from coherence (strokes stretch by it, docs/PAPER-NOTES.md: elongated where the
/// picture is directional, square where it is not; dots read the same buffer as roundness);
/// mixed by `strength`.
void writeShape(const ImageStructure& s, float strength, ScalarBuffer& shape);

} // namespace npr
