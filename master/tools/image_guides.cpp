// The structure tensor and the three buffers it guides.
#include "tools/image_guides.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace npr {

namespace {

/// A separable Gaussian over `channels` interleaved float fields (in place), clamped at the
/// edges: two passes of 2 r + 1 taps, where OpenImageIO's convolve would take (2 r + 1)^2.
void gaussian(std::vector<float>& field, int w, int h, int channels, float sigma) {
    if (!(sigma > 0.0f))
        return;
    const int r = std::max(1, int(std::ceil(3.0f * sigma)));
    std::vector<float> k(size_t(2 * r + 1));
    float sum = 0;
    for (int i = -r; i <= r; ++i)
        sum += k[size_t(i + r)] = std::exp(-0.5f * float(i * i) / (sigma * sigma));
    for (float& v : k)
        v /= sum;
    std::vector<float> tmp(field.size());
    const size_t c = size_t(channels);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) // rows into tmp
        for (int x = 0; x < w; ++x) {
            float acc[4] = {0, 0, 0, 0};
            for (int i = -r; i <= r; ++i) {
                const float* p =
                    &field[(size_t(y) * size_t(w) + size_t(std::clamp(x + i, 0, w - 1))) * c];
                for (size_t ch = 0; ch < c; ++ch)
                    acc[ch] += k[size_t(i + r)] * p[ch];
            }
            std::copy_n(acc, c, &tmp[(size_t(y) * size_t(w) + size_t(x)) * c]);
        }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) // columns back into field
        for (int x = 0; x < w; ++x) {
            float acc[4] = {0, 0, 0, 0};
            for (int i = -r; i <= r; ++i) {
                const float* p =
                    &tmp[(size_t(std::clamp(y + i, 0, h - 1)) * size_t(w) + size_t(x)) * c];
                for (size_t ch = 0; ch < c; ++ch)
                    acc[ch] += k[size_t(i + r)] * p[ch];
            }
            std::copy_n(acc, c, &field[(size_t(y) * size_t(w) + size_t(x)) * c]);
        }
}

/// Jxx, Jxy, Jyy per cell from central differences of the luminance.
std::vector<float> tensorOf(const Image& grey) {
    const int w = grey.width, h = grey.height, ch = grey.channels;
    const auto at = [&](int x, int y) {
        return grey.pixels[(size_t(std::clamp(y, 0, h - 1)) * size_t(w) +
                            size_t(std::clamp(x, 0, w - 1))) *
                           size_t(ch)];
    };
    std::vector<float> t(size_t(w) * size_t(h) * 3);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float gx = 0.5f * (at(x + 1, y) - at(x - 1, y));
            const float gy = 0.5f * (at(x, y + 1) - at(x, y - 1));
            float* p = &t[(size_t(y) * size_t(w) + size_t(x)) * 3];
            p[0] = gx * gx, p[1] = gx * gy, p[2] = gy * gy;
        }
    return t;
}

float percentile90(std::vector<float> values) {
    if (values.empty())
        return 0;
    const auto nth = values.begin() + std::ptrdiff_t(values.size() * 9 / 10);
    std::nth_element(values.begin(), nth, values.end());
    return *nth;
}

/// Calls `f(cell index, sample)` for every cell of a buffer of `width` x `height` cells laid
/// over the whole picture, in parallel.
template <class F> void forCells(const ImageStructure& s, int width, int height, F&& f) {
    const float sx = float(s.width) / float(width), sy = float(s.height) / float(height);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            f(size_t(y) * size_t(width) + size_t(x),
              sampleStructure(s, (float(x) + 0.5f) * sx, (float(y) + 0.5f) * sy));
}

} // namespace

ImageStructure imageStructure(const Image& grey, float sigma) {
    ImageStructure s;
    s.width = grey.width, s.height = grey.height;
    s.tensor = tensorOf(grey);
    // Smoothing the tensor is smoothing in doubled angles: (Jxx - Jyy, 2 Jxy) turns twice as
    // fast as the gradient, so a gradient and its opposite add up instead of cancelling.
    gaussian(s.tensor, grey.width, grey.height, 3, sigma);
    std::vector<float> energy(s.tensor.size() / 3);
    for (size_t i = 0; i < energy.size(); ++i)
        energy[i] = std::sqrt(std::max(s.tensor[i * 3] + s.tensor[i * 3 + 2], 0.0f));
    s.energy90 = percentile90(std::move(energy));
    s.flat = std::max(1e-3f * s.energy90, 0.05f / 255.0f);
    return s;
}

StructureSample sampleStructure(const ImageStructure& s, float x, float y) {
    const float fx = std::clamp(x - 0.5f, 0.0f, float(s.width - 1));
    const float fy = std::clamp(y - 0.5f, 0.0f, float(s.height - 1));
    const int x0 = int(fx), y0 = int(fy);
    const int x1 = std::min(x0 + 1, s.width - 1), y1 = std::min(y0 + 1, s.height - 1);
    const float ax = fx - float(x0), ay = fy - float(y0);
    const auto at = [&](int px, int py) {
        return &s.tensor[(size_t(py) * size_t(s.width) + size_t(px)) * 3];
    };
    const float *a = at(x0, y0), *b = at(x1, y0), *c = at(x0, y1), *d = at(x1, y1);
    float t[3];
    for (int k = 0; k < 3; ++k)
        t[k] = (1 - ay) * ((1 - ax) * a[k] + ax * b[k]) + ay * ((1 - ax) * c[k] + ax * d[k]);
    StructureSample out;
    const float trace = t[0] + t[2];
    out.energy = std::sqrt(std::max(trace, 0.0f));
    if (out.energy <= s.flat)
        return out;
    // The doubled-angle vector (Jxx - Jyy, 2 Jxy) and its length (the eigenvalues' gap).
    const float u = t[0] - t[2], v = 2.0f * t[1];
    const float gap = std::sqrt(u * u + v * v);
    out.coherence = std::min(gap / trace, 1.0f);
    if (gap <= 0.0f)
        return out;
    // The gradient's axis at half the doubled angle (cos and sin by the half-angle formulas);
    // the edges run a quarter turn from it.
    const float c2 = u / gap;
    const float cosA = std::sqrt(std::max(0.0f, 0.5f * (1.0f + c2)));
    const float sinA = std::copysign(std::sqrt(std::max(0.0f, 0.5f * (1.0f - c2))), v);
    out.axis = {-sinA, cosA};
    return out;
}

void writeOrientation(const ImageStructure& s, float strength, Vec2Buffer& orientation) {
    const BufferGeometry& g = orientation.geometry();
    orientation.beforeWrite(0, 0, g.width - 1, g.height - 1);
    auto cells = orientation.cells();
    forCells(s, g.width, g.height, [&](size_t i, const StructureSample& t) {
        if (t.energy <= s.flat)
            return; // no edge to follow: the buffer keeps its direction
        glm::vec2& o = cells[i];
        glm::vec2 axis = t.axis;
        // An axis has two directions; the buffer's vectors mix (tools blend them, and
        // `strength` below), so the one pointing the way the cell already points is taken:
        // opposite signs would cancel into a short vector of no direction.
        const bool none = glm::dot(o, o) < 1e-12f;
        if (none ? (axis.x < 0.0f || (axis.x == 0.0f && axis.y < 0.0f)) : glm::dot(o, axis) < 0.0f)
            axis = -axis;
        mixInto(o, axis, strength);
    });
    orientation.markAllDirty();
}

void writeSize(const ImageStructure& s, float strength, glm::vec2 range, ScalarBuffer& size) {
    // A picture flat nearly everywhere has no dense detail: its largest size throughout.
    const float reference = std::max(s.energy90, 20.0f * s.flat);
    const BufferGeometry& g = size.geometry();
    size.beforeWrite(0, 0, g.width - 1, g.height - 1);
    auto cells = size.cells();
    forCells(s, g.width, g.height, [&](size_t i, const StructureSample& t) {
        const float detail = std::clamp(t.energy / reference, 0.0f, 1.0f);
        mixInto(cells[i], range[1] - (range[1] - range[0]) * detail, strength);
    });
    size.markAllDirty();
}

void writeShape(const ImageStructure& s, float strength, ScalarBuffer& shape) {
    const BufferGeometry& g = shape.geometry();
    shape.beforeWrite(0, 0, g.width - 1, g.height - 1);
    auto cells = shape.cells();
    forCells(s, g.width, g.height,
             [&](size_t i, const StructureSample& t) { mixInto(cells[i], t.coherence, strength); });
    shape.markAllDirty();
}

} // namespace npr
