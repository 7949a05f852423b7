// Renderer: shaders, instance buffers per kind, texture arrays, readback.
#include "render/renderer.h"

#include "core/error.h"

#include "image/builtin_textures.h"
#include "render/gl_program.h"
#include "render/headless_egl.h"
#include "render/overlay_renderer.h"
#include "render/primitive_layout.h"
#include "render/shaders.h"

#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace npr {
namespace {

constexpr int kStrokeSize = 256;
constexpr int kImageSize = 128;
/// Target pixels the viewport reaches beyond each edge of the target.
constexpr int kViewportMargin = 512;

void GLAPIENTRY onGlMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                            const GLchar* message, const void*) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION)
        return;
    if (type == GL_DEBUG_TYPE_ERROR)
        spdlog::error("OpenGL: {}", message);
    else
        spdlog::debug("OpenGL: {}", message);
}

/// The background picture resized to width x height (unless it is that size) and reduced to
/// 8-bit channels.
std::vector<uint8_t> toBytes(const Image& image, int width, int height, int channels) {
    const Image sized =
        image.width == width && image.height == height ? image : resizeImage(image, width, height);
    std::vector<uint8_t> out(size_t(width) * size_t(height) * size_t(channels));
    for (size_t i = 0; i < size_t(width) * size_t(height); ++i) {
        const float* px = &sized.pixels[i * size_t(sized.channels)];
        for (int c = 0; c < channels; ++c) {
            const float v = c < 3 ? (sized.channels >= 3 ? px[c] : px[0])
                                  : (sized.channels == 4 ? px[3] : 1.0f);
            out[i * size_t(channels) + size_t(c)] =
                uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
        }
    }
    return out;
}

} // namespace

int Renderer::addTextureFile(const std::string& name, const std::filesystem::path& file,
                             bool stroke) {
    Image image;
    try {
        image = readImage(file);
    } catch (const InputError& e) {
        spdlog::error(
            "{} texture \"{}\": {} (drawn as a plain square; the other textures are loaded)",
            stroke ? "stroke" : "image", name, e.what());
        image.width = image.height = 4;
        image.channels = 4;
        image.pixels.assign(64, 1.0f);
    }
    return stroke ? addStrokeTexture(name, image) : addImageTexture(name, image);
}

Renderer::ViewUniforms Renderer::viewUniforms(unsigned program) {
    return {glGetUniformLocation(program, "uView"), glGetUniformLocation(program, "uTarget"),
            glGetUniformLocation(program, "uInvHalfSpan"),
            glGetUniformLocation(program, "uMargin")};
}

Renderer::Renderer() {
    glEnable(GL_DEBUG_OUTPUT);
    glDebugMessageCallback(onGlMessage, nullptr);
    for (int kind = 0; kind < kPrimitiveKindCount; ++kind) {
        const std::string header = "#version 450 core\n#define KIND " + std::to_string(kind) + "\n";
        const std::string vsSource =
            header + "#define NPR_VERTEX\n" + shaders::kViewCommon + shaders::kPrimitiveVertex;
        const std::string fsSource = header + shaders::kViewCommon + shaders::kPrimitiveFragment;
        Program& p = programs_[size_t(kind)];
        p.id = buildProgram(std::string(toString(PrimitiveKind(kind))) + " program",
                            {{GL_VERTEX_SHADER, vsSource}, {GL_FRAGMENT_SHADER, fsSource}});
        p.view = viewUniforms(p.id);
        p.uOpacity = glGetUniformLocation(p.id, "uOpacity");
        p.uStrokeCount = glGetUniformLocation(p.id, "uStrokeCount");
        p.uImageCount = glGetUniformLocation(p.id, "uImageCount");
    }

    const std::string version = "#version 450 core\n";
    lineProgram_.id = buildProgram(
        "line program",
        {{GL_VERTEX_SHADER,
          version + "#define NPR_VERTEX\n" + shaders::kViewCommon + shaders::kLineVertex},
         {GL_FRAGMENT_SHADER, version + shaders::kViewCommon + shaders::kLineFragment}});
    lineProgram_.view = viewUniforms(lineProgram_.id);
    lineProgram_.uOpacity = glGetUniformLocation(lineProgram_.id, "uOpacity");
    lineProgram_.uStrokeCount = glGetUniformLocation(lineProgram_.id, "uStrokeCount");
    backgroundProgram_ = buildProgram(
        "background",
        {{GL_VERTEX_SHADER,
          version + "#define NPR_VERTEX\n" + shaders::kViewCommon + shaders::kBackgroundVertex},
         {GL_FRAGMENT_SHADER, version + shaders::kViewCommon + shaders::kBackgroundFragment}});
    backgroundView_ = viewUniforms(backgroundProgram_);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport_);
    uBackgroundRect_ = glGetUniformLocation(backgroundProgram_, "uRect");

    // One vertex array; each kind's instance buffer is bound to binding 0 before its draw.
    vao_ = createPrimitiveVertexArray();
    glCreateVertexArrays(1, &lineVao_);

    for (int i = 0; i < kBuiltinStrokeCount; ++i)
        addStrokeTexture("bristle-" + std::to_string(i + 1), makeBristleStroke(kStrokeSize, i));
    addImageTexture("leaf", makeImagePrimitive(kImageSize, 0));
    addImageTexture("teapot", makeImagePrimitive(kImageSize, 1));
}

Renderer::~Renderer() {
    scratchLayers_.clear();
    overlay_.reset();
    glDeleteVertexArrays(1, &vao_);
    glDeleteVertexArrays(1, &lineVao_);
    for (const Program& p : programs_)
        glDeleteProgram(p.id);
    glDeleteProgram(lineProgram_.id);
    glDeleteProgram(backgroundProgram_);
    if (backgroundTexture_)
        glDeleteTextures(1, &backgroundTexture_);
    if (strokeArray_)
        glDeleteTextures(1, &strokeArray_);
    if (imageArray_)
        glDeleteTextures(1, &imageArray_);
}

int Renderer::addStrokeTexture(const std::string& name, const Image& image) {
    return addTexture(makeTexture(image, TextureKind::Stroke, name));
}

int Renderer::addImageTexture(const std::string& name, const Image& image) {
    return addTexture(makeTexture(image, TextureKind::Image, name));
}

int Renderer::addTexture(const Texture& texture) {
    auto& list = texture.kind == TextureKind::Stroke ? strokes_ : images_;
    list.push_back(texture);
    texturesDirty_ = true;
    return int(list.size()) - 1;
}

bool Renderer::replaceTexture(int index, const Texture& texture) {
    auto& list = texture.kind == TextureKind::Stroke ? strokes_ : images_;
    if (index < 0 || size_t(index) >= list.size())
        return false;
    list[size_t(index)] = texture;
    texturesDirty_ = true;
    return true;
}

const Texture* Renderer::texture(TextureKind kind, int index) const {
    const auto& list = kind == TextureKind::Stroke ? strokes_ : images_;
    return index >= 0 && size_t(index) < list.size() ? &list[size_t(index)] : nullptr;
}

namespace {
int byName(const std::vector<Texture>& list, const std::string& name) {
    auto it =
        std::find_if(list.begin(), list.end(), [&](const Texture& t) { return t.name == name; });
    return it == list.end() ? -1 : int(it - list.begin());
}
} // namespace

int Renderer::strokeTexture(const std::string& name) const {
    return byName(strokes_, name);
}

int Renderer::imageTexture(const std::string& name) const {
    return byName(images_, name);
}

namespace {

/// A mipmapped texture array of side x side layers, one layer per texture.
unsigned makeTextureArray(const std::vector<Texture>& images, int side, int channels) {
    unsigned texture = 0;
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture);
    glTextureStorage3D(texture, int(std::log2(side)) + 1, channels == 1 ? GL_R8 : GL_RGBA8, side,
                       side, GLsizei(images.size()));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (size_t i = 0; i < images.size(); ++i) {
        glTextureSubImage3D(texture, 0, 0, 0, GLint(i), side, side, 1,
                            channels == 1 ? GL_RED : GL_RGBA, GL_UNSIGNED_BYTE,
                            images[i].pixels.data());
    }
    glGenerateTextureMipmap(texture);
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return texture;
}

} // namespace

void Renderer::setBackgroundImage(const Image& image, float canvasWidth, float canvasHeight,
                                  bool asIs) {
    if (backgroundTexture_)
        glDeleteTextures(1, &backgroundTexture_);
    backgroundTexture_ = 0;
    if (image.width <= 0 || image.height <= 0)
        return;
    // 1024 square is enough behind strokes (resampled by OpenImageIO, mipmapped by GL); a
    // picture meant to be read (a buffer's) keeps its own pixels.
    const int w = asIs ? image.width : 1024, h = asIs ? image.height : 1024;
    const auto bytes = toBytes(image, w, h, 4);
    glCreateTextures(GL_TEXTURE_2D, 1, &backgroundTexture_);
    glTextureStorage2D(backgroundTexture_, int(std::log2(std::max(w, h))) + 1, GL_RGBA8, w, h);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(backgroundTexture_, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    glGenerateTextureMipmap(backgroundTexture_);
    glTextureParameteri(backgroundTexture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(backgroundTexture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(backgroundTexture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    backgroundWidth_ = canvasWidth;
    backgroundHeight_ = canvasHeight;
}

void Renderer::uploadTextures() {
    // Immutable storage: a new texture is a new array. This happens when textures are
    // registered, not per frame.
    if (strokeArray_)
        glDeleteTextures(1, &strokeArray_);
    if (imageArray_)
        glDeleteTextures(1, &imageArray_);
    strokeArray_ = makeTextureArray(strokes_, kStrokeSize, 1);
    imageArray_ = makeTextureArray(images_, kImageSize, 4);
    texturesDirty_ = false;
}

void Renderer::draw(std::span<const RenderLayer> layers, const RenderView& view, int w, int h,
                    glm::vec3 background) {
    while (scratchLayers_.size() < layers.size())
        scratchLayers_.push_back(std::make_unique<GpuLayer>());
    std::vector<GpuLayerRef> refs;
    refs.reserve(layers.size());
    for (size_t i = 0; i < layers.size(); ++i) {
        if (layers[i].visible) {
            scratchLayers_[i]->reset(layers[i].primitives);
            scratchLayers_[i]->lines().reset(layers[i].lines);
            scratchLayers_[i]->flush();
        }
        refs.push_back({scratchLayers_[i].get(), layers[i].visible, layers[i].opacity});
    }
    draw(refs, view, w, h, background);
}

void Renderer::draw(std::span<const GpuLayerRef> layers, const RenderView& view, int w, int h,
                    glm::vec3 background) {
    if (texturesDirty_)
        uploadTextures();
    // A power-of-two viewport anchored at the target's top-left corner: see shaders.h for why
    // this makes tiles bit-exact crops of the whole canvas.
    // It reaches a margin beyond every edge so a primitive crossing the target's edge is not
    // clipped (clipping would move its vertices differently in different tiles).
    const int largest = std::max(w, h), limit = std::min(maxViewport_[0], maxViewport_[1]);
    int span = 1;
    while (span < largest + 2 * kViewportMargin && span < limit)
        span *= 2;
    span = std::min(span, limit);
    const int margin = std::clamp((span - largest) / 2, 0, kViewportMargin);
    glViewport(-margin, h - span + margin, span, span);
    const auto setView = [&](unsigned program, const ViewUniforms& u) {
        glProgramUniform4f(program, u.view, view.x, view.y, view.width, view.height);
        glProgramUniform2f(program, u.target, float(w), float(h));
        glProgramUniform1f(program, u.invHalfSpan, 2.0f / float(span));
        glProgramUniform1f(program, u.margin, float(margin));
    };
    glClearColor(background.x, background.y, background.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(vao_);
    if (backgroundTexture_) {
        glUseProgram(backgroundProgram_);
        setView(backgroundProgram_, backgroundView_);
        glUniform2f(uBackgroundRect_, backgroundWidth_, backgroundHeight_);
        glBindTextureUnit(0, backgroundTexture_);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    glBindTextureUnit(0, strokeArray_);
    glBindTextureUnit(1, imageArray_);
    setView(lineProgram_.id, lineProgram_.view);
    glProgramUniform1i(lineProgram_.id, lineProgram_.uStrokeCount, int(strokes_.size()));
    for (const Program& p : programs_) {
        setView(p.id, p.view);
        if (p.uStrokeCount >= 0)
            glProgramUniform1i(p.id, p.uStrokeCount, int(strokes_.size()));
        if (p.uImageCount >= 0)
            glProgramUniform1i(p.id, p.uImageCount, int(images_.size()));
    }
    constexpr PrimitiveKind kOrder[] = {PrimitiveKind::Mosaic, PrimitiveKind::Stroke,
                                        PrimitiveKind::Dot, PrimitiveKind::Image};
    submitted_ = 0;
    for (const GpuLayerRef& layer : layers) {
        if (!layer.visible || !layer.layer)
            continue;
        for (PrimitiveKind kind : kOrder) {
            if (kind == PrimitiveKind::Dot)
                drawLines(layer); // lines go over the strokes, under the dots
            const GpuLayer::KindView k = layer.layer->kind(kind);
            if (k.count == 0)
                continue;
            glVertexArrayVertexBuffer(vao_, 0, k.buffer, 0, sizeof(Primitive));
            const Program& program = programs_[size_t(kind)];
            glUseProgram(program.id);
            glUniform1f(program.uOpacity, layer.opacity);
            glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(k.count));
            submitted_ += size_t(k.count);
        }
    }
    glBindVertexArray(0);
    if (overlay_ && overlayShown_)
        overlay_->draw(view.x, view.y, view.width, view.height, w, h, span, margin);
}

void Renderer::drawLines(const GpuLayerRef& layer) {
    const GpuLines& lines = layer.layer->lines();
    if (lines.slots() == 0)
        return;
    glUseProgram(lineProgram_.id);
    glUniform1f(lineProgram_.uOpacity, layer.opacity);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, lines.buffer());
    glBindVertexArray(lineVao_);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(lines.slots() * kLineMaxPoints));
    glBindVertexArray(vao_);
}

void Renderer::setOverlay(const Overlay& overlay) {
    if (!overlay_) {
        if (overlay.shapes.empty())
            return;
        overlay_ = std::make_unique<OverlayRenderer>();
    }
    overlay_->set(overlay);
}

void Renderer::finish() {
    glFinish();
}

Image Renderer::readPixels(int w, int h) {
    std::vector<uint8_t> bytes(size_t(w) * size_t(h) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    Image image;
    image.width = w;
    image.height = h;
    image.channels = 4;
    image.pixels.resize(bytes.size());
    // OpenGL's rows run bottom to top; images run top to bottom.
    for (int y = 0; y < h; ++y) {
        const uint8_t* src = &bytes[size_t(h - 1 - y) * size_t(w) * 4];
        float* dst = image.row(y);
        for (int i = 0; i < w * 4; ++i)
            dst[i] = float(src[i]) / 255.0f;
    }
    return image;
}

} // namespace npr
