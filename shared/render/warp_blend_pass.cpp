// The warp-and-blend pass: one full-screen triangle per frame.
#include "render/warp_blend_pass.h"

#include "render/gl_program.h"
#include "render/headless_egl.h"
#include "render/shaders.h"

#include <epoxy/gl.h>

namespace npr {

namespace {

constexpr const char* kFragment = R"(#version 450 core
uniform sampler2D uTile;
uniform sampler2D uMap;
uniform sampler2D uAlpha;
uniform sampler2D uBeta;
uniform sampler2D uLut;
uniform vec2 uTarget;
uniform int uWarp;          // 0 identity, 1 homography, 2 per-pixel map
uniform mat3 uH;            // column-major in GLSL: built from the row-major array
uniform ivec2 uMapSize;
uniform bool uHasAlpha;
uniform bool uHasBeta;
uniform float uContentGamma;
uniform float uProjectorGamma;
uniform int uLutSize;
out vec4 fragColour;

bool finite(vec2 v) { return !any(isnan(v)) && !any(isinf(v)); }

void main() {
    vec2 p = vec2(gl_FragCoord.x, uTarget.y - gl_FragCoord.y) / uTarget; // framebuffer, y down
    vec2 uv = p;
    if (uWarp == 1) {
        vec3 q = uH * vec3(p, 1.0);
        uv = q.xy / q.z;
    } else if (uWarp == 2) {
        // At the map's own size, the pixel's value itself (filtering would spread the NaN of
        // unlit neighbours); at another size, interpolated.
        if (uMapSize == ivec2(uTarget)) uv = texelFetch(uMap, ivec2(int(gl_FragCoord.x), int(uTarget.y - gl_FragCoord.y)), 0).xy;
        else uv = texture(uMap, p).xy;
    }
    if (!finite(uv) || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) {
        fragColour = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec3 content = texture(uTile, vec2(uv.x, 1.0 - uv.y)).rgb; // the tile was drawn with its top up
    vec3 light = pow(max(content, vec3(0.0)), vec3(uContentGamma));
    float alpha = uHasAlpha ? texture(uAlpha, p).r : 1.0;
    float beta = uHasBeta ? texture(uBeta, p).r : 0.0;
    light = light * alpha * (1.0 - beta) + beta;
    vec3 signal;
    if (uLutSize > 1) {
        vec3 x = (clamp(light, 0.0, 1.0) * float(uLutSize - 1) + 0.5) / float(uLutSize);
        signal = vec3(texture(uLut, vec2(x.r, 0.5)).r, texture(uLut, vec2(x.g, 0.5)).g, texture(uLut, vec2(x.b, 0.5)).b);
    } else {
        signal = pow(clamp(light, 0.0, 1.0), vec3(1.0 / uProjectorGamma));
    }
    fragColour = vec4(signal, 1.0);
}
)";

unsigned floatTexture(unsigned old, int width, int height, GLenum format, GLenum internal,
                      const float* data, GLenum filter) {
    if (old)
        glDeleteTextures(1, &old);
    unsigned t = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &t);
    glTextureStorage2D(t, 1, internal, width, height);
    glTextureSubImage2D(t, 0, 0, 0, width, height, format, GL_FLOAT, data);
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, int(filter));
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, int(filter));
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return t;
}

} // namespace

WarpBlendPass::WarpBlendPass() {
    program_ = buildProgram("warp and blend pass", {{GL_VERTEX_SHADER, shaders::kFullscreenVertex},
                                                    {GL_FRAGMENT_SHADER, kFragment}});
    glCreateVertexArrays(1, &vao_);
}

WarpBlendPass::~WarpBlendPass() {
    for (unsigned t : {tile_, map_, alpha_, beta_, lut_})
        if (t)
            glDeleteTextures(1, &t);
    if (framebuffer_)
        glDeleteFramebuffers(1, &framebuffer_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
}

void WarpBlendPass::set(const PassCalibration& c) {
    warp_ = c.warp;
    homography_ = c.homography;
    contentGamma_ = c.contentGamma, projectorGamma_ = c.projectorGamma;
    if (c.warp == PassCalibration::Warp::Map) {
        if (c.mapWidth < 1 || c.mapHeight < 1 ||
            c.map.size() != size_t(c.mapWidth) * size_t(c.mapHeight) * 2)
            throw GlError("warp and blend pass: the warp map's size does not match its values");
        map_ =
            floatTexture(map_, c.mapWidth, c.mapHeight, GL_RG, GL_RG32F, c.map.data(), GL_LINEAR);
        mapSize_[0] = c.mapWidth, mapSize_[1] = c.mapHeight;
    }
    hasAlpha_ = !c.alpha.empty() && c.alpha.size() == size_t(c.alphaWidth) * size_t(c.alphaHeight);
    if (hasAlpha_)
        alpha_ = floatTexture(alpha_, c.alphaWidth, c.alphaHeight, GL_RED, GL_R32F, c.alpha.data(),
                              GL_LINEAR);
    hasBeta_ = !c.beta.empty() && c.beta.size() == size_t(c.betaWidth) * size_t(c.betaHeight);
    if (hasBeta_)
        beta_ = floatTexture(beta_, c.betaWidth, c.betaHeight, GL_RED, GL_R32F, c.beta.data(),
                             GL_LINEAR);
    lutSize_ = c.lutSize > 1 && c.encodeLut.size() == size_t(c.lutSize) * 3 ? c.lutSize : 0;
    if (lutSize_)
        lut_ = floatTexture(lut_, lutSize_, 1, GL_RGB, GL_RGB32F, c.encodeLut.data(), GL_LINEAR);
}

void WarpBlendPass::begin(int width, int height) {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_);
    if (width != tileWidth_ || height != tileHeight_) {
        if (tile_)
            glDeleteTextures(1, &tile_);
        if (!framebuffer_)
            glCreateFramebuffers(1, &framebuffer_);
        glCreateTextures(GL_TEXTURE_2D, 1, &tile_);
        glTextureStorage2D(tile_, 1, GL_RGBA8, width, height);
        glTextureParameteri(tile_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(tile_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(tile_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(tile_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, tile_, 0);
        if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw GlError("warp and blend pass: offscreen tile target incomplete");
        tileWidth_ = width, tileHeight_ = height;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
}

void WarpBlendPass::apply(int targetWidth, int targetHeight) {
    glBindFramebuffer(GL_FRAMEBUFFER, unsigned(previous_));
    glViewport(0, 0, targetWidth, targetHeight);
    glDisable(GL_BLEND);
    glUseProgram(program_);
    glBindVertexArray(vao_);
    glBindTextureUnit(0, tile_);
    glBindTextureUnit(1, map_);
    glBindTextureUnit(2, alpha_);
    glBindTextureUnit(3, beta_);
    glBindTextureUnit(4, lut_);
    const auto loc = [&](const char* name) { return glGetUniformLocation(program_, name); };
    glUniform1i(loc("uTile"), 0);
    glUniform1i(loc("uMap"), 1);
    glUniform1i(loc("uAlpha"), 2);
    glUniform1i(loc("uBeta"), 3);
    glUniform1i(loc("uLut"), 4);
    glUniform2f(loc("uTarget"), float(targetWidth), float(targetHeight));
    glUniform1i(loc("uWarp"), int(warp_));
    glUniformMatrix3fv(loc("uH"), 1, GL_TRUE, homography_.data()); // row-major in, transposed by GL
    glUniform2i(loc("uMapSize"), mapSize_[0], mapSize_[1]);
    glUniform1i(loc("uHasAlpha"), hasAlpha_);
    glUniform1i(loc("uHasBeta"), hasBeta_);
    glUniform1f(loc("uContentGamma"), contentGamma_);
    glUniform1f(loc("uProjectorGamma"), projectorGamma_);
    glUniform1i(loc("uLutSize"), lutSize_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

} // namespace npr
