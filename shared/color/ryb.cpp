// RYB <-> RGB on the Gossett-Chen cube: forward trilinear map, inverse by Gauss-Newton.
#include "color/ryb.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace npr {
namespace {

using ryb_detail::corner;

glm::vec3 clamp01(glm::vec3 v) {
    return glm::clamp(v, glm::vec3(0.0f), glm::vec3(1.0f));
}

} // namespace

void rybToRgbJacobian(glm::vec3 ryb, glm::vec3 columns[3]) {
    const float r = ryb.x, y = ryb.y, b = ryb.z;
    auto c = [](int i) { return corner(i); };
    // d/dr
    const glm::vec3 dr0 = (c(1) - c(0)) + y * ((c(3) - c(2)) - (c(1) - c(0)));
    const glm::vec3 dr1 = (c(5) - c(4)) + y * ((c(7) - c(6)) - (c(5) - c(4)));
    columns[0] = dr0 + b * (dr1 - dr0);
    // d/dy
    const glm::vec3 dy0 = (c(2) + r * (c(3) - c(2))) - (c(0) + r * (c(1) - c(0)));
    const glm::vec3 dy1 = (c(6) + r * (c(7) - c(6))) - (c(4) + r * (c(5) - c(4)));
    columns[1] = dy0 + b * (dy1 - dy0);
    // d/db
    const glm::vec3 c00 = c(0) + r * (c(1) - c(0));
    const glm::vec3 c10 = c(2) + r * (c(3) - c(2));
    const glm::vec3 c01 = c(4) + r * (c(5) - c(4));
    const glm::vec3 c11 = c(6) + r * (c(7) - c(6));
    columns[2] = (c01 + y * (c11 - c01)) - (c00 + y * (c10 - c00));
}

namespace {

// Damped Gauss-Newton from a starting guess, projected onto the unit cube after each step.
glm::vec3 refine(glm::vec3 rgb, glm::vec3 ryb, int iterations) {
    for (int it = 0; it < iterations; ++it) {
        const glm::vec3 residual = rybToRgb(ryb) - rgb;
        if (glm::dot(residual, residual) < 1e-13f)
            break; // float precision: nothing left to gain
        glm::vec3 cols[3];
        rybToRgbJacobian(ryb, cols);
        const glm::mat3 J(cols[0], cols[1], cols[2]);
        const glm::mat3 JtJ = glm::transpose(J) * J;
        const glm::mat3 damped = JtJ + glm::mat3(1e-6f);
        const glm::vec3 step = glm::inverse(damped) * (glm::transpose(J) * residual);
        ryb = clamp01(ryb - step);
    }
    return ryb;
}

} // namespace

glm::vec3 rgbToRyb(glm::vec3 rgb) {
    // White maps to zero paint; start from the "amount of darkening" as a coarse guess.
    const glm::vec3 guess = clamp01(glm::vec3(1.0f) - rgb) * 0.5f;
    return refine(rgb, guess, 40);
}

RgbToRybTable::RgbToRybTable() {
    for (int b = 0; b < kSize; ++b)
        for (int g = 0; g < kSize; ++g)
            for (int r = 0; r < kSize; ++r) {
                const glm::vec3 rgb(r / float(kSize - 1), g / float(kSize - 1),
                                    b / float(kSize - 1));
                table_[(b * kSize + g) * kSize + r] = rgbToRyb(rgb);
            }
}

glm::vec3 RgbToRybTable::lookup(glm::vec3 rgb) const {
    const glm::vec3 p = clamp01(rgb) * float(kSize - 1);
    const glm::ivec3 i0 = glm::min(glm::ivec3(p), glm::ivec3(kSize - 2));
    const glm::vec3 f = p - glm::vec3(i0);
    auto at = [&](int dr, int dg, int db) {
        return table_[((i0.z + db) * kSize + (i0.y + dg)) * kSize + (i0.x + dr)];
    };
    const glm::vec3 x00 = glm::mix(at(0, 0, 0), at(1, 0, 0), f.x);
    const glm::vec3 x10 = glm::mix(at(0, 1, 0), at(1, 1, 0), f.x);
    const glm::vec3 x01 = glm::mix(at(0, 0, 1), at(1, 0, 1), f.x);
    const glm::vec3 x11 = glm::mix(at(0, 1, 1), at(1, 1, 1), f.x);
    return glm::mix(glm::mix(x00, x10, f.y), glm::mix(x01, x11, f.y), f.z);
}

glm::vec3 RgbToRybTable::convert(glm::vec3 rgb) const {
    return refine(rgb, lookup(rgb), 2);
}

} // namespace npr
