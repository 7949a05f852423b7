// Buffer tools: each is one loop over the stencil's disc, specialised per tool.
#include "tools/dab.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace npr {
namespace {

/// Calls rowOp(y, dy, x0, x1) for each row of the disc clipped to the buffer, then marks the
/// touched cells dirty.
template <class T, class RowOp>
void forDiscRows(Buffer<T>& buffer, const Stencil& s, int cx, int cy, RowOp&& rowOp) {
    const int w = buffer.width(), h = buffer.height();
    const int y0 = std::max(cy - s.extent, 0), y1 = std::min(cy + s.extent, h - 1);
    buffer.beforeWrite(cx - s.extent, y0, cx + s.extent, y1);
    int minX = w, maxX = -1;
    for (int y = y0; y <= y1; ++y) {
        const int dy = y - cy;
        const auto span = s.rowSpan[size_t(dy + s.extent)];
        const int x0 = std::max(cx + span.first, 0), x1 = std::min(cx + span.second, w - 1);
        if (x0 > x1)
            continue;
        rowOp(y, dy, x0, x1);
        minX = std::min(minX, x0);
        maxX = std::max(maxX, x1);
    }
    if (maxX >= 0)
        buffer.markDirtyCells(minX, y0, maxX, y1);
}

/// Runs op(cell, weight, dx, dy) over every cell of the disc inside the buffer.
template <class T, class Op>
void forDisc(Buffer<T>& buffer, const Stencil& s, int cx, int cy, Op&& op) {
    const int side = 2 * s.extent + 1;
    forDiscRows(buffer, s, cx, cy, [&](int y, int dy, int x0, int x1) {
        T* row = buffer.row(y);
        const float* weights = &s.weights[size_t((dy + s.extent) * side + s.extent - cx)];
        for (int x = x0; x <= x1; ++x)
            op(row[x], weights[x], x - cx, dy);
    });
}

/// A colour dab as flat runs of floats: cell channels and their tripled weights side by side,
/// which vectorises without shuffles.
void colourDisc(RybBuffer& buffer, const Stencil& s, int cx, int cy, glm::vec3 target, float k) {
    const int side = 2 * s.extent + 1;
    // The target repeated along a row, so the inner loop has no modulo.
    thread_local std::vector<float> target3;
    target3.resize(size_t(side) * 3);
    for (int i = 0; i < side; ++i) {
        target3[size_t(3 * i)] = target.x;
        target3[size_t(3 * i + 1)] = target.y;
        target3[size_t(3 * i + 2)] = target.z;
    }
    forDiscRows(buffer, s, cx, cy, [&](int y, int dy, int x0, int x1) {
        float* __restrict cells = &buffer.row(y)[x0].x;
        const float* __restrict weights =
            &s.weights3[size_t(3 * ((dy + s.extent) * side + (x0 - cx + s.extent)))];
        const float* __restrict t = target3.data();
        const int n = 3 * (x1 - x0 + 1);
        for (int i = 0; i < n; ++i)
            cells[i] += (k * weights[i]) * (t[i] - cells[i]);
    });
}

glm::vec2 unitOr(glm::vec2 v, glm::vec2 fallback) {
    const float len2 = glm::dot(v, v);
    return len2 > 1e-12f ? v / std::sqrt(len2) : fallback;
}

} // namespace

// Cloned for AVX2 (chosen at run time): the per-cell blends vectorise twice as wide. Contraction
// is off project-wide, so both clones write the same bits.
__attribute__((target_clones("avx2", "default"))) void
applyDab(BufferStack& stack, const ToolSettings& t, const DabInput& in, StencilCache& stencils) {
    const BufferGeometry& g = stack.geometry();
    const Stencil& s = stencils.get(t.radius * g.scale, t.falloff);
    const int cx = int(std::floor(in.centre.x * g.scale));
    const int cy = int(std::floor(in.centre.y * g.scale));
    const float k = t.strength;

    switch (t.tool) {
    case ToolKind::Colour: {
        colourDisc(stack.colour, s, cx, cy, t.colour, k);
        break;
    }
    case ToolKind::Size: {
        const float amount = t.sizeAmount;
        auto clampSize = [](float v) { return std::clamp(v, 0.5f, 2048.0f); };
        if (t.sizeMode == SizeMode::Set)
            forDisc(stack.size, s, cx, cy,
                    [&](float& v, float w, int, int) { v = clampSize(v + k * w * (amount - v)); });
        else {
            const float sign = t.sizeMode == SizeMode::Grow ? 1.0f : -1.0f;
            forDisc(stack.size, s, cx, cy,
                    [&](float& v, float w, int, int) { v = clampSize(v + sign * k * w * amount); });
        }
        break;
    }
    case ToolKind::Orientation: {
        auto blend = [&](glm::vec2& o, float w, glm::vec2 target) { o += (k * w) * (target - o); };
        switch (t.orientationMode) {
        case OrientationMode::Follow: {
            if (glm::dot(in.direction, in.direction) < 1e-12f)
                return; // not moving: no direction
            const glm::vec2 d = unitOr(in.direction, {1, 0});
            forDisc(stack.orientation, s, cx, cy,
                    [&](glm::vec2& o, float w, int, int) { blend(o, w, d); });
            break;
        }
        case OrientationMode::Fixed: {
            const glm::vec2 d(std::cos(t.angle), std::sin(t.angle));
            forDisc(stack.orientation, s, cx, cy,
                    [&](glm::vec2& o, float w, int, int) { blend(o, w, d); });
            break;
        }
        case OrientationMode::Radial:
            forDisc(stack.orientation, s, cx, cy, [&](glm::vec2& o, float w, int dx, int dy) {
                if (dx || dy)
                    blend(o, w, unitOr({float(dx), float(dy)}, {1, 0}));
            });
            break;
        case OrientationMode::Circular:
            forDisc(stack.orientation, s, cx, cy, [&](glm::vec2& o, float w, int dx, int dy) {
                if (dx || dy)
                    blend(o, w, unitOr({float(-dy), float(dx)}, {1, 0}));
            });
            break;
        }
        break;
    }
    case ToolKind::Shape: {
        const float target = t.shapeTarget;
        forDisc(stack.shape, s, cx, cy,
                [&](float& v, float w, int, int) { v += k * w * (target - v); });
        break;
    }
    case ToolKind::Motion: {
        auto blend = [&](glm::vec2& m, float w, glm::vec2 target) { m += (k * w) * (target - m); };
        if (t.motionMode == MotionMode::Follow) {
            const glm::vec2 target = in.delta;
            if (glm::dot(target, target) < 1e-12f)
                return;
            forDisc(stack.motion, s, cx, cy,
                    [&](glm::vec2& m, float w, int, int) { blend(m, w, target); });
        } else {
            // Toward (attract) or away from (repel) the centre by motionStep pixels per step,
            // never past the centre.
            const float sign = t.motionMode == MotionMode::Attract ? -1.0f : 1.0f;
            const float cellPx = 1.0f / g.scale;
            forDisc(stack.motion, s, cx, cy, [&](glm::vec2& m, float w, int dx, int dy) {
                if (!dx && !dy)
                    return;
                const glm::vec2 off{float(dx), float(dy)};
                const float len = std::sqrt(glm::dot(off, off)); // cells
                const float step = sign < 0 ? std::min(t.motionStep, len * cellPx) : t.motionStep;
                blend(m, w, off * (sign * step / len));
            });
        }
        break;
    }
    case ToolKind::Eraser: {
        const float p = t.eraseProbability * k;
        forDisc(stack.erase, s, cx, cy,
                [&](float& e, float w, int, int) { e = std::max(e, p * w); });
        break;
    }
    case ToolKind::Create:
    case ToolKind::Line:
    case ToolKind::Capture:
        break;
    }
}

} // namespace npr
