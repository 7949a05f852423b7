// Input config parsing and validation.
#include "input/input_config.h"

#include "core/error.h"
#include "core/json_file.h"
#include "core/json_keys.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace npr::input {

const char* toString(SourceType type) {
    switch (type) {
    case SourceType::Hid:
        return "hid";
    case SourceType::HidReplay:
        return "hid-replay";
    case SourceType::Tuio:
        return "tuio";
    }
    return "?";
}

namespace {

using nlohmann::json;

/// An optional true-or-false field of a source.
void readSourceFlag(const json& s, const char* key, const std::string& where, bool& out,
                    std::vector<std::string>& errors) {
    if (!s.contains(key))
        return;
    if (s[key].is_boolean())
        out = s[key].get<bool>();
    else
        errors.push_back(where + "." + key + " must be true or false");
}

void readHidSource(const json& s, const std::string& where, SourceConfig& src,
                   std::vector<std::string>& errors) {
    if (s.contains("device") && s["device"].is_string() && !s["device"].get<std::string>().empty())
        src.device = s["device"];
    else
        errors.push_back(
            where +
            ".device must be VID:PID in hex (npr-input list shows them) or a /dev/hidrawN path");
    readSourceFlag(s, "setInputMode", where, src.setInputMode, errors);
}

/// A hid-replay source; its "file" is resolved against the config's folder.
void readHidReplaySource(const json& s, const std::string& where, const std::filesystem::path& file,
                         SourceConfig& src, std::vector<std::string>& errors) {
    if (s.contains("file") && s["file"].is_string() && !s["file"].get<std::string>().empty()) {
        src.file = s["file"].get<std::string>();
        if (src.file.is_relative())
            src.file = file.parent_path() / src.file;
        if (!std::filesystem::exists(src.file))
            errors.push_back(where + ".file " + src.file.string() + " does not exist");
    } else {
        errors.push_back(where + ".file must name a hid-recorder file");
    }
    if (s.contains("pace")) {
        if (s["pace"] == "recorded" || s["pace"] == "fast")
            src.fast = s["pace"] == "fast";
        else
            errors.push_back(where + ".pace must be \"recorded\" or \"fast\"");
    }
    readSourceFlag(s, "loop", where, src.loop, errors);
}

/// A TUIO source; `ports` holds those of the TUIO sources before it (no two may share one).
void readTuioSource(const json& s, const std::string& where, std::set<int>& ports,
                    SourceConfig& src, std::vector<std::string>& errors) {
    if (s.contains("port")) {
        if (s["port"].is_number_integer() && s["port"].get<int64_t>() >= 1 &&
            s["port"].get<int64_t>() <= 65535)
            src.port = s["port"];
        else
            errors.push_back(where + ".port must be a UDP port 1..65535");
    }
    if (!ports.insert(src.port).second)
        errors.push_back(where + ".port " + std::to_string(src.port) +
                         " is used by another TUIO source");
    readSourceFlag(s, "objects", where, src.objects, errors);
}

/// The fields every kind of source has: its user slot, filtering and release timeout.
void readCommonSourceFields(const json& s, const std::string& where, SourceConfig& src,
                            std::vector<std::string>& errors) {
    if (s.contains("user")) {
        if (s["user"].is_number_integer() && s["user"].get<int64_t>() >= 0 &&
            s["user"].get<int64_t>() < 8)
            src.user = s["user"];
        else
            errors.push_back(where + ".user must be a user slot 0..7");
    }
    readSourceFlag(s, "filter", where, src.filter, errors);
    readSourceFlag(s, "keepPalms", where, src.keepPalms, errors);
    if (s.contains("releaseTimeout")) {
        if (s["releaseTimeout"].is_number() && s["releaseTimeout"].get<double>() >= 0.01 &&
            s["releaseTimeout"].get<double>() <= 60)
            src.releaseTimeout = s["releaseTimeout"];
        else
            errors.push_back(where + ".releaseTimeout must be 0.01..60 seconds");
    }
}

/// "map": where the sensor lands on the canvas (the whole canvas unless it says otherwise).
void readSourceMap(const json& s, const std::string& where,
                   const std::vector<double>& touchCalibration, int canvasWidth, int canvasHeight,
                   SourceConfig& src, std::vector<std::string>& errors) {
    const double w = canvasWidth, h = canvasHeight;
    src.toCanvas = {w, 0, 0, 0, h, 0, 0, 0, 1};
    if (!s.contains("map"))
        return;
    const json& m = s["map"];
    if (m == "canvas") {
    } else if (m == "calibration") {
        src.mapName = "calibration";
        if (touchCalibration.size() == 9)
            std::copy(touchCalibration.begin(), touchCalibration.end(), src.toCanvas.begin());
        else
            errors.push_back(where +
                             ".map is \"calibration\" but the config has no wall.calibration.touch "
                             "(npr-calibrate touch writes it)");
    } else if (m.is_array() && m.size() == 4 &&
               std::all_of(m.begin(), m.end(), [](const json& v) { return v.is_number(); })) {
        const double x = m[0], y = m[1], rw = m[2], rh = m[3];
        if (rw > 0 && rh > 0)
            src.toCanvas = {rw, 0, x, 0, rh, y, 0, 0, 1}, src.mapName = "rect";
        else
            errors.push_back(where + ".map rectangle needs a positive width and height");
    } else {
        errors.push_back(
            where +
            ".map must be \"canvas\", \"calibration\" or [x, y, width, height] in canvas pixels");
    }
}

/// A source's "type"; false (the problem noted) when it names none this build knows.
bool readSourceType(const json& s, const std::string& where, SourceConfig& src,
                    std::vector<std::string>& errors) {
    const std::string type =
        s.contains("type") && s["type"].is_string() ? s["type"].get<std::string>() : "";
    if (type == "hid")
        src.type = SourceType::Hid;
    else if (type == "hid-replay")
        src.type = SourceType::HidReplay;
    else if (type == "tuio")
        src.type = SourceType::Tuio;
    else {
        errors.push_back(where + ".type must be \"hid\", \"hid-replay\" or \"tuio\"");
        return false;
    }
    return true;
}

/// The keys a source of this type may have.
void reportUnknownSourceKeys(const json& s, const std::string& where, SourceType type,
                             std::vector<std::string>& errors) {
    switch (type) {
    case SourceType::Hid:
        reportUnknownKeys(s, where + ".",
                          {"type", "device", "setInputMode", "user", "filter", "keepPalms",
                           "releaseTimeout", "map"},
                          errors);
        return;
    case SourceType::HidReplay:
        reportUnknownKeys(s, where + ".",
                          {"type", "file", "pace", "loop", "user", "filter", "keepPalms",
                           "releaseTimeout", "map"},
                          errors);
        return;
    case SourceType::Tuio:
        reportUnknownKeys(
            s, where + ".",
            {"type", "port", "objects", "user", "filter", "keepPalms", "releaseTimeout", "map"},
            errors);
        return;
    }
}

} // namespace

InputConfig parseInputConfig(const json& doc, const std::filesystem::path& file,
                             const std::vector<double>& touchCalibration, int canvasWidth,
                             int canvasHeight, std::vector<std::string>& errors) {
    InputConfig c;
    if (!doc.contains("input"))
        return c;
    const json& in = doc["input"];
    if (!in.is_object()) {
        errors.push_back("input must be an object");
        return c;
    }
    reportUnknownKeys(in, "input.", {"windows", "sources"}, errors);
    if (in.contains("windows")) {
        if (in["windows"].is_boolean())
            c.windows = in["windows"].get<bool>();
        else
            errors.push_back("input.windows must be true or false");
    }
    if (in.contains("sources") && !in["sources"].is_array())
        errors.push_back("input.sources must be a list of sources");
    const json sources =
        in.contains("sources") && in["sources"].is_array() ? in["sources"] : json::array();
    std::set<int> ports;
    for (size_t i = 0; i < sources.size(); ++i) {
        const json& s = sources[i];
        const std::string where = "input.sources[" + std::to_string(i) + "]";
        if (!s.is_object()) {
            errors.push_back(where + " must be an object");
            continue;
        }
        SourceConfig src;
        if (!readSourceType(s, where, src, errors))
            continue;
        reportUnknownSourceKeys(s, where, src.type, errors);
        switch (src.type) {
        case SourceType::Hid:
            readHidSource(s, where, src, errors);
            break;
        case SourceType::HidReplay:
            readHidReplaySource(s, where, file, src, errors);
            break;
        case SourceType::Tuio:
            readTuioSource(s, where, ports, src, errors);
            break;
        }
        readCommonSourceFields(s, where, src, errors);
        readSourceMap(s, where, touchCalibration, canvasWidth, canvasHeight, src, errors);
        c.sources.push_back(src);
    }
    return c;
}

InputConfig loadInputConfig(const std::filesystem::path& file,
                            const std::vector<double>& touchCalibration, int canvasWidth,
                            int canvasHeight) {
    const json doc = readJsonFile(file, "npr-config", "config");
    std::vector<std::string> errors;
    InputConfig c =
        parseInputConfig(doc, file, touchCalibration, canvasWidth, canvasHeight, errors);
    throwIfProblems(file, errors);
    return c;
}

} // namespace npr::input
