// The bristle stroke and image primitive generators (CPU only; no GL here).
#include "image/builtin_textures.h"

#include "core/hash.h"

#include <algorithm>
#include <cmath>

namespace npr {
namespace {

float unit(uint64_t seed, uint64_t a, uint64_t b) {
    return hashUnit(seed, a, b);
}

/// Smooth 1D value noise in [0, 1).
float noise1(uint64_t seed, uint64_t channel, float x) {
    const float i = std::floor(x), f = x - i;
    const float a = unit(seed, channel, uint64_t(int64_t(i) + 1000000)),
                b = unit(seed, channel, uint64_t(int64_t(i) + 1000001));
    const float s = f * f * (3 - 2 * f);
    return a + (b - a) * s;
}

} // namespace

Image makeBristleStroke(int size, int variant) {
    Image img;
    img.width = img.height = size;
    img.channels = 1;
    img.pixels.assign(size_t(size) * size_t(size), 0.0f);
    const uint64_t seed = 0x5eed0000u + uint64_t(variant);
    const float dryness = 0.25f + 0.2f * float(variant % 3);
    const float curvature = (variant % 2 ? 1.0f : -0.6f) * 0.04f * float(size);
    const int bristles = 36 + 8 * (variant % 3);
    const float s = float(size);
    for (int b = 0; b < bristles; ++b) {
        const float lane = (float(b) + 0.5f) / float(bristles); // 0..1 across the stroke
        const float thickness = s * (0.006f + 0.01f * unit(seed, 1, uint64_t(b)));
        const float opacity = 0.55f + 0.45f * unit(seed, 2, uint64_t(b));
        const float x0 = s * (0.04f + 0.08f * unit(seed, 3, uint64_t(b)));
        const float x1 = s * (0.84f + 0.12f * unit(seed, 4, uint64_t(b)));
        for (int x = int(x0); x <= int(x1) && x < size; ++x) {
            const float t = (float(x) - x0) / (x1 - x0); // 0..1 along the stroke
            // The bundle narrows at both ends, most at the tail.
            const float taper =
                std::sin(3.14159265f * std::clamp(0.15f + 0.85f * t, 0.0f, 1.0f)) * 0.5f +
                0.5f * std::min(1.0f, t * 8.0f);
            const float yc = s * 0.5f + (lane - 0.5f) * s * 0.62f * taper +
                             curvature * std::sin(3.14159265f * t) +
                             s * 0.01f * (noise1(seed, 5 + uint64_t(b), t * 6.0f) - 0.5f);
            // Paint runs out toward the end: gaps open where the noise falls under the dryness.
            const float load = 1.0f - dryness * t * t;
            const float gap = noise1(seed, 100 + uint64_t(b), float(x) * 0.08f);
            if (gap > load)
                continue;
            const float a = opacity * std::min(1.0f, t * 12.0f) * (0.75f + 0.25f * load);
            const int y0 = std::max(0, int(yc - 3 * thickness)),
                      y1 = std::min(size - 1, int(yc + 3 * thickness));
            for (int y = y0; y <= y1; ++y) {
                const float d = (float(y) + 0.5f - yc) / thickness;
                float& px = img.pixels[size_t(y) * size_t(size) + size_t(x)];
                px = 1.0f - (1.0f - px) * (1.0f - a * std::exp(-0.5f * d * d));
            }
        }
    }
    return img;
}

Image makeImagePrimitive(int size, int which) {
    Image img;
    img.width = img.height = size;
    img.channels = 4;
    img.pixels.assign(size_t(size) * size_t(size) * 4, 0.0f);
    const float s = float(size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float u = (float(x) + 0.5f) / s * 2 - 1, v = (float(y) + 0.5f) / s * 2 - 1;
            float r = 0, g = 0, b = 0, a = 0;
            if (which == 0) {
                // A leaf: a lens along the diagonal with a midrib and side veins, and a stem.
                const float p = (u + v) * 0.7071f, q = (v - u) * 0.7071f;
                const float half = 0.42f * (1 - p * p);
                if (std::fabs(p) < 0.95f && std::fabs(q) < half) {
                    const float vein =
                        std::fabs(q) < 0.02f ||
                        std::fabs(std::fmod(p * 6 + std::fabs(q) * 5 + 10, 1.0f) - 0.5f) < 0.05f;
                    r = vein ? 0.55f : 0.25f + 0.15f * p;
                    g = vein ? 0.75f : 0.55f + 0.2f * (1 - std::fabs(q) / half);
                    b = vein ? 0.3f : 0.15f;
                    a = std::clamp((half - std::fabs(q)) * s * 0.5f, 0.0f, 1.0f);
                } else if (p > 0.9f && p < 1.25f && std::fabs(q) < 0.025f) {
                    r = 0.35f, g = 0.45f, b = 0.15f, a = 1;
                }
            } else {
                // A teapot: body, lid, knob, spout and handle, shaded from the upper left.
                const float body = (u * u) / 0.36f + ((v - 0.15f) * (v - 0.15f)) / 0.25f;
                const bool lid = std::fabs(u) < 0.35f && v > -0.48f && v < -0.3f;
                const bool knob = u * u + (v + 0.56f) * (v + 0.56f) < 0.006f;
                const bool spout =
                    u > 0.45f && u < 0.85f && std::fabs(v - 0.05f - (0.6f - u) * 0.9f) < 0.07f;
                const float hx = u + 0.68f, hy = v - 0.1f;
                const float ring = std::sqrt(hx * hx + hy * hy);
                const bool handle = u < -0.5f && ring > 0.18f && ring < 0.27f;
                if (body < 1 || lid || knob || spout || handle) {
                    const float light = std::clamp(0.75f - 0.35f * (u + v), 0.2f, 1.0f);
                    r = 0.85f * light, g = 0.85f * light, b = 0.9f * light, a = 1;
                }
            }
            float* px = &img.pixels[(size_t(y) * size_t(size) + size_t(x)) * 4];
            px[0] = r, px[1] = g, px[2] = b, px[3] = a;
        }
    return img;
}

} // namespace npr
