// Lines: bounds and the ribbon's widths.
#include "primitives/line.h"

#include <algorithm>
#include <cmath>

namespace npr {

LineBounds lineBounds(const Line& line) {
    if (line.count == 0)
        return {};
    LineBounds b{line.points[0].x, line.points[0].y, line.points[0].x, line.points[0].y};
    float widest = 0;
    for (int i = 0; i < line.count; ++i) {
        const LinePoint& p = line.points[size_t(i)];
        b.x0 = std::min(b.x0, p.x), b.y0 = std::min(b.y0, p.y);
        b.x1 = std::max(b.x1, p.x), b.y1 = std::max(b.y1, p.y);
        widest = std::max(widest, p.size);
    }
    const float h = widest * 1.25f + 1.0f;
    return {b.x0 - h, b.y0 - h, b.x1 + h, b.y1 + h};
}

void lineHalfWidths(const Line& line, float* halfWidth, float* arc) {
    const int n = line.count;
    float total = 0;
    arc[0] = 0;
    for (int i = 1; i < n; ++i) {
        const LinePoint &a = line.points[size_t(i - 1)], &b = line.points[size_t(i)];
        total += std::hypot(b.x - a.x, b.y - a.y);
        arc[i] = total;
    }
    const float pi = 3.14159265358979f;
    for (int i = 0; i < n; ++i) {
        arc[i] = total > 0 ? arc[i] / total : 0.0f;
        const LinePoint& p = line.points[size_t(i)];
        const LinePoint& before = line.points[size_t(std::max(i - 1, 0))];
        const LinePoint& after = line.points[size_t(std::min(i + 1, n - 1))];
        const float dx = after.x - before.x, dy = after.y - before.y;
        const float length = std::hypot(dx, dy);
        const float along =
            length > 0 ? std::abs(dx * std::cos(p.angle) + dy * std::sin(p.angle)) / length : 1.0f;
        const float nib = 0.35f + 0.65f * std::min(along, 1.0f);
        const float taper = 1.0f - std::clamp(p.shape, 0.0f, 1.0f) * (1.0f - std::sin(pi * arc[i]));
        halfWidth[i] = 0.5f * std::max(p.size, 0.0f) * taper * nib;
    }
}

} // namespace npr
