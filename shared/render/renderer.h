// Renderer: draws layers of primitives with one instanced draw per primitive kind and layer, and
// each layer's lines (after its strokes, before its dots) with one more.
#pragma once

#include "image/image_io.h"
#include "image/texture.h"
#include "primitives/primitive.h"
#include "protocol/overlay.h"
#include "render/gpu_layer.h"

#include <glm/vec3.hpp>

#include <array>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace npr {

class OverlayRenderer;

struct RenderLayer {
    std::span<const Primitive> primitives; ///< z order (sorted by id)
    bool visible = true;
    float opacity = 1.0f; ///< multiplies every primitive's alpha (inactive layers are dimmed)
    std::span<const Line> lines = {}; ///< z order (sorted by id)
};

/// A layer already on the GPU (kept up to date from change sets by its owner).
struct GpuLayerRef {
    const GpuLayer* layer = nullptr;
    bool visible = true;
    float opacity = 1.0f;
};

/// The canvas rectangle drawn into the whole target, canvas pixels (a render node's tile).
struct RenderView {
    float x = 0, y = 0, width = 1, height = 1;
};

/// Needs a current OpenGL 4.5 core context (GlContext) for its whole life. Stroke textures
/// live in a mipmapped array (256x256, one channel), image primitives in an RGBA array; the
/// project's generated ones come first, user textures are appended by name.
class Renderer {
  public:
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Adds a stroke alpha texture (grey or RGBA: the first channel, or alpha when present, is
    /// used) and returns its texture index; resized to 256x256.
    int addStrokeTexture(const std::string& name, const Image& image);
    int addImageTexture(const std::string& name, const Image& image);
    /// Adds a texture as it is (a node's textures come normalised from the master, so every
    /// tile draws the same bytes); returns its index among its kind's.
    int addTexture(const Texture& texture);
    /// Puts a texture in place of the one at `index` of its kind (one that arrived after a
    /// placeholder stood in for it); false for an index out of range.
    bool replaceTexture(int index, const Texture& texture);
    const Texture* texture(TextureKind kind, int index) const;
    /// Reads `file` and adds it as a stroke or image texture; an unreadable file is named in
    /// the log and drawn as a plain square, so the indices of the textures after it stay the
    /// ones the master uses. Returns the index.
    int addTextureFile(const std::string& name, const std::filesystem::path& file, bool stroke);
    /// Index of a texture by name, or -1.
    int strokeTexture(const std::string& name) const;
    int imageTexture(const std::string& name) const;
    int strokeTextureCount() const { return int(strokes_.size()); }
    int imageTextureCount() const { return int(images_.size()); }

    /// A picture behind every layer, stretched over the canvas rectangle (0, 0, width, height);
    /// an empty image removes it. `asIs` keeps the picture's own pixels (a buffer view, read
    /// pixel for pixel), else it is resampled to 1024 square.
    void setBackgroundImage(const Image& image, float canvasWidth, float canvasHeight,
                            bool asIs = false);

    /// Clears to the background and draws the visible layers bottom to top: one instanced
    /// draw per kind and layer, from buffers that only receive what changed.
    void draw(std::span<const GpuLayerRef> layers, const RenderView& view, int targetWidth,
              int targetHeight, glm::vec3 background);
    /// The same for layers given as records (uploaded whole; headless renders and tests).
    void draw(std::span<const RenderLayer> layers, const RenderView& view, int targetWidth,
              int targetHeight, glm::vec3 background);
    /// The interface drawn over the layers by every draw from now on (an empty overlay: none).
    void setOverlay(const Overlay& overlay);
    /// Draws without the overlay (prints and exports show the painting only).
    void setOverlayShown(bool shown) { overlayShown_ = shown; }

    /// Waits until the GPU has finished every command so far (for timing).
    static void finish();
    /// Reads the current framebuffer back, rows top to bottom, RGBA in 0..1.
    static Image readPixels(int width, int height);

    /// How many primitive instances the last draw submitted (every kind of every visible
    /// layer; lines not counted): what a node's culling leaves the GPU to do.
    size_t submittedPrimitives() const { return submitted_; }

  private:
    void uploadTextures();

    struct ViewUniforms {
        int view = -1, target = -1, invHalfSpan = -1, margin = -1;
    };
    static ViewUniforms viewUniforms(unsigned program);
    struct Program {
        unsigned id = 0;
        ViewUniforms view;
        int uOpacity = -1, uStrokeCount = -1, uImageCount = -1;
    };
    std::array<Program, kPrimitiveKindCount> programs_{};
    Program lineProgram_;
    void drawLines(const GpuLayerRef& layer);
    unsigned vao_ = 0, lineVao_ = 0; ///< the lines read no attributes: an empty vertex array
    unsigned backgroundProgram_ = 0, backgroundTexture_ = 0;
    ViewUniforms backgroundView_;
    int uBackgroundRect_ = -1;
    int maxViewport_[2] = {16384, 16384};
    float backgroundWidth_ = 0, backgroundHeight_ = 0;
    std::vector<std::unique_ptr<GpuLayer>> scratchLayers_; ///< for draws of plain records
    unsigned strokeArray_ = 0, imageArray_ = 0;
    bool texturesDirty_ = true;
    std::vector<Texture> strokes_, images_;
    std::unique_ptr<OverlayRenderer> overlay_;
    bool overlayShown_ = true;
    size_t submitted_ = 0;
};

} // namespace npr
