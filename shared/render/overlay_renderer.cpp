// OverlayRenderer: the overlay's shapes in a storage buffer, the labels in a mipmapped atlas.
#include "render/overlay_renderer.h"

#include "image/text_atlas.h"
#include "render/gl_program.h"
#include "render/overlay_shaders.h"
#include "render/shaders.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace npr {

namespace {
constexpr size_t kFloatsPerShape = 28;
}

OverlayRenderer::OverlayRenderer() {
    const std::string version = "#version 450 core\n";
    program_ = buildProgram(
        "overlay", {{GL_VERTEX_SHADER, version + "#define NPR_VERTEX\n" + shaders::kViewCommon +
                                           shaders::kOverlayCommon + shaders::kOverlayVertex},
                    {GL_FRAGMENT_SHADER, version + shaders::kViewCommon + shaders::kOverlayCommon +
                                             shaders::kOverlayFragment}});
    uView_ = glGetUniformLocation(program_, "uView");
    uTarget_ = glGetUniformLocation(program_, "uTarget");
    uInvHalfSpan_ = glGetUniformLocation(program_, "uInvHalfSpan");
    uMargin_ = glGetUniformLocation(program_, "uMargin");
    uAtlasSize_ = glGetUniformLocation(program_, "uAtlasSize");
    glCreateVertexArrays(1, &vao_);
}

OverlayRenderer::~OverlayRenderer() {
    if (buffer_)
        glDeleteBuffers(1, &buffer_);
    if (atlas_)
        glDeleteTextures(1, &atlas_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
}

void OverlayRenderer::set(const Overlay& overlay) {
    if (overlay.labels != labels_ || !atlas_) {
        labels_ = overlay.labels;
        const TextAtlas atlas = buildTextAtlas(labels_);
        atlasWidth_ = std::max(atlas.width, 1);
        atlasHeight_ = std::max(atlas.height, 1);
        if (atlas_)
            glDeleteTextures(1, &atlas_);
        glCreateTextures(GL_TEXTURE_2D, 1, &atlas_);
        const int levels =
            1 + int(std::floor(std::log2(float(std::max(atlasWidth_, atlasHeight_)))));
        glTextureStorage2D(atlas_, levels, GL_R8, atlasWidth_, atlasHeight_);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        if (!atlas.coverage.empty())
            glTextureSubImage2D(atlas_, 0, 0, 0, atlas.width, atlas.height, GL_RED,
                                GL_UNSIGNED_BYTE, atlas.coverage.data());
        glGenerateTextureMipmap(atlas_);
        glTextureParameteri(atlas_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(atlas_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(atlas_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(atlas_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        atlasUv_.clear();
        aspect_.clear();
        for (const TextAtlas::Entry& e : atlas.entries) {
            atlasUv_.insert(atlasUv_.end(),
                            {float(e.x) / float(atlasWidth_), float(e.y) / float(atlasHeight_),
                             float(e.x + e.width) / float(atlasWidth_),
                             float(e.y + TextAtlas::kCellHeight) / float(atlasHeight_)});
            aspect_.push_back(float(e.width) / float(TextAtlas::kCellHeight));
        }
    }
    staging_.assign(overlay.shapes.size() * kFloatsPerShape, 0.0f);
    const auto unpack = [](uint32_t rgba, float* out) {
        for (int i = 0; i < 4; ++i)
            out[i] = float((rgba >> (8 * i)) & 0xff) / 255.0f;
    };
    for (size_t i = 0; i < overlay.shapes.size(); ++i) {
        const OverlayShape& s = overlay.shapes[i];
        float* f = &staging_[i * kFloatsPerShape];
        f[0] = s.centre.x, f[1] = s.centre.y, f[2] = s.angle, f[3] = float(int(s.kind));
        f[4] = s.a, f[5] = s.b, f[6] = s.c, f[7] = s.outline;
        unpack(s.fill, f + 8);
        unpack(s.line, f + 12);
        f[16] = s.from.x, f[17] = s.from.y, f[18] = s.from.z;
        f[20] = s.to.x, f[21] = s.to.y, f[22] = s.to.z;
        if (s.kind == OverlayKind::Label) {
            // The label's cell keeps the font's proportions: b is the nominal text height.
            const size_t l = s.label < aspect_.size() ? s.label : 0;
            const float halfHeight =
                0.5f * s.b * float(TextAtlas::kCellHeight) / float(TextAtlas::kPixelHeight);
            f[4] = l < aspect_.size() ? halfHeight * aspect_[l] : 0.0f;
            f[5] = halfHeight;
            for (int k = 0; k < 4; ++k)
                f[24 + k] = l < aspect_.size() ? atlasUv_[l * 4 + size_t(k)] : 0.0f;
        }
    }
    count_ = overlay.shapes.size();
    if (count_ == 0)
        return;
    if (count_ > capacity_) {
        if (buffer_)
            glDeleteBuffers(1, &buffer_);
        capacity_ = std::max<size_t>(count_ * 2, 256);
        glCreateBuffers(1, &buffer_);
        glNamedBufferStorage(buffer_, GLsizeiptr(capacity_ * kFloatsPerShape * sizeof(float)),
                             nullptr, GL_DYNAMIC_STORAGE_BIT);
    }
    glNamedBufferSubData(buffer_, 0, GLsizeiptr(staging_.size() * sizeof(float)), staging_.data());
}

void OverlayRenderer::draw(float x, float y, float w, float h, int targetW, int targetH, int span,
                           int margin) {
    if (count_ == 0)
        return;
    glUseProgram(program_);
    glUniform4f(uView_, x, y, w, h);
    glUniform2f(uTarget_, float(targetW), float(targetH));
    glUniform1f(uInvHalfSpan_, 2.0f / float(span));
    glUniform1f(uMargin_, float(margin));
    glUniform2f(uAtlasSize_, float(atlasWidth_), float(atlasHeight_));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buffer_);
    glBindTextureUnit(0, atlas_);
    glBindVertexArray(vao_);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count_));
    glBindVertexArray(0);
}

} // namespace npr
