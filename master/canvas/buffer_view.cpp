// Buffer views on the CPU: maps, segment fields and arrows, with a legend for the maps.
#include "canvas/buffer_view.h"

#include "canvas/parameter_buffer.h"

#include "color/ryb.h"
#include "image/text_atlas.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace npr {

static_assert(kBufferViewCount == kShownBufferMax, "ParameterBuffer::shownBuffer names every view");

namespace {

constexpr glm::vec3 kPaper{0.92f, 0.92f, 0.90f};
constexpr glm::vec3 kInk{0.08f, 0.10f, 0.18f};

/// Five stops from dark blue through teal and green to yellow (after viridis): even steps of
/// lightness, readable by the colour-blind.
glm::vec3 legendColour(float t) {
    static constexpr std::array<glm::vec3, 5> stops = {glm::vec3{0.27f, 0.00f, 0.33f},
                                                       {0.23f, 0.32f, 0.55f},
                                                       {0.13f, 0.57f, 0.55f},
                                                       {0.37f, 0.79f, 0.38f},
                                                       {0.99f, 0.91f, 0.14f}};
    const float u = std::clamp(t, 0.0f, 1.0f) * 4.0f;
    const int i = std::min(3, int(u));
    return glm::mix(stops[size_t(i)], stops[size_t(i) + 1], u - float(i));
}

Image blank(int width, int height, glm::vec3 colour) {
    Image im;
    im.width = width, im.height = height, im.channels = 3;
    im.pixels.resize(size_t(width) * size_t(height) * 3);
    for (size_t i = 0; i < im.pixels.size(); i += 3)
        im.pixels[i] = colour.r, im.pixels[i + 1] = colour.g, im.pixels[i + 2] = colour.b;
    return im;
}

void blend(Image& im, int x, int y, glm::vec3 colour, float alpha) {
    if (x < 0 || y < 0 || x >= im.width || y >= im.height || alpha <= 0.0f)
        return;
    float* p = im.row(y) + size_t(x) * 3;
    for (int c = 0; c < 3; ++c)
        p[c] += std::min(alpha, 1.0f) * (colour[c] - p[c]);
}

/// A segment about 1.5 pixels wide, its edge smoothed over a pixel.
void segment(Image& im, glm::vec2 a, glm::vec2 b, glm::vec3 colour) {
    const int x0 = int(std::floor(std::min(a.x, b.x) - 2)),
              x1 = int(std::ceil(std::max(a.x, b.x) + 2));
    const int y0 = int(std::floor(std::min(a.y, b.y) - 2)),
              y1 = int(std::ceil(std::max(a.y, b.y) + 2));
    const glm::vec2 ab = b - a;
    const float len2 = std::max(glm::dot(ab, ab), 1e-6f);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
            const float t = std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f);
            const float d = glm::length(p - (a + t * ab));
            blend(im, x, y, colour, 1.25f - d);
        }
}

/// The cell under output pixel (x, y) of a `width` x `height` picture of the whole canvas.
size_t cellUnder(const BufferGeometry& g, int x, int y, int width, int height) {
    const int cx = std::min(g.width - 1, int((float(x) + 0.5f) * float(g.width) / float(width)));
    const int cy = std::min(g.height - 1, int((float(y) + 0.5f) * float(g.height) / float(height)));
    return size_t(cy) * size_t(g.width) + size_t(cx);
}

/// Two labels at the legend's ends, white on the map's own colours.
void legendLabels(Image& im, int barTop, int barHeight, const std::string& lo,
                  const std::string& hi) {
    const std::string labels[2] = {lo, hi};
    const TextAtlas atlas = buildTextAtlas(labels);
    if (atlas.entries.size() != 2)
        return; // no font: the bar alone
    const float scale = float(barHeight) * 0.8f / float(TextAtlas::kCellHeight);
    for (int k = 0; k < 2; ++k) {
        const TextAtlas::Entry& e = atlas.entries[size_t(k)];
        const int w = int(float(e.width) * scale), h = int(float(TextAtlas::kCellHeight) * scale);
        const int left = k == 0 ? barHeight / 2 : im.width - w - barHeight / 2;
        const int top = barTop + (barHeight - h) / 2;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const int ax = e.x + int(float(x) / scale), ay = e.y + int(float(y) / scale);
                const float c =
                    float(atlas.coverage[size_t(ay) * size_t(atlas.width) + size_t(ax)]) / 255.0f;
                blend(im, left + x, top + y, k == 0 ? glm::vec3(1.0f) : kInk, c);
            }
    }
}

std::string number(float v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", double(v));
    return text;
}

Image scalarMap(const ScalarBuffer& buffer, bool isSize, int width, int height) {
    const BufferGeometry& g = buffer.geometry();
    const auto cells = buffer.cells();
    float lo = 0.0f, hi = 1.0f;
    if (isSize) {
        const auto [mn, mx] = std::minmax_element(cells.begin(), cells.end());
        lo = *mn, hi = *mx;
    }
    const float span = hi - lo > 1e-6f ? hi - lo : 1.0f;
    Image im = blank(width, height, kPaper);
    const int bar = std::max(8, height / 16), barTop = height - bar;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float t = y >= barTop ? float(x) / float(std::max(1, width - 1))
                                        : (cells[cellUnder(g, x, y, width, height)] - lo) / span;
            const glm::vec3 c = legendColour(t);
            float* p = im.row(y) + size_t(x) * 3;
            p[0] = c.r, p[1] = c.g, p[2] = c.b;
        }
    legendLabels(im, barTop, bar, isSize ? number(lo) + " px" : "0",
                 isSize ? number(hi) + " px" : "1");
    return im;
}

/// Segments (or arrows) on a grid `spacing` apart: `vector(cell)` gives the direction and the
/// length as a fraction of the spacing.
template <class F>
Image vectorField(const BufferGeometry& g, int width, int height, int spacing, bool arrows,
                  F&& vector) {
    Image im = blank(width, height, kPaper);
    const float s = float(std::max(4, spacing));
    for (float cy = s * 0.5f; cy < float(height); cy += s)
        for (float cx = s * 0.5f; cx < float(width); cx += s) {
            glm::vec2 dir;
            float length = 0;
            vector(cellUnder(g, int(cx), int(cy), width, height), dir, length);
            if (length <= 0.02f)
                continue;
            const glm::vec2 c(cx, cy), half = dir * (0.45f * s * std::min(length, 1.0f));
            if (!arrows) {
                segment(im, c - half, c + half, kInk);
                continue;
            }
            const glm::vec2 tip = c + half, back = -glm::normalize(half) * (0.25f * s);
            const auto turn = [](glm::vec2 v, float a) {
                return glm::vec2(v.x * std::cos(a) - v.y * std::sin(a),
                                 v.x * std::sin(a) + v.y * std::cos(a));
            };
            segment(im, c - half, tip, kInk);
            segment(im, tip, tip + turn(back, 0.45f), kInk);
            segment(im, tip, tip + turn(back, -0.45f), kInk);
        }
    return im;
}

} // namespace

const char* toString(BufferView view) {
    switch (view) {
    case BufferView::Colour:
        return "colour";
    case BufferView::Size:
        return "size";
    case BufferView::Orientation:
        return "orientation";
    case BufferView::Shape:
        return "shape";
    case BufferView::Motion:
        return "motion";
    }
    return "colour";
}

bool bufferViewFrom(const std::string& name, BufferView& out) {
    for (int i = 0; i < kBufferViewCount; ++i)
        if (name == toString(BufferView(i)))
            return out = BufferView(i), true;
    if (name == "color")
        return out = BufferView::Colour, true;
    return false;
}

Image renderBufferView(const BufferStack& stack, BufferView view, int width, int height,
                       int spacing) {
    const BufferGeometry& g = stack.geometry();
    switch (view) {
    case BufferView::Size:
        return scalarMap(stack.size, true, width, height);
    case BufferView::Shape:
        return scalarMap(stack.shape, false, width, height);
    case BufferView::Orientation: {
        const auto cells = stack.orientation.cells();
        return vectorField(g, width, height, spacing, false, [&](size_t i, glm::vec2& d, float& l) {
            l = glm::length(cells[i]);
            d = l > 0.0f ? cells[i] / l : glm::vec2(1, 0);
        });
    }
    case BufferView::Motion: {
        const auto cells = stack.motion.cells();
        return vectorField(g, width, height, spacing, true, [&](size_t i, glm::vec2& d, float& l) {
            const glm::vec2 v = cells[i];
            const float m = glm::length(v);
            d = m > 0.0f ? v / m : glm::vec2(1, 0);
            l = 4.0f * m / (0.9f * float(std::max(4, spacing))); // 4x the step's pixels long
        });
    }
    case BufferView::Colour:
        break;
    }
    Image im = blank(width, height, kPaper);
    const auto cells = stack.colour.cells();
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec3 rgb =
                glm::clamp(rybToRgb(cells[cellUnder(g, x, y, width, height)]), 0.0f, 1.0f);
            float* p = im.row(y) + size_t(x) * 3;
            p[0] = rgb.r, p[1] = rgb.g, p[2] = rgb.b;
        }
    return im;
}

} // namespace npr
