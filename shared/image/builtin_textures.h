// Textures the project makes itself: bristle brush strokes and two image primitives.
#pragma once

#include "image/image_io.h"

#include <cstdint>
#include <vector>

namespace npr {

/// A brush-stroke alpha texture (one channel, size x size): a few dozen bristles dragged left to
/// right, loaded with paint at the start and running dry toward the end, the stroke tapering
/// at both ends. `variant` picks the seed, curvature and dryness.
Image makeBristleStroke(int size, int variant);
inline constexpr int kBuiltinStrokeCount = 4;

/// RGBA image primitives: 0 a leaf, 1 a teapot silhouette.
Image makeImagePrimitive(int size, int which);
inline constexpr int kBuiltinImageCount = 2;

} // namespace npr
