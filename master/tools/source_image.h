// Loading a photograph (anything OpenImageIO reads) into a layer's buffers: its colours into
// the colour buffer, or what its structure says into orientation, size or shape
// (tools/image_guides.h).
#pragma once

#include "canvas/buffer_stack.h"

#include <cstdint>
#include <filesystem>
#include <string>

#include <glm/vec2.hpp>

namespace npr {

enum class SourceImageFit : uint8_t {
    Cover,   ///< keep the aspect ratio, crop the centre to fill the canvas
    Stretch, ///< stretch to the canvas
};

/// The buffer a picture goes into.
enum class ImageTarget : uint8_t { Colour, Orientation, Size, Shape };
inline constexpr int kImageTargetCount = 4;
const char* toString(ImageTarget target);
/// "colour" (or "color"), "orientation", "size", "shape"; false for anything else.
bool imageTargetFrom(const std::string& name, ImageTarget& out);

struct SourceImageOptions {
    float blurSigma = 0.0f; ///< Gaussian blur, standard deviation in canvas pixels; 0: none
    SourceImageFit fit = SourceImageFit::Cover;
    ImageTarget into = ImageTarget::Colour;
    float strength = 1.0f; ///< 0..1: how much of the picture is mixed into what the buffer holds
    /// Orientation, size, shape: the structure tensor's smoothing scale (sigma), canvas pixels.
    float tensorScale = 8.0f;
    /// Size: canvas pixels where the picture's detail is densest, and where it is flat.
    glm::vec2 sizeRange{8.0f, 48.0f};
};

/// Reads the image, fits it over the whole canvas at the buffer's resolution, optionally
/// blurs it, and writes every cell of the `into` buffer (all tiles dirty): colour as RYB,
/// the others from the luminance's structure tensor. Throws InputError naming the file when
/// it cannot be read; the buffers are then untouched.
void loadSourceImage(const std::filesystem::path& file, BufferStack& stack,
                     const SourceImageOptions& options = {});

} // namespace npr
