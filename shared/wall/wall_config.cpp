// Wall config parsing and validation.
#include "wall/wall_config.h"

#include "protocol/buffer_image.h"

#include "core/error.h"
#include "core/json_file.h"
#include "core/json_keys.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace npr {

using nlohmann::json;

const char* toString(SwapSyncMode mode) {
    switch (mode) {
    case SwapSyncMode::Software:
        return "software";
    case SwapSyncMode::Hardware:
        return "hardware";
    case SwapSyncMode::Auto:
        break;
    }
    return "auto";
}

const TileConfig* WallConfig::tile(int id) const {
    for (const TileConfig& t : tiles)
        if (t.id == id)
            return &t;
    return nullptr;
}

std::string WallConfig::publishEndpoint(const std::string& host) const {
    return "tcp://" + (host.empty() ? masterHost : host) + ":" + std::to_string(publishPort);
}
std::string WallConfig::controlEndpoint(const std::string& host) const {
    return "tcp://" + (host.empty() ? masterHost : host) + ":" + std::to_string(controlPort);
}

namespace {

/// The wall section, part by part, every problem collected.
struct WallParser {
    WallConfig& c;
    std::vector<std::string>& errors;
    std::filesystem::path base; ///< relative paths are relative to the config's folder

    void integer(const json& j, const std::string& where, const char* key, int& out, int lo,
                 int hi) {
        if (!j.contains(key))
            return;
        if (j[key].is_number_integer() && j[key].get<int64_t>() >= lo &&
            j[key].get<int64_t>() <= hi)
            out = j[key].get<int>();
        else
            errors.push_back(where + key + " must be an integer in " + std::to_string(lo) + ".." +
                             std::to_string(hi));
    }
    void number(const json& j, const std::string& where, const char* key, double& out, double lo,
                double hi) {
        if (!j.contains(key))
            return;
        if (j[key].is_number() && j[key].get<double>() >= lo && j[key].get<double>() <= hi) {
            out = j[key].get<double>();
            return;
        }
        std::ostringstream range;
        range << lo << ".." << hi;
        errors.push_back(where + key + " must be a number in " + range.str());
    }
    void boolean(const json& j, const std::string& where, const char* key, bool& out) {
        if (!j.contains(key))
            return;
        if (j[key].is_boolean())
            out = j[key].get<bool>();
        else
            errors.push_back(where + key + " must be true or false");
    }
    void path(const json& j, const std::string& where, const char* key,
              std::filesystem::path& out) {
        if (!j.contains(key))
            return;
        if (!j[key].is_string() || j[key].get<std::string>().empty()) {
            errors.push_back(where + key + " must be a path");
            return;
        }
        out = j[key].get<std::string>();
        if (out.is_relative())
            out = base / out;
    }
    /// The object at `key` of `j`, or nullptr (absent, or not an object: that is a problem).
    const json* section(const json& j, const std::string& where, const char* key) {
        if (!j.contains(key))
            return nullptr;
        if (j[key].is_object())
            return &j[key];
        errors.push_back(where + key + " must be an object");
        return nullptr;
    }

    void master(const json& w) {
        const json* m = section(w, "wall.", "master");
        if (!m)
            return;
        reportUnknownKeys(*m, "wall.master.", {"host", "publishPort", "controlPort"}, errors);
        if (m->contains("host")) {
            const json& h = (*m)["host"];
            if (h.is_string() && !h.get<std::string>().empty())
                c.masterHost = h.get<std::string>();
            else
                errors.push_back("wall.master.host must be a host name or address");
        }
        integer(*m, "wall.master.", "publishPort", c.publishPort, 1, 65535);
        integer(*m, "wall.master.", "controlPort", c.controlPort, 1, 65535);
        if (c.publishPort == c.controlPort)
            errors.push_back("wall.master.publishPort and controlPort must differ");
    }

    void timing(const json& w) {
        number(w, "wall.", "rate", c.rate, 1, 240);
        integer(w, "wall.", "barrierTimeoutMs", c.barrierTimeoutMs, 1, 60000);
        integer(w, "wall.", "heartbeatMs", c.heartbeatMs, 10, 60000);
        integer(w, "wall.", "heartbeatTimeoutMs", c.heartbeatTimeoutMs, 50, 600000);
        if (c.heartbeatTimeoutMs <= c.heartbeatMs)
            errors.push_back("wall.heartbeatTimeoutMs must be longer than wall.heartbeatMs");
        if (!w.contains("swapSync"))
            return;
        const std::string mode = w["swapSync"].is_string() ? w["swapSync"].get<std::string>() : "";
        if (mode == "auto")
            c.swapSync = SwapSyncMode::Auto;
        else if (mode == "software")
            c.swapSync = SwapSyncMode::Software;
        else if (mode == "hardware")
            c.swapSync = SwapSyncMode::Hardware;
        else
            errors.push_back("wall.swapSync must be \"auto\", \"software\" or \"hardware\"");
    }

    void security(const json& w) {
        const json* s = section(w, "wall.", "security");
        if (!s)
            return;
        reportUnknownKeys(*s, "wall.security.", {"masterKeys", "nodeKeys"}, errors);
        path(*s, "wall.security.", "masterKeys", c.masterKeys);
        path(*s, "wall.security.", "nodeKeys", c.nodeKeys);
        if (c.masterKeys.empty() != c.nodeKeys.empty())
            errors.push_back("wall.security needs both masterKeys and nodeKeys (npr-master "
                             "--gen-keys DIR writes them)");
    }

    void journal(const json& w) {
        const json* j = section(w, "wall.", "journal");
        if (!j)
            return;
        reportUnknownKeys(*j, "wall.journal.", {"dir", "checkpointSeconds", "keepHistory"}, errors);
        path(*j, "wall.journal.", "dir", c.journalDir);
        number(*j, "wall.journal.", "checkpointSeconds", c.checkpointSeconds, 0.1, 3600);
        boolean(*j, "wall.journal.", "keepHistory", c.journalKeepHistory);
    }

    void rect(const json& t, const std::string& where, TileConfig& tile) {
        if (!t.contains("rect") || !t["rect"].is_array() || t["rect"].size() != 4 ||
            !std::all_of(t["rect"].begin(), t["rect"].end(),
                         [](const json& v) { return v.is_number_integer(); })) {
            errors.push_back(where + "rect must be [x, y, width, height] in canvas pixels");
            return;
        }
        // As 64-bit numbers first: nothing is truncated, no sum overflows.
        const int64_t x = t["rect"][0].get<int64_t>(), y = t["rect"][1].get<int64_t>();
        const int64_t w = t["rect"][2].get<int64_t>(), h = t["rect"][3].get<int64_t>();
        const bool inside = w > 0 && h > 0 && x >= 0 && y >= 0 && x <= c.canvasWidth &&
                            y <= c.canvasHeight && w <= c.canvasWidth - x &&
                            h <= c.canvasHeight - y;
        if (inside)
            tile.x = int(x), tile.y = int(y), tile.width = int(w), tile.height = int(h);
        else
            errors.push_back(where + "rect [" + std::to_string(x) + ", " + std::to_string(y) +
                             ", " + std::to_string(w) + ", " + std::to_string(h) +
                             "] is not inside the " + std::to_string(c.canvasWidth) + "x" +
                             std::to_string(c.canvasHeight) + " canvas");
    }

    void output(const json& t, const std::string& where, TileConfig& tile) {
        tile.outputWidth = tile.width, tile.outputHeight = tile.height;
        const json* o = section(t, where, "output");
        if (!o)
            return;
        reportUnknownKeys(*o, where + "output.", {"width", "height", "monitor", "fullscreen"},
                          errors);
        integer(*o, where + "output.", "width", tile.outputWidth, 16, 16384);
        integer(*o, where + "output.", "height", tile.outputHeight, 16, 16384);
        integer(*o, where + "output.", "monitor", tile.monitor, 0, 64);
        boolean(*o, where + "output.", "fullscreen", tile.fullscreen);
    }

    void tile(const json& t, size_t i, std::set<int>& ids) {
        const std::string where = "wall.tiles[" + std::to_string(i) + "].";
        if (!t.is_object())
            return errors.push_back(where.substr(0, where.size() - 1) + " must be an object");
        reportUnknownKeys(t, where, {"id", "rect", "output", "host", "region", "show"}, errors);
        TileConfig tile;
        tile.id = int(i);
        integer(t, where, "id", tile.id, 0, 1023);
        if (!ids.insert(tile.id).second)
            errors.push_back(where + "id " + std::to_string(tile.id) + " is used by another tile");
        rect(t, where, tile);
        output(t, where, tile);
        if (t.contains("host")) {
            if (t["host"].is_string())
                tile.host = t["host"].get<std::string>();
            else
                errors.push_back(where + "host must be a host name or address");
        }
        tile.region = "tile" + std::to_string(tile.id);
        if (t.contains("region")) {
            if (t["region"].is_string() && !t["region"].get<std::string>().empty())
                tile.region = t["region"].get<std::string>();
            else
                errors.push_back(
                    where + "region must be the id of a region of the calibration's MPCDI file");
        }
        show(t, where, tile);
        c.tiles.push_back(tile);
    }

    void show(const json& t, const std::string& where, TileConfig& tile) {
        if (!t.contains("show"))
            return;
        const std::string text = t["show"].is_string() ? t["show"].get<std::string>() : "";
        const std::string prefix = "buffer:";
        if (text == "canvas")
            return;
        if (text.rfind(prefix, 0) == 0)
            if (const auto view = bufferViewIndex(text.substr(prefix.size())))
                return void(tile.showBuffer = *view);
        errors.push_back(where +
                         "show must be \"canvas\" or \"buffer:\" and one of colour, "
                         "size, orientation, shape, motion, got " +
                         t["show"].dump());
    }

    void tiles(const json& w) {
        if (!w.contains("tiles") || !w["tiles"].is_array() || w["tiles"].empty())
            return errors.push_back("wall.tiles must list at least one tile");
        std::set<int> ids;
        for (size_t i = 0; i < w["tiles"].size(); ++i)
            tile(w["tiles"][i], i, ids);
    }

    void blend(const json& k) {
        const json* b = section(k, "wall.calibration.", "blend");
        if (!b)
            return;
        const std::string where = "wall.calibration.blend.";
        reportUnknownKeys(*b, where,
                          {"a", "p", "gamma", "contentGamma", "blackLevel", "mapScale", "response"},
                          errors);
        CalibrationConfig& cal = c.calibration;
        number(*b, where, "a", cal.blendA, 0.01, 0.99);
        number(*b, where, "p", cal.blendP, 0.1, 16);
        number(*b, where, "gamma", cal.gamma, 0.5, 4);
        number(*b, where, "contentGamma", cal.contentGamma, 0.5, 4);
        number(*b, where, "blackLevel", cal.blackLevel, 0, 0.2);
        number(*b, where, "mapScale", cal.mapScale, 0.01, 1);
        path(*b, where, "response", cal.response);
    }

    void touch(const json& k) {
        if (!k.contains("touch"))
            return;
        const json& t = k["touch"];
        const bool ok = t.is_object() && t.contains("sensorToCanvas") &&
                        t["sensorToCanvas"].is_array() && t["sensorToCanvas"].size() == 9 &&
                        std::all_of(t["sensorToCanvas"].begin(), t["sensorToCanvas"].end(),
                                    [](const json& v) { return v.is_number(); });
        if (!ok)
            return errors.push_back("wall.calibration.touch.sensorToCanvas must be 9 numbers "
                                    "(npr-calibrate touch writes it)");
        reportUnknownKeys(t, "wall.calibration.touch.", {"sensorToCanvas", "rmsError", "targets"},
                          errors);
        for (const json& v : t["sensorToCanvas"])
            c.calibration.touch.push_back(v.get<double>());
        number(t, "wall.calibration.touch.", "rmsError", c.calibration.touchRmsError, 0, 1e6);
    }

    void calibration(const json& w) {
        const json* k = section(w, "wall.", "calibration");
        if (!k)
            return;
        reportUnknownKeys(*k, "wall.calibration.",
                          {"blend", "mpcdi", "lenient", "pfmTopFirst", "touch"}, errors);
        c.calibration.present = true;
        blend(*k);
        path(*k, "wall.calibration.", "mpcdi", c.calibration.mpcdi);
        boolean(*k, "wall.calibration.", "lenient", c.calibration.mpcdiLenient);
        boolean(*k, "wall.calibration.", "pfmTopFirst", c.calibration.pfmTopFirst);
        touch(*k);
    }

    void regions(const json& w) {
        const json* r = section(w, "wall.", "regions");
        if (!r)
            return;
        reportUnknownKeys(*r, "wall.regions.", {"margin", "smallestMargin"}, errors);
        number(*r, "wall.regions.", "margin", c.regionMargin, 1, 100000);
        number(*r, "wall.regions.", "smallestMargin", c.regionSmallestMargin, 1, 100000);
        if (c.regionSmallestMargin > c.regionMargin)
            errors.push_back("wall.regions.smallestMargin must not exceed wall.regions.margin");
    }

    void listen(const json& o) {
        if (!o.contains("listen"))
            return;
        const std::string text = o["listen"].is_string() ? o["listen"].get<std::string>() : "?";
        OperatorConfig& op = c.operatorPage;
        if (text.empty()) {
            op.enabled = false;
            return;
        }
        const size_t colon = text.rfind(':');
        int port = -1;
        if (colon != std::string::npos && colon > 0 && colon + 1 < text.size() &&
            text.find_first_not_of("0123456789", colon + 1) == std::string::npos &&
            text.size() - colon <= 6)
            port = std::stoi(text.substr(colon + 1));
        if (port < 0 || port > 65535)
            return errors.push_back(
                "wall.operator.listen must be \"host:port\" (\"127.0.0.1:8470\"; "
                "\"\" turns the status page off), not \"" +
                text + "\"");
        op.host = text.substr(0, colon);
        if (op.host.size() > 2 && op.host.front() == '[' && op.host.back() == ']')
            op.host = op.host.substr(1, op.host.size() - 2);
        op.port = port;
    }

    void operatorPage(const json& w) {
        const json* o = section(w, "wall.", "operator");
        if (!o)
            return;
        reportUnknownKeys(*o, "wall.operator.", {"listen", "tokenFile", "maxStreams", "webDir"},
                          errors);
        listen(*o);
        path(*o, "wall.operator.", "tokenFile", c.operatorPage.tokenFile);
        path(*o, "wall.operator.", "webDir", c.operatorPage.webDir);
        integer(*o, "wall.operator.", "maxStreams", c.operatorPage.maxStreams, 1, 64);
    }

    void wall(const json& w) {
        reportUnknownKeys(w, "wall.",
                          {"master", "rate", "barrierTimeoutMs", "heartbeatMs",
                           "heartbeatTimeoutMs", "swapSync", "security", "journal", "tiles",
                           "calibration", "regions", "operator"},
                          errors);
        master(w);
        timing(w);
        regions(w);
        security(w);
        journal(w);
        tiles(w);
        calibration(w);
        operatorPage(w);
        if (!c.tiles.empty() && c.regionSmallestMargin <= c.regionMargin) {
            try {
                (void)c.regionGrid();
            } catch (const std::invalid_argument& e) {
                errors.push_back(std::string("wall.regions: ") + e.what());
            }
        }
    }
};

} // namespace

WallConfig parseWallConfig(const json& doc, const std::filesystem::path& file,
                           std::vector<std::string>& errors, bool canvasReported) {
    WallConfig c;
    c.file = file;
    WallParser parser{c, errors, file.parent_path()};
    c.canvasWidth = 2800, c.canvasHeight = 2100;
    if (doc.contains("canvas") && doc["canvas"].is_object()) {
        std::vector<std::string> canvasProblems; // reported by the caller's canvas section
        WallParser canvas{c, canvasReported ? canvasProblems : errors, file.parent_path()};
        canvas.integer(doc["canvas"], "canvas.", "width", c.canvasWidth, 1, 32768);
        canvas.integer(doc["canvas"], "canvas.", "height", c.canvasHeight, 1, 32768);
    }
    if (!doc.contains("wall"))
        return c;
    if (!doc["wall"].is_object())
        errors.push_back("wall must be an object");
    else
        parser.wall(doc["wall"]);
    return c;
}

RegionGrid WallConfig::regionGrid() const {
    std::vector<CanvasRect> rects;
    for (const TileConfig& t : tiles)
        if (t.showBuffer < 0) // a tile given over to a buffer holds no primitives
            rects.push_back({float(t.x), float(t.y), float(t.width), float(t.height)});
    if (rects.empty())
        rects.push_back({0, 0, float(canvasWidth), float(canvasHeight)});
    return RegionGrid(rects, float(regionSmallestMargin), float(regionMargin));
}

WallConfig loadWallConfig(const std::filesystem::path& file) {
    const json doc = readJsonFile(file, "npr-config", "config");
    std::vector<std::string> errors;
    WallConfig c = parseWallConfig(doc, file, errors);
    throwIfProblems(file, errors);
    return c;
}

} // namespace npr
