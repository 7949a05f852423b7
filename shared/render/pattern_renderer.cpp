// Set-up patterns.
#include "render/pattern_renderer.h"

#include "render/gl_program.h"
#include "render/shaders.h"

#include <epoxy/gl.h>

#include <algorithm>

namespace npr {

namespace {

constexpr const char* kPattern = R"(#version 450 core
uniform vec4 uView;
uniform vec2 uTarget;
uniform vec2 uCanvas;
uniform int uKind;
uniform float uLevel;
out vec4 fragColour;
float line(float coordinate, float spacing, float halfWidth) {
    float d = abs(coordinate - spacing * round(coordinate / spacing));
    return d <= halfWidth ? 1.0 : 0.0;
}
void main() {
    vec2 perPixel = uView.zw / uTarget;                      // canvas pixels per target pixel
    vec2 c = uView.xy + vec2(gl_FragCoord.x, uTarget.y - gl_FragCoord.y) * perPixel;
    vec3 colour = vec3(0.0);
    if (uKind == 0) {         // grid: every 100 canvas px, every 500 brighter, the canvas edge red
        float minor = max(line(c.x, 100.0, 0.75 * perPixel.x), line(c.y, 100.0, 0.75 * perPixel.y));
        float major = max(line(c.x, 500.0, 1.5 * perPixel.x), line(c.y, 500.0, 1.5 * perPixel.y));
        colour = vec3(0.55 * minor);
        colour = max(colour, vec3(major, major, 0.2 * major));
        vec2 edge = min(c, uCanvas - c);
        if (min(edge.x, edge.y) < 3.0 * max(perPixel.x, perPixel.y)) colour = vec3(1.0, 0.1, 0.1);
    } else if (uKind == 1) {  // ramps: smooth on top, 16 steps below
        float t = clamp(c.x / uCanvas.x, 0.0, 1.0);
        colour = vec3(c.y < 0.5 * uCanvas.y ? t : floor(t * 16.0) / 15.0);
    } else if (uKind == 2) {
        colour = vec3(1.0);
    } else {
        colour = vec3(uLevel);
    }
    fragColour = vec4(colour, 1.0);
}
)";

constexpr const char* kImage = R"(#version 450 core
uniform sampler2D uImage;
uniform vec2 uTarget;
out vec4 fragColour;
void main() {
    vec2 p = vec2(gl_FragCoord.x, uTarget.y - gl_FragCoord.y) / uTarget;
    ivec2 size = textureSize(uImage, 0);
    fragColour = vec4(texelFetch(uImage, min(ivec2(p * vec2(size)), size - 1), 0).rgb, 1.0);
}
)";

} // namespace

bool parsePattern(const std::string& text, Pattern& out, std::string& error) {
    if (text == "grid")
        out.kind = PatternKind::Grid;
    else if (text == "ramps")
        out.kind = PatternKind::Ramps;
    else if (text == "white")
        out.kind = PatternKind::White;
    else if (text.rfind("gray:", 0) == 0 || text.rfind("grey:", 0) == 0) {
        const std::string n = text.substr(5);
        if (n.empty() || n.size() > 3 || n.find_first_not_of("0123456789") != std::string::npos ||
            std::stoi(n) > 255) {
            error = "pattern \"" + text + "\": the grey level must be 0..255";
            return false;
        }
        out.kind = PatternKind::Gray;
        out.level = std::stoi(n);
    } else {
        error = "pattern \"" + text + "\" is not one of grid, ramps, white, gray:N";
        return false;
    }
    return true;
}

PatternRenderer::PatternRenderer() {
    program_ = buildProgram("set-up patterns", {{GL_VERTEX_SHADER, shaders::kFullscreenVertex},
                                                {GL_FRAGMENT_SHADER, kPattern}});
    imageProgram_ = buildProgram("raw picture", {{GL_VERTEX_SHADER, shaders::kFullscreenVertex},
                                                 {GL_FRAGMENT_SHADER, kImage}});
    glCreateVertexArrays(1, &vao_);
}

PatternRenderer::~PatternRenderer() {
    if (texture_)
        glDeleteTextures(1, &texture_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
    glDeleteProgram(imageProgram_);
}

void PatternRenderer::draw(const Pattern& p, const RenderView& view, float canvasWidth,
                           float canvasHeight, int w, int h) {
    glViewport(0, 0, w, h);
    glDisable(GL_BLEND);
    glUseProgram(program_);
    glBindVertexArray(vao_);
    glUniform4f(glGetUniformLocation(program_, "uView"), view.x, view.y, view.width, view.height);
    glUniform2f(glGetUniformLocation(program_, "uTarget"), float(w), float(h));
    glUniform2f(glGetUniformLocation(program_, "uCanvas"), canvasWidth, canvasHeight);
    glUniform1i(glGetUniformLocation(program_, "uKind"), int(p.kind));
    glUniform1f(glGetUniformLocation(program_, "uLevel"), float(p.level) / 255.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void PatternRenderer::drawImage(const Image& image, int w, int h) {
    if (image.width != textureWidth_ || image.height != textureHeight_) {
        if (texture_)
            glDeleteTextures(1, &texture_);
        glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
        glTextureStorage2D(texture_, 1, GL_RGBA32F, image.width, image.height);
        textureWidth_ = image.width, textureHeight_ = image.height;
    }
    std::vector<float> rgba(size_t(image.width) * size_t(image.height) * 4, 1.0f);
    for (size_t i = 0; i < size_t(image.width) * size_t(image.height); ++i)
        for (int c = 0; c < 3; ++c)
            rgba[i * 4 + size_t(c)] =
                image.pixels[i * size_t(image.channels) + size_t(std::min(c, image.channels - 1))];
    // Rows top first in memory; the texture's row 0 is read for the framebuffer's top.
    glTextureSubImage2D(texture_, 0, 0, 0, image.width, image.height, GL_RGBA, GL_FLOAT,
                        rgba.data());
    glViewport(0, 0, w, h);
    glDisable(GL_BLEND);
    glUseProgram(imageProgram_);
    glBindVertexArray(vao_);
    glBindTextureUnit(0, texture_);
    glUniform1i(glGetUniformLocation(imageProgram_, "uImage"), 0);
    glUniform2f(glGetUniformLocation(imageProgram_, "uTarget"), float(w), float(h));
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

} // namespace npr
