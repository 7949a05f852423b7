// A photograph into the buffers other than colour (the paper's future work: "load images into
// buffers other than the color buffer"; Haeberli 1990, Hertzmann 1998): strokes that run
// along the picture's edges, smaller where it has detail, longer where it is directional.
// Everything comes from the picture's structure tensor, computed once at the buffers'
// resolution.
#pragma once

#include "canvas/buffer_stack.h"
#include "image/image_io.h"

#include <glm/vec2.hpp>

#include <vector>

namespace npr {

/// The structure tensor of a picture's luminance, smoothed by a Gaussian of `sigma` cells,
/// per cell: the axis along the edges (a unit vector, its sign not meaningful), the edge
/// energy (the smoothed gradient's magnitude, luminance per cell) and the coherence (0
/// isotropic or flat, 1 one direction only).
struct ImageStructure {
    int width = 0, height = 0;
    std::vector<glm::vec2> axis;
    std::vector<float> energy, coherence;
    /// The energy below which 90% of the cells lie: "dense detail" is measured against it, so
    /// the mapping does not depend on the picture's contrast.
    float energy90 = 0;
};

/// `value` moved toward `target` by `strength` (0..1); exactly `target` at 1.
template <class T> void mixInto(T& value, const T& target, float strength) {
    value = strength >= 1.0f ? target : value + strength * (target - value);
}

/// `grey`: one channel (or the first of several), already at the buffers' size.
ImageStructure imageStructure(const Image& grey, float sigmaCells);

/// Orientation along the edges, mixed into what the buffer holds by `strength` (0..1); flat
/// cells (no energy) keep what they had.
void writeOrientation(const ImageStructure& s, float strength, Vec2Buffer& orientation);
/// Size from detail: `range[1]` canvas pixels where the picture is flat, down to `range[0]`
/// where its detail is densest; mixed by `strength`.
void writeSize(const ImageStructure& s, float strength, glm::vec2 range, ScalarBuffer& size);
/// Shape from coherence (strokes stretch by it, docs/PAPER-NOTES.md: elongated where the
/// picture is directional, square where it is not; dots read the same buffer as roundness);
/// mixed by `strength`.
void writeShape(const ImageStructure& s, float strength, ScalarBuffer& shape);

} // namespace npr
