// Session parsing and validation: every problem is collected, then reported together.
#include "session/session.h"

#include "canvas/canvas_json.h"
#include "canvas/document.h"
#include "core/error.h"
#include "core/json_keys.h"
#include "image/texture.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace npr {

using nlohmann::json;

namespace {

constexpr uint64_t kMaxFrames = 100'000'000; // about 19 days at 60 fps

struct OpName {
    const char* name;
    SessionOp op;
};
constexpr OpName kOps[] = {
    {"addLayer", SessionOp::AddLayer},
    {"removeLayer", SessionOp::RemoveLayer},
    {"moveLayer", SessionOp::MoveLayer},
    {"activateLayer", SessionOp::ActivateLayer},
    {"showLayer", SessionOp::ShowLayer},
    {"hideLayer", SessionOp::HideLayer},
    {"tool", SessionOp::Tool},
    {"parameters", SessionOp::Parameters},
    {"loadImage", SessionOp::LoadImage},
    {"path", SessionOp::Path},
    {"addTexture", SessionOp::AddTexture},
};

bool readPoint(const json& j, glm::vec2& out) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
        return false;
    out = {j[0].get<float>(), j[1].get<float>()};
    return std::isfinite(out.x) && std::isfinite(out.y);
}

/// Back and forth across a rectangle, rows `step` apart: covers a region with one contact.
std::vector<glm::vec2> rasterPath(float x, float y, float w, float h, float step) {
    std::vector<glm::vec2> pts;
    bool forward = true;
    for (float yy = y; yy <= y + h + 1e-3f; yy += step) {
        pts.push_back({forward ? x : x + w, yy});
        pts.push_back({forward ? x + w : x, yy});
        forward = !forward;
    }
    return pts;
}

/// An Archimedean spiral out from a centre: covers a disc, turning around it.
std::vector<glm::vec2> spiralPath(glm::vec2 c, float radius, float step) {
    std::vector<glm::vec2> pts;
    const float turns = radius / step;
    const int n = std::max(8, int(turns * 48));
    for (int i = 0; i <= n; ++i) {
        const float t = float(i) / float(n);
        const float a = t * turns * 6.28318531f;
        pts.push_back(c + (t * radius) * glm::vec2(std::cos(a), std::sin(a)));
    }
    return pts;
}

float pathLength(const std::vector<glm::vec2>& pts) {
    float len = 0;
    for (size_t i = 1; i < pts.size(); ++i) {
        const glm::vec2 d = pts[i] - pts[i - 1];
        len += std::sqrt(d.x * d.x + d.y * d.y);
    }
    return len;
}

/// "background": {"image": "file"}, a picture behind every layer.
void parseSessionBackground(const json& b, const std::filesystem::path& base, Session& s,
                            std::vector<std::string>& errors) {
    reportUnknownKeys(b, "background.", {"image"}, errors);
    if (!b.is_object() || (b.contains("image") && !b["image"].is_string()))
        errors.push_back("\"background\" must be {\"image\": \"file\"}");
    else if (b.contains("image")) {
        s.backgroundImage = b["image"].get<std::string>();
        if (s.backgroundImage.is_relative())
            s.backgroundImage = base / s.backgroundImage;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(s.backgroundImage, ec))
            errors.push_back("background.image: " + s.backgroundImage.string() + " does not exist");
    }
}

/// "interface": the palettes the session's contacts meet.
void parseSessionInterface(const json& j, Session& s, std::vector<std::string>& errors) {
    s.hasInterface = true;
    ui::fromJson(j, s.interface, errors, "interface");
    if (s.interface.palettes.empty())
        errors.push_back("interface: \"palettes\" lists no palette");
}

/// One set of "textures" ("strokes" or "images"): names mapped to image files.
void parseTextureSet(const json& t, const char* key, const std::filesystem::path& base,
                     std::vector<std::pair<std::string, std::filesystem::path>>& out,
                     std::vector<std::string>& errors) {
    if (!t.contains(key))
        return;
    if (!t[key].is_object()) {
        errors.push_back(std::string("textures.") + key + " must map names to image files");
        return;
    }
    for (auto it = t[key].begin(); it != t[key].end(); ++it) {
        if (!it.value().is_string()) {
            errors.push_back(std::string("textures.") + key + "." + it.key() + " must be a path");
            continue;
        }
        std::filesystem::path p = it.value().get<std::string>();
        if (p.is_relative())
            p = base / p;
        out.emplace_back(it.key(), p); // an unreadable file is named when the renderer loads it
    }
}

/// "textures": the session's own stroke and image textures, after the built-in ones.
void parseSessionTextures(const json& t, const std::filesystem::path& base, Session& s,
                          std::vector<std::string>& errors) {
    reportUnknownKeys(t, "textures.", {"strokes", "images"}, errors);
    if (!t.is_object())
        errors.push_back("\"textures\" must be an object");
    else {
        parseTextureSet(t, "strokes", base, s.strokeTextures, errors);
        parseTextureSet(t, "images", base, s.imageTextures, errors);
    }
}

/// "layer": the layer a layer operation acts on.
void readEventLayer(const json& j, const std::string& where, SessionEvent& e,
                    std::vector<std::string>& errors) {
    if (j.contains("layer") && j["layer"].is_string() && !j["layer"].get<std::string>().empty())
        e.layer = j["layer"].get<std::string>();
    else
        errors.push_back(where + ": \"layer\" must name a layer");
}

/// "user": whose tool a tool change or a path uses (optional).
void readEventUser(const json& j, const std::string& where, SessionEvent& e,
                   std::vector<std::string>& errors) {
    if (!j.contains("user"))
        return;
    if (j["user"].is_number_unsigned() && j["user"].get<uint64_t>() < uint64_t(kMaxUsers))
        e.user = j["user"].get<int>();
    else
        errors.push_back(where + ": \"user\" must be 0.." + std::to_string(kMaxUsers - 1));
}

void parseAddLayerEvent(const json& j, const std::string& where, SessionEvent& e,
                        std::vector<std::string>& errors) {
    if (j.contains("name") && j["name"].is_string() && !j["name"].get<std::string>().empty())
        e.layer = j["name"].get<std::string>();
    else
        errors.push_back(where + ": addLayer needs a \"name\"");
    if (j.contains("defaults"))
        fromJson(j["defaults"], e.defaults, errors, where + ".defaults");
}

void parseMoveLayerEvent(const json& j, const std::string& where, SessionEvent& e,
                         std::vector<std::string>& errors) {
    readEventLayer(j, where, e, errors);
    if (j.contains("to") && j["to"].is_number_integer())
        e.to = j["to"].get<int>();
    else
        errors.push_back(where + ": moveLayer needs \"to\", the new index");
}

/// A texture by name: the built-in ones, then the session's own, in order; the settings get
/// its index.
void resolveTextureName(const Session& s, const std::string& where, SessionEvent& e,
                        std::vector<std::string>& errors) {
    const std::string name = e.settings["texture"].get<std::string>();
    const bool image = e.settings.value("kind", std::string()) == "image";
    std::vector<std::string> names;
    if (image)
        names = {"leaf", "teapot"};
    else
        names = {"bristle-1", "bristle-2", "bristle-3", "bristle-4"};
    for (const auto& t : image ? s.imageTextures : s.strokeTextures)
        names.push_back(t.first);
    for (const SessionEvent& added : s.events) // in the order they come in the file
        if (added.op == SessionOp::AddTexture && added.image == image)
            names.push_back(added.name);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
        errors.push_back(where + ": no texture named \"" + name + "\"");
    e.settings["texture"] = it == names.end() ? 0 : size_t(it - names.begin());
}

void parseToolEvent(const json& j, const std::string& where, const Session& s, SessionEvent& e,
                    std::vector<std::string>& errors) {
    readEventUser(j, where, e, errors);
    e.settings = j.contains("settings") ? j["settings"] : json::object();
    if (e.settings.is_object() && e.settings.contains("texture") &&
        e.settings["texture"].is_string())
        resolveTextureName(s, where, e, errors);
    ToolSettings probe;
    fromJson(e.settings, probe, errors, where + ".settings");
}

void parseParametersEvent(const json& j, const std::string& where, SessionEvent& e,
                          std::vector<std::string>& errors) {
    e.settings = j.contains("set") ? j["set"] : json();
    ParameterBuffer probe;
    fromJson(e.settings, probe, errors, where + ".set");
}

/// An optional number key of an event within [lo, hi].
void readNumber(const json& j, const std::string& where, const char* key, double lo, double hi,
                const char* what, float& out, std::vector<std::string>& errors) {
    if (!j.contains(key))
        return;
    if (j[key].is_number() && j[key].get<double>() >= lo && j[key].get<double>() <= hi)
        out = j[key].get<float>();
    else
        errors.push_back(
            fmt::format("{}: \"{}\" must be {} in {:g}..{:g}", where, key, what, lo, hi));
}

void parseLoadImageEvent(const json& j, const std::string& where, const std::filesystem::path& base,
                         SessionEvent& e, std::vector<std::string>& errors) {
    if (j.contains("path") && j["path"].is_string()) {
        e.file = j["path"].get<std::string>();
        if (e.file.is_relative())
            e.file = base / e.file;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(e.file, ec))
            errors.push_back(where + ": image " + e.file.string() + " does not exist");
    } else
        errors.push_back(where + ": loadImage needs a \"path\"");
    SourceImageOptions& o = e.picture;
    if (j.contains("fit")) {
        const std::string fit = j["fit"].is_string() ? j["fit"].get<std::string>() : "";
        if (fit == "cover" || fit == "stretch")
            o.fit = fit == "stretch" ? SourceImageFit::Stretch : SourceImageFit::Cover;
        else
            errors.push_back(where + ": \"fit\" must be \"cover\" or \"stretch\"");
    }
    if (j.contains("into") &&
        !(j["into"].is_string() && imageTargetFrom(j["into"].get<std::string>(), o.into)))
        errors.push_back(where +
                         ": \"into\" must be \"colour\", \"orientation\", \"size\" or \"shape\"");
    readNumber(j, where, "blur", 0, 256, "a sigma in canvas pixels", o.blurSigma, errors);
    readNumber(j, where, "strength", 0, 1, "a fraction", o.strength, errors);
    readNumber(j, where, "tensorScale", 0.5, 256, "a sigma in canvas pixels", o.tensorScale,
               errors);
    if (j.contains("sizeRange")) {
        const json& r = j["sizeRange"];
        if (r.is_array() && r.size() == 2 && r[0].is_number() && r[1].is_number() &&
            r[0].get<double>() >= 1 && r[0].get<double>() <= r[1].get<double>() &&
            r[1].get<double>() <= 1024)
            o.sizeRange = {r[0].get<float>(), r[1].get<float>()};
        else
            errors.push_back(where + ": \"sizeRange\" must be [min, max] canvas pixels, "
                                     "1 <= min <= max <= 1024");
    }
}

/// A path's polyline: its "points", or one made to cover a "raster" rectangle or a "spiral".
void parsePathPoints(const json& j, const std::string& where, SessionEvent& e,
                     std::vector<std::string>& errors) {
    if (j.contains("points")) {
        const json& pts = j["points"];
        if (!pts.is_array() || pts.empty())
            errors.push_back(where + ": \"points\" must be a non-empty array");
        else
            for (size_t k = 0; k < pts.size(); ++k) {
                glm::vec2 p;
                if (readPoint(pts[k], p))
                    e.points.push_back(p);
                else
                    errors.push_back(where + ".points[" + std::to_string(k) + "] must be [x, y]");
            }
    } else if (j.contains("raster")) {
        const json& r = j["raster"];
        const json rect = r.is_object() && r.contains("rect") ? r["rect"] : json();
        const float step = r.is_object() && r.contains("step") && r["step"].is_number()
                               ? r["step"].get<float>()
                               : 0;
        auto inRange = [](const json& v) {
            return v.is_number() && std::fabs(v.get<double>()) <= 65536;
        };
        if (!rect.is_array() || rect.size() != 4 ||
            !std::all_of(rect.begin(), rect.end(), inRange) || !(step >= 1) ||
            rect[3].get<float>() / step > 10000.0f)
            errors.push_back(
                where +
                ": \"raster\" needs \"rect\": [x, y, w, h] within +-65536 and \"step\" >= 1 "
                "(at most 10000 rows)");
        else
            e.points = rasterPath(rect[0], rect[1], rect[2], rect[3], step);
    } else if (j.contains("spiral")) {
        const json& r = j["spiral"];
        glm::vec2 c;
        const bool ok = r.is_object() && r.contains("centre") && readPoint(r["centre"], c) &&
                        r.contains("radius") && r["radius"].is_number() &&
                        r["radius"].get<float>() > 0 && r["radius"].get<float>() <= 65536 &&
                        r.contains("step") && r["step"].is_number() &&
                        r["step"].get<float>() >= 1 &&
                        r["radius"].get<float>() / r["step"].get<float>() <= 10000;
        if (!ok)
            errors.push_back(
                where +
                ": \"spiral\" needs \"centre\": [x, y], \"radius\" in (0, 65536] and \"step\" >= 1 "
                "(at most 10000 turns)");
        else
            e.points = spiralPath(c, r["radius"].get<float>(), r["step"].get<float>());
    } else {
        errors.push_back(where + ": path needs \"points\", \"raster\" or \"spiral\"");
    }
}

/// How many frames a path takes: its "frames", or its length at a "speed" (after the points).
void parsePathDuration(const json& j, const std::string& where, SessionEvent& e,
                       std::vector<std::string>& errors) {
    if (j.contains("frames")) {
        if (j["frames"].is_number_unsigned() && j["frames"].get<uint64_t>() >= 1 &&
            j["frames"].get<uint64_t>() <= kMaxFrames)
            e.frames = j["frames"].get<uint64_t>();
        else
            errors.push_back(where + ": \"frames\" must be 1.." + std::to_string(kMaxFrames));
    } else if (j.contains("speed")) {
        if (j["speed"].is_number() && j["speed"].get<double>() >= 1e-3)
            e.frames = std::clamp<uint64_t>(
                uint64_t(std::ceil(pathLength(e.points) / j["speed"].get<float>())), 1, kMaxFrames);
        else
            errors.push_back(where + ": \"speed\" must be pixels per frame > 0");
    }
}

/// {"op": "addTexture", "name": ..., "path": ..., "kind": "stroke" | "image"}: the picture's
/// header is read now, so a missing, unreadable or oversized file is reported with the rest.
void parseAddTextureEvent(const json& j, const std::string& where,
                          const std::filesystem::path& base, SessionEvent& e,
                          std::vector<std::string>& errors) {
    if (j.contains("name") && j["name"].is_string() && !j["name"].get<std::string>().empty())
        e.name = j["name"].get<std::string>();
    else
        errors.push_back(where + ": addTexture needs a \"name\"");
    const std::string kind = j.value("kind", std::string("stroke"));
    if (kind != "stroke" && kind != "image")
        errors.push_back(where + ": \"kind\" must be \"stroke\" or \"image\"");
    e.image = kind == "image";
    if (!j.contains("path") || !j["path"].is_string()) {
        errors.push_back(where + ": addTexture needs a \"path\"");
        return;
    }
    e.file = j["path"].get<std::string>();
    if (e.file.is_relative())
        e.file = base / e.file;
    try {
        int w = 0, h = 0, c = 0;
        readImageSize(e.file, w, h, c);
        if (w > kMaxTextureSourceSide || h > kMaxTextureSourceSide)
            errors.push_back(where + ": " + e.file.string() + " is " + std::to_string(w) + "x" +
                             std::to_string(h) + ", larger than a texture may be made from (" +
                             std::to_string(kMaxTextureSourceSide) + " a side)");
    } catch (const InputError& err) {
        errors.push_back(where + ": " + err.what());
    }
}

void parsePathEvent(const json& j, const std::string& where, SessionEvent& e,
                    std::vector<std::string>& errors) {
    readEventUser(j, where, e, errors);
    if (j.contains("contact") && j["contact"].is_number_unsigned())
        e.contact = j["contact"].get<uint32_t>();
    else
        errors.push_back(where + ": path needs a \"contact\" id");
    parsePathPoints(j, where, e, errors);
    parsePathDuration(j, where, e, errors);
}

/// A key the event's op does not read is a problem: {"op": "loadImage", "into": ...} must not
/// quietly load into the colour buffer.
void reportUnknownEventKeys(const json& j, const std::string& where, SessionOp op,
                            std::vector<std::string>& errors) {
    const std::string at = where + ".";
    switch (op) {
    case SessionOp::AddLayer:
        return reportUnknownKeys(j, at, {"op", "at", "name", "defaults"}, errors);
    case SessionOp::MoveLayer:
        return reportUnknownKeys(j, at, {"op", "at", "layer", "to"}, errors);
    case SessionOp::RemoveLayer:
    case SessionOp::ActivateLayer:
    case SessionOp::ShowLayer:
    case SessionOp::HideLayer:
        return reportUnknownKeys(j, at, {"op", "at", "layer"}, errors);
    case SessionOp::Tool:
        return reportUnknownKeys(j, at, {"op", "at", "user", "settings"}, errors);
    case SessionOp::Parameters:
        return reportUnknownKeys(j, at, {"op", "at", "set"}, errors);
    case SessionOp::LoadImage:
        return reportUnknownKeys(
            j, at,
            {"op", "at", "path", "fit", "blur", "into", "strength", "tensorScale", "sizeRange"},
            errors);
    case SessionOp::Path:
        return reportUnknownKeys(
            j, at, {"op", "at", "user", "contact", "points", "raster", "spiral", "frames", "speed"},
            errors);
    case SessionOp::AddTexture:
        return reportUnknownKeys(j, at, {"op", "at", "name", "path", "kind"}, errors);
    }
}

/// The fields of one event that its op reads.
void parseEventFields(const json& j, const std::string& where, const std::filesystem::path& base,
                      const Session& s, SessionEvent& e, std::vector<std::string>& errors) {
    reportUnknownEventKeys(j, where, e.op, errors);
    switch (e.op) {
    case SessionOp::AddLayer:
        parseAddLayerEvent(j, where, e, errors);
        break;
    case SessionOp::MoveLayer:
        parseMoveLayerEvent(j, where, e, errors);
        break;
    case SessionOp::RemoveLayer:
    case SessionOp::ActivateLayer:
    case SessionOp::ShowLayer:
    case SessionOp::HideLayer:
        readEventLayer(j, where, e, errors);
        break;
    case SessionOp::Tool:
        parseToolEvent(j, where, s, e, errors);
        break;
    case SessionOp::Parameters:
        parseParametersEvent(j, where, e, errors);
        break;
    case SessionOp::LoadImage:
        parseLoadImageEvent(j, where, base, e, errors);
        break;
    case SessionOp::Path:
        parsePathEvent(j, where, e, errors);
        break;
    case SessionOp::AddTexture:
        parseAddTextureEvent(j, where, base, e, errors);
        break;
    }
}

/// One entry of "events"; false when it is no event at all (not an object, or an unknown
/// "op"): it is left out, its problem noted.
bool parseSessionEvent(const json& j, const std::string& where, const std::filesystem::path& base,
                       const Session& s, SessionEvent& e, std::vector<std::string>& errors) {
    if (!j.is_object()) {
        errors.push_back(where + " must be an object");
        return false;
    }
    const std::string opName =
        j.contains("op") && j["op"].is_string() ? j["op"].get<std::string>() : std::string();
    const OpName* op = std::find_if(std::begin(kOps), std::end(kOps),
                                    [&](const OpName& o) { return opName == o.name; });
    if (op == std::end(kOps)) {
        errors.push_back(where + ": unknown \"op\" " +
                         (j.contains("op") ? j["op"].dump() : "(missing)"));
        return false;
    }
    e.op = op->op;
    if (j.contains("at")) {
        if (j["at"].is_number_unsigned() && j["at"].get<uint64_t>() <= kMaxFrames)
            e.at = j["at"].get<uint64_t>();
        else
            errors.push_back(where + ": \"at\" must be a frame number up to " +
                             std::to_string(kMaxFrames));
    }
    parseEventFields(j, where, base, s, e, errors);
    return true;
}

/// "events", in file order (sorted by frame once every problem is known).
void parseSessionEvents(const json& events, const std::filesystem::path& base, Session& s,
                        std::vector<std::string>& errors) {
    for (size_t i = 0; i < events.size(); ++i) {
        const std::string where = "events[" + std::to_string(i) + "]";
        SessionEvent e;
        if (parseSessionEvent(events[i], where, base, s, e, errors))
            s.events.push_back(std::move(e));
    }
}

} // namespace

static Session parseSessionDocument(const json& doc, const std::filesystem::path& file);

Session parseSession(const std::string& text, const std::filesystem::path& file) {
    json doc = json::parse(text, nullptr, false);
    if (doc.is_discarded()) {
        // Re-parse with exceptions for the position of the error.
        try {
            const json again = json::parse(text);
            (void)again;
        } catch (const json::exception& e) {
            throw InputError(file, std::string("not valid JSON: ") + e.what());
        }
        throw InputError(file, "not valid JSON");
    }
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != "npr-session")
        throw InputError(file, "not a session (missing \"format\": \"npr-session\")");
    if (!doc.contains("version") || doc["version"] != 1)
        throw InputError(file, "unsupported session version " +
                                   (doc.contains("version") ? doc["version"].dump() : "(none)"));
    try {
        return parseSessionDocument(doc, file);
    } catch (const json::exception& e) {
        // Every access above is type-checked; this is the net under that promise.
        throw InputError(file, std::string("malformed session: ") + e.what());
    }
}

Session parseSessionDocument(const json& doc, const std::filesystem::path& file) {
    std::vector<std::string> errors;
    Session s;
    s.file = file;
    const std::filesystem::path base = file.parent_path();
    reportUnknownKeys(doc, "",
                      {"format", "version", "description", "canvas", "background", "interface",
                       "textures", "events"},
                      errors);
    if (doc.contains("canvas"))
        readCanvasConfig(doc["canvas"], s.canvas, errors);
    else if (const std::string problem = validateCanvasConfig(s.canvas); !problem.empty())
        errors.push_back("canvas: " + problem);
    if (doc.contains("background"))
        parseSessionBackground(doc["background"], base, s, errors);
    if (doc.contains("interface"))
        parseSessionInterface(doc["interface"], s, errors);
    if (doc.contains("textures"))
        parseSessionTextures(doc["textures"], base, s, errors);
    if (!doc.contains("events") || !doc["events"].is_array()) {
        errors.push_back("missing \"events\" array");
    } else {
        parseSessionEvents(doc["events"], base, s, errors);
    }
    throwIfProblems(file, errors);
    std::stable_sort(s.events.begin(), s.events.end(),
                     [](const SessionEvent& a, const SessionEvent& b) { return a.at < b.at; });
    for (const auto& e : s.events)
        s.length = std::max(s.length, e.at + (e.op == SessionOp::Path ? e.frames + 1 : 1));
    return s;
}

Session loadSession(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(file, "no such session file");
    std::ifstream in(file);
    if (!in)
        throw InputError(file, "cannot open");
    std::stringstream text;
    text << in.rdbuf();
    return parseSession(text.str(), file);
}

} // namespace npr
