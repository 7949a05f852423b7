// The vertex layout of the 32-byte Primitive record, instanced: a layer's records go to the
// GPU as they are, with no repacking on the CPU. Shaders read them at these locations.
#pragma once

namespace npr {

/// Attribute locations of the record's fields (shaders.h declares them so).
enum PrimitiveAttribute : unsigned {
    kAttrPosition = 0, ///< vec2 x, y
    kAttrSize = 1,     ///< float
    kAttrAngle = 2,    ///< float
    kAttrShape = 3,    ///< float
    kAttrColour = 4,   ///< vec4 from RGBA8, normalised
    kAttrTexture = 5,  ///< uint from uint16
};

/// A new vertex array with the record's layout on binding 0, one instance per record; bind a
/// buffer of records with glVertexArrayVertexBuffer(vao, 0, buffer, 0, sizeof(Primitive)).
unsigned createPrimitiveVertexArray();

} // namespace npr
