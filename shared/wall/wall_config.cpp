// Wall config parsing and validation.
#include "wall/wall_config.h"

#include "core/error.h"
#include "core/json_file.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace npr {

using nlohmann::json;

const TileConfig* WallConfig::tile(int id) const {
    for (const TileConfig& t : tiles)
        if (t.id == id) return &t;
    return nullptr;
}

std::string WallConfig::publishEndpoint(const std::string& host) const {
    return "tcp://" + (host.empty() ? masterHost : host) + ":" + std::to_string(publishPort);
}
std::string WallConfig::controlEndpoint(const std::string& host) const {
    return "tcp://" + (host.empty() ? masterHost : host) + ":" + std::to_string(controlPort);
}

WallConfig loadWallConfig(const std::filesystem::path& file) {
    const json doc = readJsonFile(file, "npr-config", "config");
    WallConfig c;
    c.file = file;
    std::vector<std::string> errors;
    const std::filesystem::path base = file.parent_path();
    const auto integer = [&](const json& j, const std::string& where, const char* key, int& out, int lo, int hi) {
        if (!j.contains(key)) return;
        if (j[key].is_number_integer() && j[key].get<int64_t>() >= lo && j[key].get<int64_t>() <= hi) out = j[key].get<int>();
        else errors.push_back(where + key + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    };
    const auto number = [&](const json& j, const std::string& where, const char* key, double& out, double lo, double hi) {
        if (!j.contains(key)) return;
        if (j[key].is_number() && j[key].get<double>() >= lo && j[key].get<double>() <= hi) out = j[key].get<double>();
        else {
            std::ostringstream range;
            range << lo << ".." << hi;
            errors.push_back(where + key + " must be a number in " + range.str());
        }
    };
    const auto path = [&](const json& j, const std::string& where, const char* key, std::filesystem::path& out) {
        if (!j.contains(key)) return;
        if (!j[key].is_string() || j[key].get<std::string>().empty()) {
            errors.push_back(where + key + " must be a path");
            return;
        }
        out = j[key].get<std::string>();
        if (out.is_relative()) out = base / out;
    };
    c.canvasWidth = 2800, c.canvasHeight = 2100;
    if (doc.contains("canvas") && doc["canvas"].is_object()) {
        integer(doc["canvas"], "canvas.", "width", c.canvasWidth, 1, 32768);
        integer(doc["canvas"], "canvas.", "height", c.canvasHeight, 1, 32768);
    }
    if (!doc.contains("wall")) return c;
    const json& w = doc["wall"];
    if (!w.is_object()) throw InputError(file, "wall must be an object");
    if (w.contains("master")) {
        const json& m = w["master"];
        if (!m.is_object()) errors.push_back("wall.master must be an object");
        else {
            if (m.contains("host")) {
                if (m["host"].is_string() && !m["host"].get<std::string>().empty()) c.masterHost = m["host"].get<std::string>();
                else errors.push_back("wall.master.host must be a host name or address");
            }
            integer(m, "wall.master.", "publishPort", c.publishPort, 1, 65535);
            integer(m, "wall.master.", "controlPort", c.controlPort, 1, 65535);
            if (c.publishPort == c.controlPort) errors.push_back("wall.master.publishPort and controlPort must differ");
        }
    }
    number(w, "wall.", "rate", c.rate, 1, 240);
    integer(w, "wall.", "barrierTimeoutMs", c.barrierTimeoutMs, 1, 60000);
    integer(w, "wall.", "heartbeatMs", c.heartbeatMs, 10, 60000);
    integer(w, "wall.", "heartbeatTimeoutMs", c.heartbeatTimeoutMs, 50, 600000);
    if (c.heartbeatTimeoutMs <= c.heartbeatMs) errors.push_back("wall.heartbeatTimeoutMs must be longer than wall.heartbeatMs");
    if (w.contains("security")) {
        const json& s = w["security"];
        if (!s.is_object()) errors.push_back("wall.security must be an object");
        else {
            path(s, "wall.security.", "masterKeys", c.masterKeys);
            path(s, "wall.security.", "nodeKeys", c.nodeKeys);
            if (c.masterKeys.empty() != c.nodeKeys.empty())
                errors.push_back("wall.security needs both masterKeys and nodeKeys (npr-master --gen-keys DIR writes them)");
        }
    }
    if (w.contains("journal")) {
        const json& j = w["journal"];
        if (!j.is_object()) errors.push_back("wall.journal must be an object");
        else {
            path(j, "wall.journal.", "dir", c.journalDir);
            number(j, "wall.journal.", "checkpointSeconds", c.checkpointSeconds, 0.1, 3600);
            if (j.contains("keepHistory")) {
                if (j["keepHistory"].is_boolean()) c.journalKeepHistory = j["keepHistory"].get<bool>();
                else errors.push_back("wall.journal.keepHistory must be true or false");
            }
        }
    }
    if (!w.contains("tiles") || !w["tiles"].is_array() || w["tiles"].empty()) errors.push_back("wall.tiles must list at least one tile");
    else {
        std::set<int> ids;
        for (size_t i = 0; i < w["tiles"].size(); ++i) {
            const json& t = w["tiles"][i];
            const std::string where = "wall.tiles[" + std::to_string(i) + "].";
            if (!t.is_object()) {
                errors.push_back(where.substr(0, where.size() - 1) + " must be an object");
                continue;
            }
            TileConfig tile;
            tile.id = int(i);
            integer(t, where, "id", tile.id, 0, 1023);
            if (!ids.insert(tile.id).second) errors.push_back(where + "id " + std::to_string(tile.id) + " is used by another tile");
            if (!t.contains("rect") || !t["rect"].is_array() || t["rect"].size() != 4 ||
                !std::all_of(t["rect"].begin(), t["rect"].end(), [](const json& v) { return v.is_number_integer(); }))
                errors.push_back(where + "rect must be [x, y, width, height] in canvas pixels");
            else {
                // As 64-bit numbers first: nothing is truncated, no sum overflows.
                const int64_t x = t["rect"][0].get<int64_t>(), y = t["rect"][1].get<int64_t>();
                const int64_t w = t["rect"][2].get<int64_t>(), h = t["rect"][3].get<int64_t>();
                const bool inside = w > 0 && h > 0 && x >= 0 && y >= 0 && x <= c.canvasWidth && y <= c.canvasHeight &&
                                    w <= c.canvasWidth - x && h <= c.canvasHeight - y;
                if (inside) tile.x = int(x), tile.y = int(y), tile.width = int(w), tile.height = int(h);
                if (!inside)
                    errors.push_back(where + "rect [" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(w) + ", " +
                                     std::to_string(h) + "] is not inside the " +
                                     std::to_string(c.canvasWidth) + "x" + std::to_string(c.canvasHeight) + " canvas");
            }
            tile.outputWidth = tile.width, tile.outputHeight = tile.height;
            if (t.contains("output")) {
                const json& o = t["output"];
                if (!o.is_object()) errors.push_back(where + "output must be an object");
                else {
                    integer(o, where + "output.", "width", tile.outputWidth, 16, 16384);
                    integer(o, where + "output.", "height", tile.outputHeight, 16, 16384);
                    integer(o, where + "output.", "monitor", tile.monitor, 0, 64);
                    if (o.contains("fullscreen")) {
                        if (o["fullscreen"].is_boolean()) tile.fullscreen = o["fullscreen"].get<bool>();
                        else errors.push_back(where + "output.fullscreen must be true or false");
                    }
                }
            }
            if (t.contains("host")) {
                if (t["host"].is_string()) tile.host = t["host"].get<std::string>();
                else errors.push_back(where + "host must be a host name or address");
            }
            tile.region = "tile" + std::to_string(tile.id);
            if (t.contains("region")) {
                if (t["region"].is_string() && !t["region"].get<std::string>().empty()) tile.region = t["region"].get<std::string>();
                else errors.push_back(where + "region must be the id of a region of the calibration's MPCDI file");
            }
            c.tiles.push_back(tile);
        }
    }
    if (w.contains("calibration")) {
        const json& k = w["calibration"];
        CalibrationConfig& cal = c.calibration;
        if (!k.is_object()) errors.push_back("wall.calibration must be an object");
        else {
            cal.present = true;
            if (k.contains("blend")) {
                const json& b = k["blend"];
                if (!b.is_object()) errors.push_back("wall.calibration.blend must be an object");
                else {
                    number(b, "wall.calibration.blend.", "a", cal.blendA, 0.01, 0.99);
                    number(b, "wall.calibration.blend.", "p", cal.blendP, 0.1, 16);
                    number(b, "wall.calibration.blend.", "gamma", cal.gamma, 0.5, 4);
                    number(b, "wall.calibration.blend.", "contentGamma", cal.contentGamma, 0.5, 4);
                    number(b, "wall.calibration.blend.", "blackLevel", cal.blackLevel, 0, 0.2);
                    number(b, "wall.calibration.blend.", "mapScale", cal.mapScale, 0.01, 1);
                    path(b, "wall.calibration.blend.", "response", cal.response);
                }
            }
            path(k, "wall.calibration.", "mpcdi", cal.mpcdi);
            for (auto [key, flag] : {std::pair{"lenient", &cal.mpcdiLenient}, std::pair{"pfmTopFirst", &cal.pfmTopFirst}}) {
                if (!k.contains(key)) continue;
                if (k[key].is_boolean()) *flag = k[key].get<bool>();
                else errors.push_back(std::string("wall.calibration.") + key + " must be true or false");
            }
            if (k.contains("touch")) {
                const json& t = k["touch"];
                const bool ok = t.is_object() && t.contains("sensorToCanvas") && t["sensorToCanvas"].is_array() &&
                                t["sensorToCanvas"].size() == 9 &&
                                std::all_of(t["sensorToCanvas"].begin(), t["sensorToCanvas"].end(), [](const json& v) { return v.is_number(); });
                if (!ok) errors.push_back("wall.calibration.touch.sensorToCanvas must be 9 numbers (npr-calibrate touch writes it)");
                else {
                    for (const json& v : t["sensorToCanvas"]) cal.touch.push_back(v.get<double>());
                    number(t, "wall.calibration.touch.", "rmsError", cal.touchRmsError, 0, 1e6);
                }
            }
        }
    }
    throwIfProblems(file, errors);
    return c;
}

} // namespace npr
