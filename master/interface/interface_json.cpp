// The interface's state in JSON: configs and sessions place palettes, documents and journal
// checkpoints keep them as they were left.
#include "interface/interface.h"

#include "canvas/parameter_buffer.h"
#include "core/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

namespace npr::ui {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

nlohmann::json vec(glm::vec2 v) {
    return {v.x, v.y};
}
nlohmann::json vec(glm::vec3 v) {
    return {v.x, v.y, v.z};
}

template <int N, class V>
bool readVec(const nlohmann::json& j, const char* key, V& out, float lo, float hi,
             std::vector<std::string>& errors, const std::string& where) {
    if (!j.contains(key))
        return false;
    const auto& a = j[key];
    bool ok = a.is_array() && a.size() == N;
    for (int i = 0; ok && i < N; ++i)
        ok = a[size_t(i)].is_number() && a[size_t(i)].get<double>() >= lo &&
             a[size_t(i)].get<double>() <= hi;
    if (!ok) {
        errors.push_back(where + ": \"" + key + "\" must be " + std::to_string(N) + " numbers in " +
                         std::to_string(int(lo)) + ".." + std::to_string(int(hi)) + ", got " +
                         a.dump());
        return false;
    }
    for (int i = 0; i < N; ++i)
        out[i] = a[size_t(i)].get<float>();
    return true;
}

std::vector<std::string> readNames(const nlohmann::json& j, const char* key,
                                   std::vector<std::string> fallback,
                                   std::vector<std::string>& errors, const std::string& where) {
    if (!j.contains(key))
        return fallback;
    const auto& a = j[key];
    std::vector<std::string> names;
    if (!a.is_array() || a.size() > 8) {
        errors.push_back(where + ": \"" + key + "\" must be a list of at most 8 texture names");
        return fallback;
    }
    for (const auto& n : a) {
        if (!n.is_string() || n.get<std::string>().empty()) {
            errors.push_back(where + ": \"" + key + "\" holds " + n.dump() +
                             ", not a texture name");
            return fallback;
        }
        names.push_back(n.get<std::string>());
    }
    return names;
}

// One entry of a palette's "blobs"; false when it is not an object (then it is left out).
bool readBlob(const nlohmann::json& bj, size_t k, Blob& b, std::vector<std::string>& errors,
              const std::string& bw) {
    b.id = uint32_t(k + 1);
    if (!bj.is_object()) {
        errors.push_back(bw + ": must be an object");
        return false;
    }
    for (const auto& [key, v] : bj.items())
        if (key != "id" && key != "at" && key != "colour" && key != "original" && key != "mixed")
            errors.push_back(bw + ": unknown key \"" + key +
                             "\" (id, at, colour, original, mixed)");
    if (bj.contains("id") && bj["id"].is_number_unsigned())
        b.id = bj["id"].get<uint32_t>();
    readVec<2>(bj, "at", b.at, -1000.0f, 1000.0f, errors, bw);
    if (!Palette::inMixingArea(b.at))
        errors.push_back(bw + ": \"at\" lies outside the mixing area");
    readVec<3>(bj, "colour", b.colour, 0.0f, 1.0f, errors, bw);
    b.original = b.colour;
    readVec<3>(bj, "original", b.original, 0.0f, 1.0f, errors, bw);
    if (bj.contains("mixed"))
        b.mixed = bj["mixed"].is_boolean() && bj["mixed"].get<bool>();
    return true;
}

// A palette's "blobs", when it has them.
void readBlobs(const nlohmann::json& pj, Palette& p, std::vector<std::string>& errors,
               const std::string& at) {
    if (!pj.contains("blobs"))
        return;
    const auto& bl = pj["blobs"];
    if (!bl.is_array() || bl.size() > layout::kMaxBlobs) {
        errors.push_back(at + ": \"blobs\" must be a list of at most " +
                         std::to_string(layout::kMaxBlobs));
        return;
    }
    for (size_t k = 0; k < bl.size(); ++k) {
        Blob b;
        if (readBlob(bl[k], k, b, errors, at + ".blobs[" + std::to_string(k) + "]"))
            p.blobs.push_back(b);
    }
}

// A palette's "angle" (degrees) or "radians" (exact, as toJson writes it).
void readAngle(const nlohmann::json& pj, Palette& p, std::vector<std::string>& errors,
               const std::string& at) {
    if (pj.contains("radians") && pj["radians"].is_number())
        p.angle = pj["radians"].get<float>();
    else if (pj.contains("angle") && pj["angle"].is_number() &&
             std::isfinite(pj["angle"].get<double>()))
        p.angle = float(std::remainder(pj["angle"].get<double>(), 360.0) / kDegrees);
    else if (pj.contains("angle") || pj.contains("radians"))
        errors.push_back(at + ": \"angle\" must be a number of degrees (0: upright to someone at "
                              "the bottom edge, 180: the top)");
}

// The i-th entry of "palettes"; none when it is not an object (then it is left out).
std::optional<Palette> readPalette(const nlohmann::json& pj, size_t i,
                                   std::vector<std::string>& errors, const std::string& at) {
    Palette p;
    if (!pj.is_object()) {
        errors.push_back(at + ": must be an object");
        return std::nullopt;
    }
    for (const auto& [k, v] : pj.items())
        if (k != "user" && k != "at" && k != "angle" && k != "radians" && k != "scale" &&
            k != "blobs" && k != "panel")
            errors.push_back(at + ": unknown key \"" + k +
                             "\" (user, at, angle, scale, blobs, panel)");
    if (pj.contains("scale")) {
        if (pj["scale"].is_number() && pj["scale"].get<double>() >= 0.25 &&
            pj["scale"].get<double>() <= 8.0)
            p.scale = pj["scale"].get<float>();
        else
            errors.push_back(
                at +
                ": \"scale\" must be a number in 0.25..8 (canvas pixels per palette unit), got " +
                pj["scale"].dump());
    }
    if (pj.contains("user")) {
        if (pj["user"].is_number_integer() && pj["user"].get<int>() >= 0 &&
            pj["user"].get<int>() < kMaxUsers)
            p.user = pj["user"].get<int>();
        else
            errors.push_back(at + ": \"user\" must be a user slot 0.." +
                             std::to_string(kMaxUsers - 1) + ", got " + pj["user"].dump());
    } else {
        p.user = int(i % size_t(kMaxUsers));
    }
    if (!readVec<2>(pj, "at", p.centre, -1e6f, 1e6f, errors, at) && !pj.contains("at"))
        errors.push_back(at + ": \"at\" (the palette's centre in canvas pixels) is missing");
    readAngle(pj, p, errors, at);
    if (pj.contains("panel")) {
        if (pj["panel"].is_boolean())
            p.panelOpen = pj["panel"].get<bool>();
        else
            errors.push_back(at + ": \"panel\" must be true or false");
    }
    readBlobs(pj, p, errors, at);
    return p;
}

} // namespace

nlohmann::json toJson(const InterfaceState& s) {
    nlohmann::json palettes = nlohmann::json::array();
    for (const Palette& p : s.palettes) {
        nlohmann::json blobs = nlohmann::json::array();
        for (const Blob& b : p.blobs)
            blobs.push_back({{"id", b.id},
                             {"at", vec(b.at)},
                             {"colour", vec(b.colour)},
                             {"original", vec(b.original)},
                             {"mixed", b.mixed}});
        palettes.push_back({{"user", p.user},
                            {"at", vec(p.centre)},
                            {"angle", double(p.angle) * kDegrees},
                            {"radians", p.angle},
                            {"scale", p.scale},
                            {"blobs", blobs},
                            {"panel", p.panelOpen}});
    }
    nlohmann::json out = {{"ownership", s.ownership == Ownership::Nearest ? "nearest" : "last"},
                          {"palettes", palettes},
                          {"strokeTextures", s.strokeTextures},
                          {"imageTextures", s.imageTextures}};
    if (!s.picture.empty()) // so a journal's replay of the menu loads the same picture
        out["picture"] = {{"path", s.picture}, {"blur", s.pictureBlur}};
    return out;
}

void fromJson(const nlohmann::json& j, InterfaceState& s, std::vector<std::string>& errors,
              const std::string& where) {
    if (!j.is_object()) {
        errors.push_back(where + ": must be an object");
        return;
    }
    for (const auto& [k, v] : j.items())
        if (k != "ownership" && k != "palettes" && k != "strokeTextures" && k != "imageTextures" &&
            k != "picture")
            errors.push_back(where + ": unknown key \"" + k +
                             "\" (ownership, palettes, strokeTextures, imageTextures, picture)");
    if (j.contains("picture")) {
        const auto& p = j["picture"];
        if (p.is_object() && p.value("path", nlohmann::json()).is_string() &&
            p.value("blur", nlohmann::json(0)).is_number() && p.value("blur", 0.0) >= 0 &&
            p.value("blur", 0.0) <= 1000) {
            s.picture = p["path"].get<std::string>();
            s.pictureBlur = p.value("blur", 0.0f);
        } else {
            errors.push_back(where + ": \"picture\" must be {\"path\": text, \"blur\": 0 to 1000}");
        }
    }
    if (j.contains("ownership")) {
        const auto& o = j["ownership"];
        if (o == "nearest")
            s.ownership = Ownership::Nearest;
        else if (o == "last")
            s.ownership = Ownership::LastTouched;
        else
            errors.push_back(where + ": \"ownership\" must be \"nearest\" or \"last\", got " +
                             o.dump());
    }
    s.strokeTextures = readNames(j, "strokeTextures", s.strokeTextures, errors, where);
    s.imageTextures = readNames(j, "imageTextures", s.imageTextures, errors, where);
    if (!j.contains("palettes"))
        return;
    const auto& list = j["palettes"];
    if (!list.is_array() || list.size() > size_t(kMaxUsers) * 2) {
        errors.push_back(where + ": \"palettes\" must be a list of at most " +
                         std::to_string(kMaxUsers * 2) + " palettes");
        return;
    }
    s.palettes.clear();
    for (size_t i = 0; i < list.size(); ++i) {
        const std::string at = where + ".palettes[" + std::to_string(i) + "]";
        if (std::optional<Palette> p = readPalette(list[i], i, errors, at))
            s.palettes.push_back(std::move(*p));
    }
}

void readInterfaceSection(const nlohmann::json& doc, int canvasWidth, int canvasHeight,
                          InterfaceState& s, std::vector<std::string>& errors) {
    if (!doc.contains("interface"))
        return;
    fromJson(doc["interface"], s, errors, "interface");
    for (size_t i = 0; i < s.palettes.size(); ++i) {
        const glm::vec2 c = s.palettes[i].centre;
        if (c.x < 0 || c.y < 0 || c.x > float(canvasWidth) || c.y > float(canvasHeight))
            errors.push_back("interface.palettes[" + std::to_string(i) + "]: \"at\" [" +
                             std::to_string(int(c.x)) + ", " + std::to_string(int(c.y)) +
                             "] is off the " + std::to_string(canvasWidth) + "x" +
                             std::to_string(canvasHeight) + " canvas");
    }
}

InterfaceState singlePalette(int canvasWidth, int canvasHeight) {
    InterfaceState s;
    Palette p;
    p.centre = {std::min(float(canvasWidth) / 2, layout::kHalf.x + 20),
                std::max(float(canvasHeight) / 2, float(canvasHeight) - layout::kHalf.y - 20)};
    s.palettes.push_back(p);
    return s;
}

} // namespace npr::ui
