// Names of primitive kinds.
#include "primitives/primitive.h"

#include <cstring>

namespace npr {

const char* toString(PrimitiveKind kind) {
    switch (kind) {
    case PrimitiveKind::Stroke:
        return "stroke";
    case PrimitiveKind::Dot:
        return "dot";
    case PrimitiveKind::Mosaic:
        return "mosaic";
    case PrimitiveKind::Image:
        return "image";
    }
    return "unknown";
}

bool parsePrimitiveKind(const char* text, PrimitiveKind& kind) {
    for (int i = 0; i < kPrimitiveKindCount; ++i) {
        if (std::strcmp(text, toString(PrimitiveKind(i))) == 0) {
            kind = PrimitiveKind(i);
            return true;
        }
    }
    return false;
}

} // namespace npr
