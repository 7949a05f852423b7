// The overlay codec.
#include "protocol/overlay.h"

#include "core/bytes.h"

#include <algorithm>
#include <cmath>

namespace npr {

namespace {
constexpr uint8_t kVersion = 1;
} // namespace

uint16_t Overlay::label(const std::string& text) {
    const auto it = std::find(labels.begin(), labels.end(), text);
    if (it != labels.end())
        return uint16_t(it - labels.begin());
    labels.push_back(text.substr(0, kMaxOverlayLabelBytes));
    return uint16_t(labels.size() - 1);
}

uint32_t packRgba(glm::vec3 rgb, float alpha) {
    const auto byte = [](float v) {
        return uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    return byte(rgb.x) | byte(rgb.y) << 8 | byte(rgb.z) << 16 | byte(alpha) << 24;
}

void encodeOverlay(const Overlay& overlay, std::vector<uint8_t>& out) {
    out.clear();
    ByteWriter w(out);
    w.u8(kVersion);
    w.u16(uint16_t(std::min(overlay.labels.size(), kMaxOverlayLabels)));
    for (size_t i = 0; i < overlay.labels.size() && i < kMaxOverlayLabels; ++i) {
        const std::string& text = overlay.labels[i];
        const size_t n = std::min(text.size(), kMaxOverlayLabelBytes);
        w.u8(uint8_t(n));
        w.raw(text.data(), n);
    }
    const size_t count = std::min(overlay.shapes.size(), kMaxOverlayShapes);
    w.u16(uint16_t(count));
    for (size_t i = 0; i < count; ++i) {
        const OverlayShape& s = overlay.shapes[i];
        w.u8(uint8_t(s.kind));
        for (float v : {s.centre.x, s.centre.y, s.angle, s.a, s.b, s.c, s.outline})
            w.f32(v);
        w.u32(s.fill);
        w.u32(s.line);
        if (s.kind == OverlayKind::Gradient)
            for (float v : {s.from.x, s.from.y, s.from.z, s.to.x, s.to.y, s.to.z})
                w.f32(v);
        if (s.kind == OverlayKind::Label)
            w.u16(s.label);
    }
}

bool decodeOverlay(std::span<const uint8_t> bytes, Overlay& out, std::string& error) {
    ByteReader r(bytes);
    const auto fail = [&](const std::string& why) {
        error = "overlay: " + why;
        return false;
    };
    const uint8_t version = r.u8();
    if (!r.ok())
        return fail("empty");
    if (version != kVersion)
        return fail("version " + std::to_string(version) + ", expected " +
                    std::to_string(kVersion));
    const size_t labels = r.u16();
    if (labels > kMaxOverlayLabels)
        return fail(std::to_string(labels) + " labels, at most " +
                    std::to_string(kMaxOverlayLabels));
    out.labels.resize(labels);
    for (size_t i = 0; i < labels; ++i) {
        const size_t n = r.u8();
        if (n > kMaxOverlayLabelBytes)
            return fail("label " + std::to_string(i) + " is " + std::to_string(n) + " bytes long");
        if (!r.ok() || r.remaining() < n)
            return fail("label " + std::to_string(i) + " is cut off");
        out.labels[i].assign(reinterpret_cast<const char*>(bytes.data() + r.position()), n);
        r.skip(n);
    }
    const size_t count = r.u16();
    if (!r.ok())
        return fail("cut off before the shape count");
    if (count > kMaxOverlayShapes)
        return fail(std::to_string(count) + " shapes, at most " +
                    std::to_string(kMaxOverlayShapes));
    // The smallest shape is 37 bytes: a lying count is refused before anything is allocated.
    if (count * 37 > r.remaining())
        return fail(std::to_string(count) + " shapes cannot fit in " +
                    std::to_string(r.remaining()) + " bytes");
    out.shapes.resize(count);
    for (size_t i = 0; i < count; ++i) {
        OverlayShape& s = out.shapes[i];
        const uint8_t kind = r.u8();
        if (kind >= kOverlayKindCount)
            return fail("shape " + std::to_string(i) + " has unknown kind " + std::to_string(kind));
        s.kind = OverlayKind(kind);
        float* fields[] = {&s.centre.x, &s.centre.y, &s.angle, &s.a, &s.b, &s.c, &s.outline};
        for (float* f : fields)
            *f = r.f32();
        s.fill = r.u32();
        s.line = r.u32();
        s.from = s.to = glm::vec3(0.0f);
        if (s.kind == OverlayKind::Gradient) {
            float* ends[] = {&s.from.x, &s.from.y, &s.from.z, &s.to.x, &s.to.y, &s.to.z};
            for (float* f : ends)
                *f = r.f32();
        }
        s.label = s.kind == OverlayKind::Label ? r.u16() : 0;
        if (!r.ok())
            return fail("shape " + std::to_string(i) + " is cut off");
        const float values[] = {s.centre.x, s.centre.y, s.angle,  s.a,    s.b,    s.c,   s.outline,
                                s.from.x,   s.from.y,   s.from.z, s.to.x, s.to.y, s.to.z};
        for (float v : values)
            if (!std::isfinite(v) || std::fabs(v) > 1e7f)
                return fail("shape " + std::to_string(i) + " has a value out of range");
        if (s.kind == OverlayKind::Label && s.label >= out.labels.size())
            return fail("shape " + std::to_string(i) + " names label " + std::to_string(s.label) +
                        " of " + std::to_string(out.labels.size()));
    }
    if (r.remaining())
        return fail(std::to_string(r.remaining()) + " bytes after the last shape");
    return true;
}

} // namespace npr
