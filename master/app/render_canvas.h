// Rendering a canvas's current state to an image headless (EGL), through the shared renderer.
#pragma once

#include "canvas/canvas.h"
#include "image/image_io.h"
#include "render/renderer.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace npr {

/// What the renderer draws for a canvas: each layer's records in z order, hidden layers
/// skipped, inactive layers dimmed when the parameter buffer says so.
class CanvasRenderScene {
  public:
    explicit CanvasRenderScene(const Canvas& canvas);
    std::span<const RenderLayer> layers() const { return layers_; }

  private:
    std::vector<std::vector<Primitive>> records_;
    std::vector<RenderLayer> layers_;
};

using NamedTextures = std::vector<std::pair<std::string, std::filesystem::path>>;

/// Gives the renderer the canvas's textures it does not have yet, and replaces any it holds
/// under an index that is another texture's now (the renderer makes the built-in ones itself;
/// the artists' ones follow in the library's order). Cheap when nothing changed: a hash
/// compared per texture.
void syncTextures(Renderer& renderer, const TextureLibrary& library);

/// Renders the whole canvas into a width x height image on a headless EGL context, with the
/// given user textures registered after the built-in ones (an unreadable one is logged by
/// name and replaced by a plain square so the indices after it stay right).
/// Throws GlError when no OpenGL 4.5 context can be had.
Image renderCanvasHeadless(const Canvas& canvas, int width, int height,
                           const NamedTextures& strokes = {}, const NamedTextures& images = {},
                           const std::filesystem::path& backgroundImage = {});

} // namespace npr
