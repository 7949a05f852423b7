// GLSL 4.50 sources of the primitive renderer.
#pragma once

namespace npr::shaders {

/// One triangle over the whole target (vertices 0..2 only), for full-screen passes.
inline constexpr const char* kFullscreenVertex = R"(#version 450 core
void main() {
    vec2 c = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(c * 2.0 - 1.0, 0.0, 1.0);
}
)";

/// Compiled once per primitive kind, with "#version 450 core" and "#define KIND n" in front:
/// each kind's program does only its own work per fragment.
///
/// Per instance: the 32-byte Primitive record. A quad from gl_VertexID, rotated by the angle,
/// sized by kind: strokes stretched by shape, dots squashed by shape, tiles and images square.
///
/// Tiles must be seamless: a tile drawn with its own view equals the same rectangle of a
/// full-canvas render, bit for bit. So nothing a fragment computes depends on where the
/// target starts: corners are snapped to 1/256 canvas pixel (the rasteriser's own grid) and
/// mapped through a power-of-two viewport, which keeps every step exact at unit scale; and
/// each fragment finds its texture coordinate and its derivatives from its own canvas position
/// and the primitive's flat attributes, not from interpolation or 2x2-quad differences.
inline constexpr const char* kViewCommon = R"(
uniform vec4 uView;          // the canvas rectangle drawn into the target
uniform vec2 uTarget;        // target size, pixels
uniform float uInvHalfSpan;  // 2 / the power-of-two viewport span
uniform float uMargin;       // how far the viewport reaches left of and above the target
vec2 viewScale() { return uTarget / uView.zw; }
#ifdef NPR_VERTEX
vec4 toClip(vec2 canvas) {
    vec2 c = (round(canvas * 256.0) / 256.0 - uView.xy) * viewScale() + uMargin;
    return vec4(c.x * uInvHalfSpan - 1.0, 1.0 - c.y * uInvHalfSpan, 0.0, 1.0);
}
#else
vec2 fragmentCanvas() {
    return uView.xy + vec2(gl_FragCoord.x, uTarget.y - gl_FragCoord.y) / viewScale();
}
#endif
)";

inline constexpr const char* kPrimitiveVertex = R"(
layout(location = 0) in vec2 aPos;
layout(location = 1) in float aSize;
layout(location = 2) in float aAngle;
layout(location = 3) in float aShape;
layout(location = 4) in vec4 aColour;
layout(location = 5) in uint aTexture;
uniform int uStrokeCount;
uniform int uImageCount;
uniform float uOpacity;
flat out vec2 vPos;
flat out vec4 vAxes;  // uv per canvas pixel along the quad's axes: cos and sin over its span
flat out vec4 vDuv;   // how uv changes per target pixel: d/dx in xy, d/dy in zw
flat out float vLod;  // the mip level those changes ask for (constant over a primitive)
flat out vec4 vColour;
flat out float vShape;
flat out float vLayer;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vec2 halfSize;
#if KIND == 0
    halfSize = vec2(0.5 * aSize, 0.5 * aSize / (1.0 + 3.0 * aShape));
#elif KIND == 1
    halfSize = vec2(0.5 * aSize, 0.5 * aSize * mix(0.35, 1.0, aShape));
#else
    halfSize = vec2(0.5 * aSize);
#endif
    halfSize = max(halfSize, vec2(1e-3));
    vec2 local = (corner * 2.0 - 1.0) * halfSize;
    float c = cos(aAngle), s = sin(aAngle);
    gl_Position = toClip(aPos + vec2(c * local.x - s * local.y, s * local.x + c * local.y));
    vPos = aPos;
    vAxes = vec4(c, s, c, s) * vec4(0.5 / halfSize.xx, 0.5 / halfSize.yy);
    vec2 step = 1.0 / viewScale();
    vDuv = vec4(vec2(c, -s) * step.x / (2.0 * halfSize), vec2(s, c) * step.y / (2.0 * halfSize));
#if KIND == 0
    const float texels = 256.0;
#else
    const float texels = 128.0;
#endif
    vLod = log2(max(max(length(vDuv.xy), length(vDuv.zw)) * texels, 1e-8));
    // The layer's opacity folded in here, once a primitive instead of once a fragment; a
    // stroke's colour premultiplied too, so its fragment is one multiply by the texture.
    float alpha = aColour.a * uOpacity;
#if KIND == 0
    vColour = vec4(aColour.rgb * alpha, alpha);
#else
    vColour = vec4(aColour.rgb, alpha);
#endif
    vShape = aShape;
#if KIND == 0
    vLayer = float(aTexture % uint(uStrokeCount));
#elif KIND == 3
    vLayer = float(aTexture % uint(uImageCount));
#else
    vLayer = 0.0;
#endif
}
)";

/// Premultiplied output, blended ONE, ONE_MINUS_SRC_ALPHA.
inline constexpr const char* kPrimitiveFragment = R"(
flat in vec2 vPos;
flat in vec4 vAxes;
flat in vec4 vDuv;
flat in float vLod;
flat in vec4 vColour;
flat in float vShape;
flat in float vLayer;
layout(binding = 0) uniform sampler2DArray uStrokes;
layout(binding = 1) uniform sampler2DArray uImages;
out vec4 fragColour;
void main() {
    // The fragment in the primitive's frame: uv 0..1 over the quad, and how uv changes from
    // one target pixel to the next (for filtering and anti-aliasing).
    vec2 d = fragmentCanvas() - vPos;
    vec2 vUv = vec2(vAxes.x * d.x + vAxes.y * d.y, vAxes.z * d.y - vAxes.w * d.x) + 0.5;
    vec2 dUvdx = vDuv.xy, dUvdy = vDuv.zw;
#if KIND == 0
    // Premultiplied in the vertex shader: a stroke's fragment is one multiply by its texture.
    fragColour = vColour * textureLod(uStrokes, vec3(vUv, vLayer), vLod).r;
#else
    vec4 colour;
#if KIND == 1
    {
        vec2 q = vUv * 2.0 - 1.0;
        float r = length(q);
        float w = (abs(dot(q, dUvdx)) + abs(dot(q, dUvdy))) * 2.0 / max(r, 1e-6);
        float soft = 0.15 + 1.5 * w;
        colour = vec4(vColour.rgb, vColour.a * (1.0 - smoothstep(1.0 - soft, 1.0, r)));
    }
#elif KIND == 2
    {
        const float grout = 0.07;
        float left = vUv.x - grout, right = 1.0 - grout - vUv.x;
        float top = vUv.y - grout, bottom = 1.0 - grout - vUv.y;
        float edge = min(min(left, right), min(top, bottom));
        bool alongX = min(left, right) <= min(top, bottom);
        float w = alongX ? abs(dUvdx.x) + abs(dUvdy.x) : abs(dUvdx.y) + abs(dUvdy.y);
        float bevel = mix(0.03, 0.22, vShape);
        float shade = 1.0;
        if (edge < bevel) {
            // Light from the upper left: those bevels bright, the others dark.
            float t = 1.0 - edge / bevel;
            shade = (min(left, top) <= min(right, bottom)) ? 1.0 + 0.35 * t : 1.0 - 0.35 * t;
        }
        float inside = clamp(edge / max(w, 1e-4) + 0.5, 0.0, 1.0);
        colour = vec4(clamp(vColour.rgb * shade, 0.0, 1.0), vColour.a * inside);
    }
#else
    {
        vec4 t = textureLod(uImages, vec3(vUv, vLayer), vLod);
        colour = vec4(t.rgb * mix(vec3(1.0), vColour.rgb, 0.6), t.a * vColour.a);
    }
#endif
    fragColour = vec4(colour.rgb * colour.a, colour.a);
#endif
}
)";

/// Lines (primitives/line.h): one instance per control point of every slot of 64 (GpuLines),
/// drawing the segment to the next point as a quad that covers the segment's share of the
/// ribbon. The share is cut by the bisectors at both ends (a mitred join with no overlap, so a
/// translucent line is even across its joins), and every fragment finds its place along and
/// across the segment from its own canvas position and the instance's flat values: tiles stay
/// bit-exact crops, as for the other kinds. Along the line the stroke texture is stretched
/// from the first point (u 0) to the last (u 1); across it, v runs over the width.
inline constexpr const char* kLineVertex = R"(
struct LineVertex { vec2 pos; float halfWidth; float u; uint rgba; uint texture; uint index; uint count; };
layout(std430, binding = 3) readonly buffer Lines { LineVertex points[]; };
uniform int uStrokeCount;
flat out vec2 vP0;
flat out vec2 vDir;
flat out vec4 vCut;   // the bisectors' directions at the start (xy) and the end (zw)
flat out vec4 vSeg;   // length, half widths at both ends, the mip level
flat out vec2 vU;     // u at both ends
flat out vec4 vC0;
flat out vec4 vC1;
flat out float vLayer;
vec2 unit(vec2 d, vec2 fallback) { float l = length(d); return l > 1e-6 ? d / l : fallback; }
void main() {
    int k = gl_InstanceID;
    LineVertex a = points[k];
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    if (a.index + 1u >= a.count) {  // the last point of a line, or an unused one: no segment
        gl_Position = vec4(2.0, 2.0, 0.0, 1.0);
        return;
    }
    LineVertex b = points[k + 1];
    LineVertex before = a.index > 0u ? points[k - 1] : a;
    LineVertex after = a.index + 2u < a.count ? points[k + 2] : b;
    vec2 d = b.pos - a.pos;
    float len = length(d);
    vec2 dir = unit(d, vec2(1.0, 0.0));
    vec2 dirBefore = a.index > 0u ? unit(a.pos - before.pos, dir) : dir;
    vec2 dirAfter = a.index + 2u < a.count ? unit(after.pos - b.pos, dir) : dir;
    vec2 cut0 = unit(dirBefore + dir, dir), cut1 = unit(dir + dirAfter, dir);
    // The quad: between the two cuts (each a pixel further out, so that a pixel on a shared cut
    // is drawn by both quads and kept by one), across the widest half width and a pixel.
    // A cut at a turn sharper than about 130 degrees is held at that slant, so no corner reaches
    // farther than 2.5 half widths from its point (lineBounds counts on it).
    vec2 across = vec2(-dir.y, dir.x);
    float h = max(a.halfWidth, b.halfWidth) + 1.0;
    float side = mix(-h, h, corner.y);
    float slant0 = clamp(dot(cut0, across) / max(dot(cut0, dir), 0.4), -2.29, 2.29);
    float slant1 = clamp(dot(cut1, across) / max(dot(cut1, dir), 0.4), -2.29, 2.29);
    float start = -side * slant0 - 1.0, end = len - side * slant1 + 1.0;
    if (end < start)
        start = end = 0.5 * (start + end);  // the cuts cross inside the ribbon: no bow tie
    vec2 p = a.pos + dir * (corner.x < 0.5 ? start : end) + across * side;
    gl_Position = toClip(p);
    vP0 = a.pos;
    vDir = dir;
    vCut = vec4(cut0, cut1);
    vec2 step = 1.0 / viewScale();
    float px = max(step.x, step.y);
    float du = abs(b.u - a.u) / max(len, 1e-6) * px;
    float dv = px / max(2.0 * max(a.halfWidth, b.halfWidth), 1e-6);
    vSeg = vec4(len, a.halfWidth, b.halfWidth, log2(max(max(du, dv) * 256.0, 1e-8)));
    vU = vec2(a.u, b.u);
    vC0 = unpackUnorm4x8(a.rgba);
    vC1 = unpackUnorm4x8(b.rgba);
    vLayer = float(a.texture % uint(uStrokeCount));
}
)";

/// Premultiplied, blended ONE, ONE_MINUS_SRC_ALPHA like the primitives.
inline constexpr const char* kLineFragment = R"(
flat in vec2 vP0;
flat in vec2 vDir;
flat in vec4 vCut;
flat in vec4 vSeg;
flat in vec2 vU;
flat in vec4 vC0;
flat in vec4 vC1;
flat in float vLayer;
uniform float uOpacity;
layout(binding = 0) uniform sampler2DArray uStrokes;
out vec4 fragColour;
void main() {
    vec2 q = fragmentCanvas() - vP0;
    float len = vSeg.x;
    // The segment's share: from the bisector at its start to the one at its end.
    if (dot(q, vCut.xy) < 0.0 || dot(q - vDir * len, vCut.zw) >= 0.0)
        discard;
    float along = dot(q, vDir), across = dot(q, vec2(-vDir.y, vDir.x));
    float t = clamp(along / max(len, 1e-6), 0.0, 1.0);
    float halfWidth = mix(vSeg.y, vSeg.z, t);
    vec2 step = 1.0 / viewScale();
    float px = max(step.x, step.y);
    float edge = clamp((halfWidth - abs(across)) / px + 0.5, 0.0, 1.0);
    if (edge <= 0.0 || halfWidth <= 0.0)
        discard;
    vec2 uv = vec2(mix(vU.x, vU.y, t), across / (2.0 * halfWidth) + 0.5);
    float a = textureLod(uStrokes, vec3(uv, vLayer), vSeg.w).r;
    vec4 colour = mix(vC0, vC1, t);
    colour.a *= a * edge * uOpacity;
    fragColour = vec4(colour.rgb * colour.a, colour.a);
}
)";

/// The background picture: one quad over the canvas rectangle, through the same view.
inline constexpr const char* kBackgroundVertex = R"(
uniform vec2 uRect;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    gl_Position = toClip(corner * uRect);
}
)";
inline constexpr const char* kBackgroundFragment = R"(
uniform vec2 uRect;
layout(binding = 0) uniform sampler2D uImage;
out vec4 fragColour;
void main() {
    vec2 step = 1.0 / viewScale();
    vec2 uv = fragmentCanvas() / uRect;
    vec4 t = textureGrad(uImage, uv, vec2(step.x / uRect.x, 0.0), vec2(0.0, step.y / uRect.y));
    fragColour = vec4(t.rgb * t.a, t.a);
}
)";

} // namespace npr::shaders
