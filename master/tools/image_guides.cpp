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

} // namespace

ImageStructure imageStructure(const Image& grey, float sigmaCells) {
    ImageStructure s;
    s.width = grey.width, s.height = grey.height;
    std::vector<float> t = tensorOf(grey);
    // Smoothing the tensor is smoothing in doubled angles: (Jxx - Jyy, 2 Jxy) turns twice as
    // fast as the gradient, so a gradient and its opposite add up instead of cancelling.
    gaussian(t, grey.width, grey.height, 3, sigmaCells);
    const size_t n = size_t(grey.width) * size_t(grey.height);
    s.axis.resize(n), s.energy.resize(n), s.coherence.resize(n);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        const float xx = t[i * 3], xy = t[i * 3 + 1], yy = t[i * 3 + 2];
        const float trace = xx + yy, diff = std::sqrt((xx - yy) * (xx - yy) + 4.0f * xy * xy);
        // The gradient's axis is half the doubled angle; the edges run a quarter turn from it.
        const float across = 0.5f * std::atan2(2.0f * xy, xx - yy);
        s.axis[i] = {-std::sin(across), std::cos(across)};
        s.energy[i] = std::sqrt(std::max(trace, 0.0f));
        s.coherence[i] = trace > 0.0f ? diff / trace : 0.0f;
    }
    s.energy90 = percentile90(s.energy);
    // Cells whose energy is a thousandth of the picture's are flat: no axis, no coherence.
    const float flat = 1e-3f * s.energy90;
    for (size_t i = 0; i < n; ++i)
        if (s.energy[i] <= flat)
            s.coherence[i] = 0.0f;
    return s;
}

void writeOrientation(const ImageStructure& s, float strength, Vec2Buffer& orientation) {
    const float flat = 1e-3f * s.energy90;
    orientation.beforeWrite(0, 0, s.width - 1, s.height - 1);
    auto cells = orientation.cells();
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < cells.size(); ++i) {
        if (s.energy[i] <= flat)
            continue; // no edge to follow: the buffer keeps its direction
        glm::vec2& o = cells[i];
        glm::vec2 axis = s.axis[i];
        // An axis has two directions; the buffer's vectors mix (tools blend them, and
        // `strength` below), so the one pointing the way the cell already points is taken:
        // opposite signs would cancel into a short vector of no direction.
        const bool none = glm::dot(o, o) < 1e-12f;
        if (none ? (axis.x < 0.0f || (axis.x == 0.0f && axis.y < 0.0f)) : glm::dot(o, axis) < 0.0f)
            axis = -axis;
        mixInto(o, axis, strength);
    }
    orientation.markAllDirty();
}

void writeSize(const ImageStructure& s, float strength, glm::vec2 range, ScalarBuffer& size) {
    const float reference = s.energy90 > 0.0f ? s.energy90 : 1.0f;
    size.beforeWrite(0, 0, s.width - 1, s.height - 1);
    auto cells = size.cells();
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < cells.size(); ++i) {
        const float detail = std::clamp(s.energy[i] / reference, 0.0f, 1.0f);
        const float target = range[1] - (range[1] - range[0]) * detail;
        mixInto(cells[i], target, strength);
    }
    size.markAllDirty();
}

void writeShape(const ImageStructure& s, float strength, ScalarBuffer& shape) {
    shape.beforeWrite(0, 0, s.width - 1, s.height - 1);
    auto cells = shape.cells();
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < cells.size(); ++i)
        mixInto(cells[i], std::clamp(s.coherence[i], 0.0f, 1.0f), strength);
    shape.markAllDirty();
}

} // namespace npr
