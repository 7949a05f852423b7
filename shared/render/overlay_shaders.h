// GLSL of the overlay (the interface on the canvas): one instanced quad per shape, each
// fragment shaded from its own canvas position (so tiles stay seamless, as in shaders.h) by
// the shape's signed distance, anti-aliased over one target pixel.
#pragma once

namespace npr::shaders {

inline constexpr const char* kOverlayCommon = R"(
struct Shape {
    vec4 p0;   // centre.xy, angle, kind
    vec4 p1;   // a, b, c, outline (labels: half width, half height)
    vec4 fill;
    vec4 line;
    vec4 from; // gradient ends, RYB
    vec4 to;
    vec4 uv;   // label: its cell in the atlas, u0 v0 u1 v1
};
layout(std430, binding = 0) readonly buffer Shapes { Shape shapes[]; };
)";

inline constexpr const char* kOverlayVertex = R"(
flat out int vShape;
void main() {
    Shape s = shapes[gl_InstanceID];
    int kind = int(s.p0.w);
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
    float pad = 2.0 / viewScale().x;
    vec2 halfSize;
    float angle = s.p0.z;
    if (kind == 0) halfSize = vec2(s.p1.x + pad);
    else if (kind == 1) { halfSize = vec2(s.p1.y + pad); angle = 0.0; }
    else if (kind == 4) halfSize = s.p1.xy;
    else halfSize = s.p1.xy + pad;
    vec2 local = corner * halfSize;
    float c = cos(angle), sn = sin(angle);
    gl_Position = toClip(s.p0.xy + vec2(c * local.x - sn * local.y, sn * local.x + c * local.y));
    vShape = gl_InstanceID;
}
)";

inline constexpr const char* kOverlayFragment = R"(
flat in int vShape;
layout(binding = 0) uniform sampler2D uAtlas;
uniform vec2 uAtlasSize;
out vec4 fragColour;
const float kTau = 6.28318530718;

vec3 rybToRgb(vec3 ryb) {
    // The Gossett and Chen cube, as shared/color/ryb.h.
    vec3 c000 = vec3(1.0), c100 = vec3(1.0, 0.0, 0.0), c010 = vec3(1.0, 1.0, 0.0), c110 = vec3(1.0, 0.5, 0.0);
    vec3 c001 = vec3(0.163, 0.373, 0.6), c101 = vec3(0.5, 0.0, 0.5), c011 = vec3(0.0, 0.66, 0.2), c111 = vec3(0.2, 0.094, 0.0);
    vec3 a = mix(c000, c100, ryb.x), b = mix(c010, c110, ryb.x), cc = mix(c001, c101, ryb.x), d = mix(c011, c111, ryb.x);
    return mix(mix(a, b, ryb.y), mix(cc, d, ryb.y), ryb.z);
}

void main() {
    Shape s = shapes[vShape];
    int kind = int(s.p0.w);
    vec2 d = fragmentCanvas() - s.p0.xy;
    float px = 1.0 / viewScale().x;
    float angle = kind == 1 ? 0.0 : s.p0.z;
    float c = cos(angle), sn = sin(angle);
    vec2 local = vec2(c * d.x + sn * d.y, c * d.y - sn * d.x);
    vec4 fill = s.fill;
    float dist;
    if (kind == 0) {
        dist = length(local) - s.p1.x;
    } else if (kind == 1) {
        float r = length(local);
        float rel = mod(atan(local.y, local.x) - s.p0.z, kTau);
        float sweep = s.p1.z;
        float ang = rel <= sweep ? -min(rel, sweep - rel) * r : min(rel - sweep, kTau - rel) * r;
        dist = max(max(s.p1.x - r, r - s.p1.y), ang);
    } else if (kind == 2 || kind == 3) {
        vec2 q = abs(local) - s.p1.xy + s.p1.z;
        dist = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0) - s.p1.z;
        if (kind == 3) fill = vec4(rybToRgb(mix(s.from.xyz, s.to.xyz, clamp(local.x / (2.0 * s.p1.x) + 0.5, 0.0, 1.0))), fill.a);
    } else {
        vec2 uv = clamp(local / (2.0 * s.p1.xy) + 0.5, 0.0, 1.0);
        vec2 at = mix(s.uv.xy, s.uv.zw, uv);
        // Texels per target pixel along the label's height picks the mip level.
        float texels = (s.uv.w - s.uv.y) * uAtlasSize.y / (2.0 * s.p1.y) * px;
        float a = textureLod(uAtlas, at, log2(max(texels, 1e-6))).r;
        fragColour = vec4(fill.rgb, 1.0) * fill.a * a;
        return;
    }
    float cover = clamp(0.5 - dist / px, 0.0, 1.0);
    vec4 colour = fill;
    if (s.p1.w > 0.0) colour = mix(fill, s.line, clamp((dist + s.p1.w) / px + 0.5, 0.0, 1.0));
    float a = colour.a * cover;
    fragColour = vec4(colour.rgb * a, a);
}
)";

} // namespace npr::shaders
