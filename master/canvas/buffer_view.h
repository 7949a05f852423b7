// The buffer made visible (the paper's future work: "showing the buffer that is being adjusted
// on a separate screen while the rendering adjusts on the main screen"): one buffer of a layer
// drawn as a picture an artist reads at a glance. Drawn on the CPU from the cells alone, so
// the same picture serves a headless run, a window's overlay and a wall tile given over to it.
#pragma once

#include "canvas/buffer_stack.h"
#include "image/image_io.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

namespace npr {

enum class BufferView : uint8_t { Colour, Size, Orientation, Shape, Motion };
inline constexpr int kBufferViewCount = 5;
const char* toString(BufferView view);
/// "colour" (or "color"), "size", "orientation", "shape", "motion"; false for anything else.
bool bufferViewFrom(const std::string& name, BufferView& out);

/// `stack`'s buffer as an RGB picture of `width` x `height` (the whole canvas):
/// - colour as the paint's colour (RYB shown as RGB);
/// - size and shape as a map from dark blue (smallest) through green to yellow (largest), with
///   a legend along the bottom naming the range (size: the buffer's smallest and largest, in
///   canvas pixels; shape: 0 to 1);
/// - orientation as a field of short dark segments on light grey, one every `spacing` output
///   pixels, each along the cell's axis and as long as its vector's weight allows;
/// - motion as arrows, as long as the step's displacement (times 4), on light grey.
Image renderBufferView(const BufferStack& stack, BufferView view, int width, int height,
                       int spacing = 16);
/// The size a window or a wall tile shows a buffer at: the canvas's aspect, at most 1024
/// across (width, height).
inline std::pair<int, int> bufferViewSize(int canvasWidth, int canvasHeight) {
    const int w = std::min(1024, canvasWidth);
    return {w, std::max(1, int((int64_t(w) * canvasHeight + canvasWidth / 2) / canvasWidth))};
}
/// The segments' and arrows' spacing for a picture of that size (about 60 across), as
/// npr-master --show-buffer, the desktop window and the wall's buffer tiles draw them.
inline int bufferViewSpacing(int width, int height) {
    return std::max(8, std::max(width, height) / 60);
}

} // namespace npr
