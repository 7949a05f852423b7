// Helpers of the GL tests: primitives made in one line.
#pragma once

#include "primitives/primitive.h"

namespace npr::test {

inline Primitive primitive(PrimitiveKind kind, float x, float y, float size, uint32_t rgba,
                           float shape, uint32_t id) {
    Primitive p;
    p.kind = kind;
    p.x = x;
    p.y = y;
    p.size = size;
    p.shape = shape;
    p.rgba = rgba;
    p.id = id;
    p.flags = kPrimitiveAlive;
    return p;
}

} // namespace npr::test
