// ParameterBuffer: fixed-layout binary form and JSON form, both validated.
#include "canvas/parameter_buffer.h"

#include "core/json_keys.h"

#include "color/ryb.h"
#include "core/bytes.h"

#include <nlohmann/json.hpp>

#include <glm/glm.hpp>

#include <cmath>
#include <cstring>

namespace npr {
namespace {

void write(ByteWriter& w, const ToolSettings& s) {
    w.u8(uint8_t(s.tool));
    w.u8(uint8_t(s.orientationMode));
    w.u8(uint8_t(s.motionMode));
    w.u8(uint8_t(s.sizeMode));
    for (float f :
         {s.radius, s.strength, s.falloff, s.colour.x, s.colour.y, s.colour.z, s.angle,
          s.sizeAmount, s.shapeTarget, s.motionStep, s.eraseProbability, s.density, s.spacing})
        w.f32(f);
    w.u8(uint8_t(s.createKind));
    w.u8(uint8_t(s.buffer)); // a padding byte, 0 (colour) in buffers written before it
    w.u16(s.createTexture);
    w.u8(s.direct ? 1 : 0); // from version 2 on
}

bool read(ByteReader& r, uint32_t version, ToolSettings& s, std::string& error) {
    const uint8_t tool = r.u8(), om = r.u8(), mm = r.u8(), sm = r.u8();
    float* fields[] = {
        &s.radius,           &s.strength, &s.falloff,    &s.colour.x,    &s.colour.y,
        &s.colour.z,         &s.angle,    &s.sizeAmount, &s.shapeTarget, &s.motionStep,
        &s.eraseProbability, &s.density,  &s.spacing};
    for (float* f : fields) {
        *f = r.f32();
        if (!std::isfinite(*f))
            return error = "non-finite tool setting", false;
    }
    const uint8_t kind = r.u8(), buffer = r.u8();
    s.createTexture = r.u16();
    const uint8_t direct = version >= 2 ? r.u8() : 0;
    if (direct > 1)
        return error = "direct must be 0 or 1", false;
    s.direct = direct != 0;
    if (tool >= kToolKindCount || om >= kOrientationModeCount || mm >= kMotionModeCount ||
        sm >= kSizeModeCount || kind >= kPrimitiveKindCount || buffer >= kProcessBufferCount)
        return error = "tool or mode out of range", false;
    s.buffer = ProcessBuffer(buffer);
    s.tool = ToolKind(tool);
    s.orientationMode = OrientationMode(om);
    s.motionMode = MotionMode(mm);
    s.sizeMode = SizeMode(sm);
    s.createKind = PrimitiveKind(kind);
    return true;
}

} // namespace

std::vector<uint8_t> ParameterBuffer::serialize() const {
    std::vector<uint8_t> out;
    ByteWriter w(out);
    w.u32(kVersion);
    for (const ToolSettings& s : users)
        write(w, s);
    w.u32(activeLayer);
    w.f32(inactiveLayerOpacity);
    w.u8(dimInactiveLayers ? 1 : 0);
    w.f32(background.x);
    w.f32(background.y);
    w.f32(background.z);
    w.u8(uint8_t(shownBuffer)); // from version 2 on
    return out;
}

size_t ParameterBuffer::serializedSize() {
    static const size_t size = ParameterBuffer{}.serialize().size();
    return size;
}

size_t ParameterBuffer::serializedSize(uint32_t version) {
    // Version 1 had no `direct` byte a user and no `shownBuffer`.
    return version >= 2 ? serializedSize() : serializedSize() - kMaxUsers - 1;
}

bool ParameterBuffer::deserialize(std::span<const uint8_t> bytes, ParameterBuffer& out,
                                  std::string& error) {
    ByteReader r(bytes);
    ParameterBuffer p;
    const uint32_t version = r.u32();
    if (!r.ok() || version < 1 || version > kVersion)
        return error = "unsupported parameter buffer version " + std::to_string(version), false;
    if (bytes.size() != serializedSize(version)) {
        error = "parameter buffer has " + std::to_string(bytes.size()) + " bytes, expected " +
                std::to_string(serializedSize(version)) + " for version " + std::to_string(version);
        return false;
    }
    for (ToolSettings& s : p.users)
        if (!read(r, version, s, error))
            return false;
    p.activeLayer = r.u32();
    p.inactiveLayerOpacity = r.f32();
    const uint8_t dim = r.u8();
    p.background = {r.f32(), r.f32(), r.f32()};
    const uint8_t shown = version >= 2 ? r.u8() : 0;
    if (!r.ok() || dim > 1 || !std::isfinite(p.inactiveLayerOpacity) || shown > kShownBufferMax)
        return error = "malformed parameter buffer", false;
    p.shownBuffer = shown;
    p.dimInactiveLayers = dim != 0;
    out = p;
    return true;
}

bool ParameterBuffer::operator==(const ParameterBuffer& other) const {
    return serialize() == other.serialize();
}

nlohmann::json toJson(const ToolSettings& s) {
    return {
        {"tool", toString(s.tool)},
        {"orientationMode", toString(s.orientationMode)},
        {"motionMode", toString(s.motionMode)},
        {"sizeMode", toString(s.sizeMode)},
        {"radius", s.radius},
        {"strength", s.strength},
        {"falloff", s.falloff},
        {"ryb", {s.colour.x, s.colour.y, s.colour.z}},
        {"angle", s.angle},
        {"sizeAmount", s.sizeAmount},
        {"shapeTarget", s.shapeTarget},
        {"motionStep", s.motionStep},
        {"eraseProbability", s.eraseProbability},
        {"kind", toString(s.createKind)},
        {"texture", s.createTexture},
        {"density", s.density},
        {"spacing", s.spacing},
        {"buffer", toString(s.buffer)},
        {"direct", s.direct},
    };
}

namespace {

template <class E>
void readEnum(const nlohmann::json& j, const char* key, E& out, bool (*parse)(const char*, E&),
              std::vector<std::string>& errors, const std::string& where) {
    if (!j.contains(key))
        return;
    const auto& v = j[key];
    if (!v.is_string() || !parse(v.get_ref<const std::string&>().c_str(), out))
        errors.push_back(where + ": \"" + key + "\" has an unknown value " + v.dump());
}

void readFloat(const nlohmann::json& j, const char* key, float& out, float lo, float hi,
               std::vector<std::string>& errors, const std::string& where) {
    if (!j.contains(key))
        return;
    const auto& v = j[key];
    if (!v.is_number()) {
        errors.push_back(where + ": \"" + key + "\" must be a number, got " + v.dump());
        return;
    }
    const double d = v.get<double>();
    if (!(d >= lo && d <= hi)) {
        errors.push_back(where + ": \"" + key + "\" = " + v.dump() + " is outside [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return;
    }
    out = float(d);
}

} // namespace

void fromJson(const nlohmann::json& j, ToolSettings& s, std::vector<std::string>& errors,
              const std::string& where) {
    if (!j.is_object()) {
        errors.push_back(where + ": tool settings must be an object");
        return;
    }
    reportUnknownKeys(j, where + ".", {"tool",       "orientationMode",
                                       "motionMode", "sizeMode",
                                       "radius",     "strength",
                                       "falloff",    "ryb",
                                       "rgb",        "angle",
                                       "sizeAmount", "shapeTarget",
                                       "motionStep", "eraseProbability",
                                       "kind",       "texture",
                                       "density",    "spacing",
                                       "buffer",     "direct"},
                      errors);
    readEnum(j, "tool", s.tool, parseToolKind, errors, where);
    readEnum(j, "orientationMode", s.orientationMode, parseOrientationMode, errors, where);
    readEnum(j, "motionMode", s.motionMode, parseMotionMode, errors, where);
    readEnum(j, "sizeMode", s.sizeMode, parseSizeMode, errors, where);
    readEnum(j, "buffer", s.buffer, parseProcessBuffer, errors, where);
    readEnum(
        j, "kind", s.createKind,
        +[](const char* t, PrimitiveKind& k) { return parsePrimitiveKind(t, k); }, errors, where);
    readFloat(j, "radius", s.radius, 0.5f, 4096.0f, errors, where);
    readFloat(j, "strength", s.strength, 0.0f, 1.0f, errors, where);
    readFloat(j, "falloff", s.falloff, 0.0f, 16.0f, errors, where);
    readFloat(j, "angle", s.angle, -1000.0f, 1000.0f, errors, where);
    readFloat(j, "sizeAmount", s.sizeAmount, -4096.0f, 4096.0f, errors, where);
    readFloat(j, "shapeTarget", s.shapeTarget, 0.0f, 1.0f, errors, where);
    readFloat(j, "motionStep", s.motionStep, 0.0f, 1024.0f, errors, where);
    readFloat(j, "eraseProbability", s.eraseProbability, 0.0f, 1.0f, errors, where);
    readFloat(j, "density", s.density, 0.0f, 10000.0f, errors, where);
    readFloat(j, "spacing", s.spacing, 0.0f, 4096.0f, errors, where);
    if (j.contains("direct")) {
        if (j["direct"].is_boolean())
            s.direct = j["direct"].get<bool>();
        else
            errors.push_back(where + ": \"direct\" must be true or false");
    }
    if (j.contains("texture")) {
        const auto& t = j["texture"];
        if (t.is_number_unsigned() && t.get<uint64_t>() <= 0xffff)
            s.createTexture = uint16_t(t.get<uint64_t>());
        else
            errors.push_back(where + ": \"texture\" must be an index 0..65535, got " + t.dump());
    }
    auto readColour = [&](const char* key, bool rgb) {
        if (!j.contains(key))
            return;
        const auto& c = j[key];
        if (!c.is_array() || c.size() != 3 || !c[0].is_number() || !c[1].is_number() ||
            !c[2].is_number()) {
            errors.push_back(where + ": \"" + key + "\" must be three numbers in 0..1");
            return;
        }
        glm::vec3 v(c[0].get<float>(), c[1].get<float>(), c[2].get<float>());
        if (glm::any(glm::lessThan(v, glm::vec3(0))) ||
            glm::any(glm::greaterThan(v, glm::vec3(1)))) {
            errors.push_back(where + ": \"" + key + "\" components must be in 0..1");
            return;
        }
        s.colour = rgb ? rgbToRyb(v) : v;
    };
    readColour("ryb", false);
    readColour("rgb", true);
}

nlohmann::json toJson(const ParameterBuffer& p) {
    nlohmann::json users = nlohmann::json::array();
    for (const ToolSettings& s : p.users)
        users.push_back(toJson(s));
    return {{"version", ParameterBuffer::kVersion},
            {"users", users},
            {"activeLayer", p.activeLayer},
            {"inactiveLayerOpacity", p.inactiveLayerOpacity},
            {"dimInactiveLayers", p.dimInactiveLayers},
            {"background", {p.background.x, p.background.y, p.background.z}},
            {"shownBuffer", p.shownBuffer}};
}

void fromJson(const nlohmann::json& j, ParameterBuffer& p, std::vector<std::string>& errors,
              const std::string& where) {
    if (!j.is_object()) {
        errors.push_back(where + ": parameters must be an object");
        return;
    }
    reportUnknownKeys(j, where + ".",
                      {"version", "users", "activeLayer", "inactiveLayerOpacity",
                       "dimInactiveLayers", "background", "shownBuffer"},
                      errors);
    if (j.contains("users")) {
        const auto& u = j["users"];
        if (!u.is_array() || u.size() > size_t(kMaxUsers))
            errors.push_back(where + ": \"users\" must be an array of at most " +
                             std::to_string(kMaxUsers));
        else
            for (size_t i = 0; i < u.size(); ++i)
                fromJson(u[i], p.users[i], errors, where + ".users[" + std::to_string(i) + "]");
    }
    if (j.contains("activeLayer")) {
        if (j["activeLayer"].is_number_unsigned())
            p.activeLayer = j["activeLayer"].get<uint32_t>();
        else
            errors.push_back(where + ": \"activeLayer\" must be a layer id");
    }
    readFloat(j, "inactiveLayerOpacity", p.inactiveLayerOpacity, 0.0f, 1.0f, errors, where);
    if (j.contains("dimInactiveLayers")) {
        if (j["dimInactiveLayers"].is_boolean())
            p.dimInactiveLayers = j["dimInactiveLayers"].get<bool>();
        else
            errors.push_back(where + ": \"dimInactiveLayers\" must be true or false");
    }
    if (j.contains("shownBuffer")) {
        const auto& v = j["shownBuffer"];
        if (v.is_number_unsigned() && v.get<uint64_t>() <= kShownBufferMax)
            p.shownBuffer = uint8_t(v.get<uint64_t>());
        else
            errors.push_back(where + ": \"shownBuffer\" must be 0 (none) to " +
                             std::to_string(kShownBufferMax));
    }
    if (j.contains("background")) {
        const auto& c = j["background"];
        if (c.is_array() && c.size() == 3 && c[0].is_number() && c[1].is_number() &&
            c[2].is_number())
            p.background = {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
        else
            errors.push_back(where + ": \"background\" must be three numbers");
    }
}

} // namespace npr
