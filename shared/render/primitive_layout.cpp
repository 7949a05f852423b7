// createPrimitiveVertexArray: the record's fields as instanced attributes.
#include "render/primitive_layout.h"

#include "primitives/primitive.h"

#include <epoxy/gl.h>

#include <cstddef>

namespace npr {

unsigned createPrimitiveVertexArray() {
    GLuint vao = 0;
    glCreateVertexArrays(1, &vao);
    glVertexArrayAttribFormat(vao, kAttrPosition, 2, GL_FLOAT, GL_FALSE, offsetof(Primitive, x));
    glVertexArrayAttribFormat(vao, kAttrSize, 1, GL_FLOAT, GL_FALSE, offsetof(Primitive, size));
    glVertexArrayAttribFormat(vao, kAttrAngle, 1, GL_FLOAT, GL_FALSE, offsetof(Primitive, angle));
    glVertexArrayAttribFormat(vao, kAttrShape, 1, GL_FLOAT, GL_FALSE, offsetof(Primitive, shape));
    glVertexArrayAttribFormat(vao, kAttrColour, 4, GL_UNSIGNED_BYTE, GL_TRUE,
                              offsetof(Primitive, rgba));
    glVertexArrayAttribIFormat(vao, kAttrTexture, 1, GL_UNSIGNED_SHORT,
                               offsetof(Primitive, texture));
    for (unsigned a = kAttrPosition; a <= kAttrTexture; ++a) {
        glEnableVertexArrayAttrib(vao, a);
        glVertexArrayAttribBinding(vao, a, 0);
    }
    glVertexArrayBindingDivisor(vao, 0, 1);
    return vao;
}

} // namespace npr
