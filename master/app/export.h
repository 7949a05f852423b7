// Exporting the canvas at any resolution, for a print larger than the wall: the primitives are
// drawn again at the print's scale, in tiles of at most `tile` pixels (a GPU's framebuffer is
// limited; a print is not), and written to the file a band of rows at a time.
#pragma once

#include "app/render_canvas.h"

#include <filesystem>
#include <functional>

namespace npr {

struct ExportOptions {
    int width = 0, height = 0; ///< any size; 1..65536 each
    int tile = 4096;           ///< the largest piece drawn at once
    NamedTextures strokes, images;
    std::filesystem::path background;
};

/// Draws the canvas at `width` x `height` tile by tile; calls `band(y, rows, pixels)` for each
/// band of rows top to bottom (RGBA, 8 bits, width * 4 bytes a row). Throws GlError.
void renderTiled(const Canvas& canvas, const ExportOptions& options,
                 const std::function<void(int y, int rows, const uint8_t* pixels)>& band);

/// renderTiled into a file (PNG, TIFF, ... by extension), with progress in the log.
/// Throws InputError naming the file, GlError.
void exportCanvas(const Canvas& canvas, const std::filesystem::path& file,
                  const ExportOptions& options);

} // namespace npr
