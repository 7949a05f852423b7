// The vectorised batch sampler.
#include "canvas/batch_sampler.h"

#include "canvas/primitive_sampler.h"
#include "color/ryb.h"

#include <algorithm>

namespace npr {
namespace {

inline float clamp01(float v) {
    return std::min(std::max(v, 0.0f), 1.0f);
}

inline uint32_t quantise(float v) {
    return uint32_t(int(clamp01(v) * 255.0f + 0.5f));
}

/// The lanes of both entry points; inlined into each target clone so it compiles for each ISA.
template <bool Instant>
__attribute__((always_inline)) inline void
sampleLanes(const BufferStack& stack, const LayerDefaults& d, const Primitive* __restrict prims,
            uint32_t n, const SampledFields& out, const InstantFields* instant) {
    const BufferGeometry& g = stack.geometry();
    const float* __restrict col = &stack.colour.cells()[0].x;
    const float* __restrict siz = stack.size.cells().data();
    const float* __restrict ori = &stack.orientation.cells()[0].x;
    const float* __restrict shp = stack.shape.cells().data();
    float* __restrict outSize = out.size;
    float* __restrict outAngle = out.angle;
    float* __restrict outShape = out.shape;
    uint32_t* __restrict outRgba = out.rgba;
    const float scale = g.scale, maxU = float(g.width - 1), maxV = float(g.height - 1);
    const int w = g.width, lastX = g.width - 1, lastY = g.height - 1;
    const uint32_t alpha = quantise(d.opacity) << 24;
    const float sizeJitter = d.sizeJitter, angleJitter = d.angleJitter;
    using ryb_detail::kCorners;
    const float* __restrict er = stack.erase.cells().data();
    const float* __restrict mo = &stack.motion.cells()[0].x;
    float* __restrict outErase = Instant ? instant->erase : nullptr;
    float* __restrict outMx = Instant ? instant->motionX : nullptr;
    float* __restrict outMy = Instant ? instant->motionY : nullptr;

#pragma omp simd
    for (uint32_t i = 0; i < n; ++i) {
        const float u = std::min(std::max(prims[i].x * scale - 0.5f, 0.0f), maxU);
        const float v = std::min(std::max(prims[i].y * scale - 0.5f, 0.0f), maxV);
        const int x0 = int(u), y0 = int(v);
        const int x1 = std::min(x0 + 1, lastX), y1 = std::min(y0 + 1, lastY);
        const float fx = u - float(x0), fy = v - float(y0);
        const int i00 = y0 * w + x0, i10 = y0 * w + x1, i01 = y1 * w + x0, i11 = y1 * w + x1;
        const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                    w11 = fx * fy;

        const float r = clamp01(col[3 * i00] * w00 + col[3 * i10] * w10 + col[3 * i01] * w01 +
                                col[3 * i11] * w11);
        const float yl = clamp01(col[3 * i00 + 1] * w00 + col[3 * i10 + 1] * w10 +
                                 col[3 * i01 + 1] * w01 + col[3 * i11 + 1] * w11);
        const float b = clamp01(col[3 * i00 + 2] * w00 + col[3 * i10 + 2] * w10 +
                                col[3 * i01 + 2] * w01 + col[3 * i11 + 2] * w11);
        auto channel = [&](int c) {
            const float c00 = kCorners[0][c] + r * (kCorners[1][c] - kCorners[0][c]);
            const float c10 = kCorners[2][c] + r * (kCorners[3][c] - kCorners[2][c]);
            const float c01 = kCorners[4][c] + r * (kCorners[5][c] - kCorners[4][c]);
            const float c11 = kCorners[6][c] + r * (kCorners[7][c] - kCorners[6][c]);
            const float c0 = c00 + yl * (c10 - c00);
            const float c1 = c01 + yl * (c11 - c01);
            return c0 + b * (c1 - c0);
        };
        const float rgb[3] = {channel(0), channel(1), channel(2)};
        outRgba[i] = quantise(rgb[0]) | quantise(rgb[1]) << 8 | quantise(rgb[2]) << 16 | alpha;

        const float size = siz[i00] * w00 + siz[i10] * w10 + siz[i01] * w01 + siz[i11] * w11;
        outSize[i] = size * (1.0f + sizeJitter * idJitter(prims[i].id, 1));

        const float ox =
            ori[2 * i00] * w00 + ori[2 * i10] * w10 + ori[2 * i01] * w01 + ori[2 * i11] * w11;
        const float oy = ori[2 * i00 + 1] * w00 + ori[2 * i10 + 1] * w10 + ori[2 * i01 + 1] * w01 +
                         ori[2 * i11 + 1] * w11;
        const float angle = fastAtan2(oy, ox) + angleJitter * idJitter(prims[i].id, 2);
        outAngle[i] = ox * ox + oy * oy > 1e-12f ? angle : prims[i].angle;

        outShape[i] = clamp01(shp[i00] * w00 + shp[i10] * w10 + shp[i01] * w01 + shp[i11] * w11);
        if constexpr (Instant) {
            outErase[i] = er[i00] * w00 + er[i10] * w10 + er[i01] * w01 + er[i11] * w11;
            outMx[i] =
                mo[2 * i00] * w00 + mo[2 * i10] * w10 + mo[2 * i01] * w01 + mo[2 * i11] * w11;
            outMy[i] = mo[2 * i00 + 1] * w00 + mo[2 * i10 + 1] * w10 + mo[2 * i01 + 1] * w01 +
                       mo[2 * i11 + 1] * w11;
        }
    }
}

} // namespace

__attribute__((target_clones("avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out) {
    sampleLanes<false>(stack, d, prims, n, out, nullptr);
}

__attribute__((target_clones("avx2", "default"))) void
sampleBatch(const BufferStack& stack, const LayerDefaults& d, const Primitive* prims, uint32_t n,
            const SampledFields& out, const InstantFields& instant) {
    sampleLanes<true>(stack, d, prims, n, out, &instant);
}

} // namespace npr
