// FillRateProbe: a trivial instanced textured quad.
#include "render/fill_rate_probe.h"

#include "render/gl_program.h"
#include "render/primitive_layout.h"

#include <epoxy/gl.h>

#include <cstddef>
#include <string>
#include <vector>

namespace npr {
namespace {

constexpr const char* kVertex = R"(#version 450 core
layout(location = 0) in vec2 aPos;
layout(location = 1) in float aSize;
layout(location = 5) in uint aTexture;
uniform vec4 uView;
out vec2 vUv;
flat out uint vTexture;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vec2 p = aPos + (corner - 0.5) * aSize;
    gl_Position = vec4((p.x - uView.x) / uView.z * 2.0 - 1.0, 1.0 - (p.y - uView.y) / uView.w * 2.0, 0.0, 1.0);
    vUv = corner;
    vTexture = aTexture;
}
)";
constexpr const char* kFragment = R"(#version 450 core
in vec2 vUv;
flat in uint vTexture;
layout(binding = 0) uniform sampler2DArray uTexture;
out vec4 fragColour;
void main() {
    float a = texture(uTexture, vec3(vUv, float(vTexture & 3u))).r;
    fragColour = vec4(vec3(0.2) * a, a);
}
)";

} // namespace

FillRateProbe::FillRateProbe(int layers) {
    program_ = buildProgram("fill-rate probe",
                            {{GL_VERTEX_SHADER, kVertex}, {GL_FRAGMENT_SHADER, kFragment}});
    uView_ = glGetUniformLocation(program_, "uView");
    vao_ = createPrimitiveVertexArray(); // the renderer's layout: the same bytes per instance
    glCreateBuffers(1, &buffer_);
    // A mid-grey texture: its content does not change the cost.
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture_);
    glTextureStorage3D(texture_, 9, GL_R8, 256, 256, layers);
    std::vector<uint8_t> grey(256 * 256, 160);
    for (int l = 0; l < layers; ++l)
        glTextureSubImage3D(texture_, 0, 0, 0, l, 256, 256, 1, GL_RED, GL_UNSIGNED_BYTE,
                            grey.data());
    glGenerateTextureMipmap(texture_);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

FillRateProbe::~FillRateProbe() {
    glDeleteTextures(1, &texture_);
    glDeleteBuffers(1, &buffer_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteProgram(program_);
}

void FillRateProbe::setQuads(std::span<const Primitive> quads) {
    glNamedBufferData(buffer_, GLsizeiptr(quads.size_bytes()), quads.data(), GL_STATIC_DRAW);
    glVertexArrayVertexBuffer(vao_, 0, buffer_, 0, sizeof(Primitive));
    count_ = int(quads.size());
}

void FillRateProbe::draw(float canvasWidth, float canvasHeight, int w, int h) {
    glViewport(0, 0, w, h);
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(program_);
    glBindVertexArray(vao_);
    glBindTextureUnit(0, texture_);
    glUniform4f(uView_, 0, 0, canvasWidth, canvasHeight);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count_);
    glBindVertexArray(0);
}

void FillRateProbe::finish() {
    glFinish();
}

} // namespace npr
