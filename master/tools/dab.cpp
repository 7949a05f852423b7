// Buffer tools: each is one loop over the stencil's disc, specialised per tool.
#include "tools/dab.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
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

/// forDisc for a half buffer: each row's cells converted to floats (or glm::vec2), op run on
/// them as on a float buffer's, then each rounded back once (F16C's conversions where the CPU
/// has them).
template <class T, class Op>
void forDiscHalf(Buffer<T>& buffer, const Stencil& s, int cx, int cy, Op&& op) {
    using Value = typename CellValue<T>::type;
    constexpr int kHalves = int(sizeof(T) / sizeof(Half));
    const int side = 2 * s.extent + 1;
    thread_local std::vector<Value> values; // only grows: no allocation once warm
    values.resize(std::max(values.size(), size_t(side)));
    forDiscRows(buffer, s, cx, cy, [&](int y, int dy, int x0, int x1) {
        const size_t n = size_t(x1 - x0 + 1) * kHalves;
        uint16_t* bits = halfBits(buffer.row(y) + x0);
        Value* cells = values.data(); // a local: the loop does not reload the vector's pointer
        float* floats = reinterpret_cast<float*>(cells);
        halvesToFloats(bits, floats, n);
        const float* weights = &s.weights[size_t((dy + s.extent) * side + s.extent - cx)];
        for (int x = x0; x <= x1; ++x)
            op(cells[x - x0], weights[x], x - cx, dy);
        floatsToHalves(floats, bits, n);
    });
}

/// Runs op(cell, weight, dx, dy) over every cell of the disc inside the buffer (a half
/// buffer's cells as floats, forDiscHalf).
template <class T, class Op>
void forDisc(Buffer<T>& buffer, const Stencil& s, int cx, int cy, Op&& op) {
    if constexpr (!std::is_same_v<typename CellValue<T>::type, T>) {
        forDiscHalf(buffer, s, cx, cy, op);
    } else {
        const int side = 2 * s.extent + 1;
        forDiscRows(buffer, s, cx, cy, [&](int y, int dy, int x0, int x1) {
            T* row = buffer.row(y);
            const float* weights = &s.weights[size_t((dy + s.extent) * side + s.extent - cx)];
            for (int x = x0; x <= x1; ++x)
                op(row[x], weights[x], x - cx, dy);
        });
    }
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

/// The cells of a buffer as flat floats: C floats a cell (1 size and shape, 2 orientation,
/// 3 colour), so one loop serves every buffer.
template <class T> constexpr int kChannels = int(sizeof(T) / sizeof(float));
template <class T> float* floatsOf(Buffer<T>& b, int y) {
    return reinterpret_cast<float*>(b.row(y));
}

// The processing tools' inner loops, over flat runs of floats. They are functions of their own
// (restrict on parameters, which GCC honours) cloned for AVX2 as applyDab is: applyDab's clones
// do not reach them, they are not inlined into it.

/// out[j] = v[j - C] + v[j] + v[j + C]: each cell with its left and right neighbours.
__attribute__((target_clones("avx2", "default"))) void
sumOfNeighbours(const float* __restrict v, float* __restrict out, int m, int C) {
    for (int j = 0; j < m; ++j)
        out[j] = v[j - C] + v[j] + v[j + C];
}

/// o = clamp(o + w[j] k (target - o)) with target = self o + sign mean, the mean of the 3x3
/// box whose row sums are a[j], b[j] and c[j]: blur (self 0, sign 1) or sharpen (self 2,
/// sign -1) as one blend, no branch in the loop.
__attribute__((target_clones("avx2", "default"))) void
blendTowardBox(float* __restrict o, const float* __restrict a, const float* __restrict b,
               const float* __restrict c, const float* __restrict w, int m, float k, float self,
               float sign, float lo, float hi) {
    for (int j = 0; j < m; ++j) {
        const float mean = (a[j] + b[j] + c[j]) * (1.0f / 9.0f);
        const float target = self * o[j] + sign * mean;
        const float v = o[j] + k * w[j] * (target - o[j]);
        o[j] = std::min(std::max(v, lo), hi);
    }
}

/// o = clamp(o + w[j] k (target - o)) with target bilinear between two source rows (their
/// cell j and the next, C floats on).
__attribute__((target_clones("avx2", "default"))) void
blendTowardBilinear(float* __restrict o, const float* __restrict r0, const float* __restrict r1,
                    const float* __restrict w, int m, int C, float k, float ax, float ay, float lo,
                    float hi) {
    for (int j = 0; j < m; ++j) {
        const float target = (1 - ay) * ((1 - ax) * r0[j] + ax * r0[j + C]) +
                             ay * ((1 - ax) * r1[j] + ax * r1[j + C]);
        const float v = o[j] + k * w[j] * (target - o[j]);
        o[j] = std::min(std::max(v, lo), hi);
    }
}

/// The stencil's weights for row dy from cell x0 on, one a float: tripled for colour
/// (weights3), as they are for one float a cell, doubled here for orientation.
template <int C> const float* floatWeights(const Stencil& s, int dy, int x0, int cx, int cells) {
    const size_t at = size_t((dy + s.extent) * (2 * s.extent + 1) + (x0 - cx + s.extent));
    if constexpr (C == 3)
        return &s.weights3[3 * at];
    else if constexpr (C == 1)
        return &s.weights[at];
    thread_local std::vector<float> doubled;
    doubled.resize(size_t(cells) * C);
    for (int i = 0; i < cells; ++i)
        for (int ch = 0; ch < C; ++ch)
            doubled[size_t(i * C + ch)] = s.weights[at + size_t(i)];
    return doubled.data();
}

/// Blur (toward the 3x3 mean) or sharpen (away from it) under the disc, in place. Each row's
/// sums of three neighbours, taken before the row is written, are kept in a ring of three, so
/// each cell is read and written once and every mean is of values as they were. Values stay
/// within [lo, hi].
template <class T>
void boxProcess(Buffer<T>& buffer, const Stencil& s, int cx, int cy, bool sharpen, float k,
                float lo, float hi) {
    constexpr int C = kChannels<T>;
    const int W = buffer.width(), H = buffer.height(), e = s.extent;
    const int y0 = std::max(cy - e, 0), y1 = std::min(cy + e, H - 1);
    const int sx0 = std::max(cx - e, 0), sx1 = std::min(cx + e, W - 1);
    if (y0 > y1 || sx0 > sx1)
        return;
    const size_t n = size_t(sx1 - sx0 + 1) * C;
    thread_local std::vector<float> ring;
    ring.resize(3 * n);
    const auto slot = [&](int y) { return &ring[size_t((y % 3 + 3) % 3) * n]; };
    const auto spanOf = [&](int y) { // the disc's cells on row y, or x0 > x1
        const int dy = std::clamp(y - cy, -e, e);
        const auto span = s.rowSpan[size_t(dy + e)];
        return std::pair{std::max(cx + span.first, 0), std::min(cx + span.second, W - 1)};
    };
    // Row sums of buffer row y (its edge repeated) over the cells rows y - 1 .. y + 1 need.
    const auto keep = [&](int y) {
        const auto [a0, a1] = spanOf(y - 1);
        const auto [b0, b1] = spanOf(y);
        const auto [c0, c1] = spanOf(y + 1);
        const int x0 = std::min({a0, b0, c0}), x1 = std::max({a1, b1, c1});
        if (x0 > x1)
            return;
        const float* v = floatsOf(buffer, std::clamp(y, 0, H - 1));
        float* out = slot(y) + size_t(x0 - sx0) * C;
        const int i0 = std::max(x0, 1), i1 = std::min(x1, W - 2); // cells with two neighbours
        if (i0 <= i1)
            sumOfNeighbours(v + size_t(i0) * C, out + size_t(i0 - x0) * C, (i1 - i0 + 1) * C, C);
        for (int x : {x0, x1}) // the buffer's edge cells count themselves twice
            if (x == 0 || x == W - 1)
                for (int ch = 0; ch < C; ++ch)
                    out[size_t(x - x0) * C + size_t(ch)] =
                        v[size_t(std::max(x - 1, 0)) * C + size_t(ch)] +
                        v[size_t(x) * C + size_t(ch)] +
                        v[size_t(std::min(x + 1, W - 1)) * C + size_t(ch)];
    };
    // Sharpen: 2 was - mean, blur: mean.
    const float self = sharpen ? 2.0f : 0.0f, sign = sharpen ? -1.0f : 1.0f;
    buffer.beforeWrite(cx - e, y0, cx + e, y1);
    keep(y0 - 1), keep(y0);
    int minX = W, maxX = -1;
    for (int y = y0; y <= y1; ++y) {
        keep(y + 1); // not written yet: this loop writes row y only
        const auto [x0, x1] = spanOf(y);
        if (x0 > x1)
            continue;
        const size_t at = size_t(x0 - sx0) * C;
        blendTowardBox(floatsOf(buffer, y) + size_t(x0) * C, slot(y - 1) + at, slot(y) + at,
                       slot(y + 1) + at, floatWeights<C>(s, y - cy, x0, cx, x1 - x0 + 1),
                       (x1 - x0 + 1) * C, k, self, sign, lo, hi);
        minX = std::min(minX, x0), maxX = std::max(maxX, x1);
    }
    if (maxX >= 0)
        buffer.markDirtyCells(minX, y0, maxX, y1);
}

/// Smear: each cell under the disc toward the value `drag` cells upstream (bilinear), in
/// place. Rows are visited against the drag, and each row's sources are copied (edges
/// repeated) before the row is written, so every cell read is as it was: upstream of the
/// cell written, or the cell itself (then with weight 0 when the drag is whole cells).
template <class T>
void smearProcess(Buffer<T>& buffer, const Stencil& s, int cx, int cy, glm::vec2 drag, float k,
                  float lo, float hi) {
    constexpr int C = kChannels<T>;
    const int W = buffer.width(), H = buffer.height(), e = s.extent;
    const int y0 = std::max(cy - e, 0), y1 = std::min(cy + e, H - 1);
    if (y0 > y1)
        return;
    buffer.beforeWrite(cx - e, y0, cx + e, y1);
    const int ix = int(std::floor(-drag.x)), iy = int(std::floor(-drag.y));
    const float ax = -drag.x - float(ix), ay = -drag.y - float(iy);
    const int stepY = drag.y >= 0 ? -1 : 1;
    thread_local std::vector<float> src0, src1;
    // Cells x + ix .. x + ix + 1 of row r for x in [x0, x1], clamped to the buffer.
    // The sources of row y's cells x0..x1 on row r: in the buffer itself when they are inside it
    // and on another row (not written while row y is), else a copy.
    const auto source = [&](std::vector<float>& out, int r, int y, int x0, int x1) {
        const float* row = floatsOf(buffer, std::clamp(r, 0, H - 1));
        const int from = x0 + ix, to = x1 + 1 + ix; // cells wanted, maybe past the edges
        if (r != y && r >= 0 && r < H && from >= 0 && to < W)
            return static_cast<const float*>(row + size_t(from) * C);
        out.resize(size_t(to - from + 1) * C);
        float* o = out.data();
        int x = from;
        for (; x <= to && x < 0; ++x) // left of the buffer: its first cell
            o = std::copy_n(row, C, o);
        if (x <= to && x < W) { // the run inside the buffer in one copy
            const int last = std::min(to, W - 1);
            o = std::copy_n(row + size_t(x) * C, size_t(last - x + 1) * C, o);
            x = last + 1;
        }
        for (; x <= to; ++x) // right of it: its last cell
            o = std::copy_n(row + size_t(W - 1) * C, C, o);
        return static_cast<const float*>(out.data());
    };
    int minX = W, maxX = -1;
    for (int y = stepY < 0 ? y1 : y0; y >= y0 && y <= y1; y += stepY) {
        const int dy = y - cy;
        const auto span = s.rowSpan[size_t(dy + e)];
        const int x0 = std::max(cx + span.first, 0), x1 = std::min(cx + span.second, W - 1);
        if (x0 > x1)
            continue;
        const float* r0 = source(src0, y + iy, y, x0, x1);
        const float* r1 = source(src1, y + iy + 1, y, x0, x1);
        blendTowardBilinear(floatsOf(buffer, y) + size_t(x0) * C, r0, r1,
                            floatWeights<C>(s, dy, x0, cx, x1 - x0 + 1), (x1 - x0 + 1) * C, C, k,
                            ax, ay, lo, hi);
        minX = std::min(minX, x0), maxX = std::max(maxX, x1);
    }
    if (maxX >= 0)
        buffer.markDirtyCells(minX, y0, maxX, y1);
}

template <class T>
void processDisc(Buffer<T>& buffer, const Stencil& s, int cx, int cy, ToolKind tool, float k,
                 glm::vec2 drag, float lo, float hi) {
    if (tool == ToolKind::Smear)
        smearProcess(buffer, s, cx, cy, drag, k, lo, hi);
    else
        boxProcess(buffer, s, cx, cy, tool == ToolKind::Sharpen, k, lo, hi);
}

/// The processing tools over the buffer(s) `t.buffer` names; false when they painted nothing.
bool processDab(BufferStack& stack, const ToolSettings& t, const Stencil& s, int cx, int cy,
                float k, glm::vec2 drag) {
    if (t.tool == ToolKind::Smear && glm::dot(drag, drag) < 1e-12f)
        return false; // a finger that does not move drags nothing
    const ProcessBuffer b = t.buffer;
    const bool all = b == ProcessBuffer::All;
    const float big = std::numeric_limits<float>::max();
    if (all || b == ProcessBuffer::Colour)
        processDisc(stack.colour, s, cx, cy, t.tool, k, drag, 0.0f, 1.0f);
    if (all || b == ProcessBuffer::Size)
        processDisc(stack.size, s, cx, cy, t.tool, k, drag, 0.5f, 2048.0f);
    if (all || b == ProcessBuffer::Orientation)
        processDisc(stack.orientation, s, cx, cy, t.tool, k, drag, -big, big);
    if (all || b == ProcessBuffer::Shape)
        processDisc(stack.shape, s, cx, cy, t.tool, k, drag, 0.0f, 1.0f);
    return true;
}

glm::vec2 unitOr(glm::vec2 v, glm::vec2 fallback) {
    const float len2 = glm::dot(v, v);
    return len2 > 1e-12f ? v / std::sqrt(len2) : fallback;
}

/// Motion: follow the contact's travel, or toward (attract) / away from (repel) the centre.
void motionDab(BufferStack& stack, const ToolSettings& t, const Stencil& s, int cx, int cy, float k,
               const DabInput& in) {
    const BufferGeometry& g = stack.geometry();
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
}

// Direct mode: cells of the direct buffers (canvas/buffer_stack.h) as a weight and what to add.
inline float& weightOf(glm::vec4& c) {
    return c.x;
}
inline float& weightOf(glm::vec3& c) {
    return c.x;
}
inline float& weightOf(glm::vec2& c) {
    return c.x;
}
inline glm::vec3 addOf(const glm::vec4& c) {
    return {c.y, c.z, c.w};
}
inline glm::vec2 addOf(const glm::vec3& c) {
    return {c.y, c.z};
}
inline float addOf(const glm::vec2& c) {
    return c.y;
}
inline void setAdd(glm::vec4& c, glm::vec3 v) {
    c.y = v.x, c.z = v.y, c.w = v.z;
}
inline void setAdd(glm::vec3& c, glm::vec2 v) {
    c.y = v.x, c.z = v.y;
}
inline void setAdd(glm::vec2& c, float v) {
    c.y = v;
}

/// A direct dab into one property's direct buffer: each cell's change composed with what the
/// step already holds there, v' = (1 - w) v + add: toward target(dx, dy, out) (false: none
/// there) or, `additive`, by target's amount.
template <class Cell, class Target>
void directDisc(Buffer<Cell>& buffer, const Stencil& s, int cx, int cy, float k, bool additive,
                Target&& target) {
    forDisc(buffer, s, cx, cy, [&](Cell& c, float w, int dx, int dy) {
        decltype(addOf(c)) value{};
        if (!target(dx, dy, value))
            return;
        if (weightOf(c) >= DirectBuffers::kDirectRelease) // an indirect dab was here first
            c = Cell(0.0f);
        const float kw = k * w;
        if (additive) {
            setAdd(c, addOf(c) + kw * value);
        } else {
            setAdd(c, (1 - kw) * addOf(c) + kw * value);
            weightOf(c) += kw * (1 - weightOf(c));
        }
    });
}

/// The orientation tool's direction for follow (the travel's) and fixed (its angle); false
/// when following a contact that does not move (no direction).
bool orientationAlong(const ToolSettings& t, const DabInput& in, glm::vec2& along) {
    if (t.orientationMode == OrientationMode::Fixed)
        return along = {std::cos(t.angle), std::sin(t.angle)}, true;
    along = unitOr(in.direction, {1, 0});
    return glm::dot(in.direction, in.direction) >= 1e-12f;
}

/// The orientation tool's target at (dx, dy) cells from the dab's centre, mode M known at
/// compile time (forOrientationMode): `along` for follow and fixed, away from (radial) or
/// around (circular) the centre; false at the centre of those two.
template <OrientationMode M>
bool orientationTarget(glm::vec2 along, int dx, int dy, glm::vec2& out) {
    if constexpr (M == OrientationMode::Follow || M == OrientationMode::Fixed)
        return out = along, true;
    else if constexpr (M == OrientationMode::Radial)
        out = unitOr({float(dx), float(dy)}, {1, 0});
    else
        out = unitOr({float(-dy), float(dx)}, {1, 0});
    return dx || dy;
}

/// f(std::integral_constant<OrientationMode, mode>): one loop per mode, no switch per cell.
template <class F> void forOrientationMode(OrientationMode mode, F&& f) {
    using M = OrientationMode;
    switch (mode) {
    case M::Follow:
        return f(std::integral_constant<M, M::Follow>{});
    case M::Fixed:
        return f(std::integral_constant<M, M::Fixed>{});
    case M::Radial:
        return f(std::integral_constant<M, M::Radial>{});
    case M::Circular:
        return f(std::integral_constant<M, M::Circular>{});
    }
}

/// Direct mode: the colour, size, orientation and shape tools into the direct buffers only.
void directDab(BufferStack& stack, const ToolSettings& t, const Stencil& s, int cx, int cy, float k,
               const DabInput& in) {
    DirectBuffers& d = stack.makeDirect();
    switch (t.tool) {
    case ToolKind::Colour:
        directDisc(d.colour, s, cx, cy, k, false,
                   [&](int, int, glm::vec3& v) { return v = t.colour, true; });
        break;
    case ToolKind::Size: {
        const bool set = t.sizeMode == SizeMode::Set;
        const float amount =
            set ? t.sizeAmount : (t.sizeMode == SizeMode::Grow ? t.sizeAmount : -t.sizeAmount);
        directDisc(d.size, s, cx, cy, k, !set,
                   [&](int, int, float& v) { return v = amount, true; });
        break;
    }
    case ToolKind::Orientation: {
        glm::vec2 along;
        if (!orientationAlong(t, in, along) && t.orientationMode == OrientationMode::Follow)
            return; // not moving: no direction
        forOrientationMode(t.orientationMode, [&](auto mode) {
            directDisc(d.orientation, s, cx, cy, k, false, [&](int dx, int dy, glm::vec2& v) {
                return orientationTarget<mode()>(along, dx, dy, v);
            });
        });
        break;
    }
    case ToolKind::Shape:
        directDisc(d.shape, s, cx, cy, k, false,
                   [&](int, int, float& v) { return v = t.shapeTarget, true; });
        break;
    default:
        break;
    }
}

/// An indirect tool painted property buffer(s) under the disc: where the layer has direct
/// buffers, their cells there say "follow the persistent buffer again" for this step.
template <class Cell> void releaseDisc(Buffer<Cell>& buffer, const Stencil& s, int cx, int cy) {
    forDisc(buffer, s, cx, cy, [](Cell& c, float, int, int) {
        c = Cell(0.0f);
        weightOf(c) = DirectBuffers::kDirectRelease;
    });
}

void releaseDirect(BufferStack& stack, const ToolSettings& t, const Stencil& s, int cx, int cy) {
    if (!stack.direct())
        return;
    DirectBuffers& d = stack.makeDirect();
    const bool all = t.tool >= ToolKind::Blur && t.buffer == ProcessBuffer::All;
    const auto is = [&](ToolKind tool, ProcessBuffer buffer) {
        return t.tool == tool || (t.tool >= ToolKind::Blur && (all || t.buffer == buffer));
    };
    if (is(ToolKind::Colour, ProcessBuffer::Colour))
        releaseDisc(d.colour, s, cx, cy);
    if (is(ToolKind::Size, ProcessBuffer::Size))
        releaseDisc(d.size, s, cx, cy);
    if (is(ToolKind::Orientation, ProcessBuffer::Orientation))
        releaseDisc(d.orientation, s, cx, cy);
    if (is(ToolKind::Shape, ProcessBuffer::Shape))
        releaseDisc(d.shape, s, cx, cy);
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
    const bool propertyTool = t.tool <= ToolKind::Shape;
    if (t.direct && propertyTool)
        return directDab(stack, t, s, cx, cy, k, in);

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
        glm::vec2 along;
        if (!orientationAlong(t, in, along) && t.orientationMode == OrientationMode::Follow)
            return; // not moving: no direction (and nothing painted over)
        forOrientationMode(t.orientationMode, [&](auto mode) {
            forDisc(stack.orientation, s, cx, cy, [&](glm::vec2& o, float w, int dx, int dy) {
                glm::vec2 target;
                if (orientationTarget<mode()>(along, dx, dy, target))
                    o += (k * w) * (target - o);
            });
        });
        break;
    }
    case ToolKind::Shape: {
        const float target = t.shapeTarget;
        forDisc(stack.shape, s, cx, cy,
                [&](float& v, float w, int, int) { v += k * w * (target - v); });
        break;
    }
    case ToolKind::Motion:
        motionDab(stack, t, s, cx, cy, k, in);
        break;
    case ToolKind::Eraser: {
        const float p = t.eraseProbability * k;
        forDisc(stack.erase, s, cx, cy,
                [&](float& e, float w, int, int) { e = std::max(e, p * w); });
        break;
    }
    case ToolKind::Blur:
    case ToolKind::Sharpen:
    case ToolKind::Smear:
        if (!processDab(stack, t, s, cx, cy, k, in.delta * g.scale))
            return; // a finger at rest smears nothing (and paints over nothing)
        break;
    case ToolKind::Create:
    case ToolKind::Line:
    case ToolKind::Capture:
        break;
    }
    // An indirect dab of a property painted over any primitives set directly: they follow the
    // buffer again (the cases above that paint nothing return first).
    if (propertyTool || t.tool >= ToolKind::Blur)
        releaseDirect(stack, t, s, cx, cy);
}

} // namespace npr
