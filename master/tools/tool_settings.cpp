// Names of tools and modes, for sessions, documents and logs.
#include "tools/tool_settings.h"

#include <cstring>

namespace npr {
namespace {
constexpr const char* kToolNames[] = {"colour", "size", "orientation", "shape", "motion",  "eraser",
                                      "create", "line", "capture",     "blur",  "sharpen", "smear"};
constexpr const char* kBufferNames[] = {"colour", "size", "orientation", "shape", "all"};
constexpr const char* kOrientationNames[] = {"follow", "fixed", "radial", "circular"};
constexpr const char* kMotionNames[] = {"follow", "attract", "repel"};
constexpr const char* kSizeNames[] = {"grow", "shrink", "set"};

template <class E, size_t N>
bool parseName(const char* text, const char* const (&names)[N], E& out) {
    for (size_t i = 0; i < N; ++i)
        if (std::strcmp(text, names[i]) == 0) {
            out = E(i);
            return true;
        }
    return false;
}
} // namespace

const char* toString(ToolKind k) {
    return kToolNames[int(k) % kToolKindCount];
}
const char* toString(OrientationMode m) {
    return kOrientationNames[int(m) % kOrientationModeCount];
}
const char* toString(MotionMode m) {
    return kMotionNames[int(m) % kMotionModeCount];
}
const char* toString(SizeMode m) {
    return kSizeNames[int(m) % kSizeModeCount];
}
const char* toString(ProcessBuffer b) {
    return kBufferNames[int(b) % kProcessBufferCount];
}
bool parseProcessBuffer(const char* t, ProcessBuffer& o) {
    if (std::strcmp(t, "color") == 0)
        return o = ProcessBuffer::Colour, true;
    return parseName(t, kBufferNames, o);
}
bool parseToolKind(const char* t, ToolKind& o) {
    // "color" is accepted for American artists.
    if (std::strcmp(t, "color") == 0)
        return o = ToolKind::Colour, true;
    return parseName(t, kToolNames, o);
}
bool parseOrientationMode(const char* t, OrientationMode& o) {
    return parseName(t, kOrientationNames, o);
}
bool parseMotionMode(const char* t, MotionMode& o) {
    return parseName(t, kMotionNames, o);
}
bool parseSizeMode(const char* t, SizeMode& o) {
    return parseName(t, kSizeNames, o);
}

} // namespace npr
