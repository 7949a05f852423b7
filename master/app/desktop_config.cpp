// Desktop config parsing and validation.
#include "app/desktop_config.h"

#include "canvas/canvas_json.h"
#include "core/error.h"
#include "core/json_file.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace npr {

using nlohmann::json;

DesktopConfig loadDesktopConfig(const std::filesystem::path& file) {
    const json doc = readJsonFile(file, "npr-config", "config");
    std::error_code ec;
    if (!doc.contains("version") || doc["version"] != 1)
        throw InputError(file, "unsupported config version");
    DesktopConfig c;
    std::vector<std::string> errors;
    const std::filesystem::path base = file.parent_path();
    auto integer = [&](const json& j, const char* where, const char* key, int& out, int lo, int hi) {
        if (!j.contains(key)) return;
        if (j[key].is_number_integer() && j[key].get<int64_t>() >= lo && j[key].get<int64_t>() <= hi) out = j[key].get<int>();
        else errors.push_back(std::string(where) + "." + key + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    };
    auto boolean = [&](const json& j, const char* where, const char* key, bool& out) {
        if (!j.contains(key)) return;
        if (j[key].is_boolean()) out = j[key].get<bool>();
        else errors.push_back(std::string(where) + "." + key + " must be true or false");
    };
    auto path = [&](const json& j, const char* key, std::filesystem::path& out, bool mustExist) {
        if (!j.contains(key)) return;
        if (!j[key].is_string()) {
            errors.push_back(std::string(key) + " must be a path");
            return;
        }
        out = j[key].get<std::string>();
        if (out.is_relative()) out = base / out;
        if (mustExist && !std::filesystem::exists(out, ec)) errors.push_back(std::string(key) + ": " + out.string() + " does not exist");
    };
    try {
        if (doc.contains("canvas")) readCanvasConfig(doc["canvas"], c.canvas, errors);
        if (doc.contains("window")) {
            const json& j = doc["window"];
            if (!j.is_object()) errors.push_back("window must be an object");
            else {
                if (j.contains("title")) {
                    if (j["title"].is_string()) c.window.title = j["title"].get<std::string>();
                    else errors.push_back("window.title must be a string");
                }
                integer(j, "window", "width", c.window.width, 64, 16384);
                integer(j, "window", "height", c.window.height, 64, 16384);
                integer(j, "window", "monitor", c.window.monitor, 0, 64);
                boolean(j, "window", "fullscreen", c.window.fullscreen);
                boolean(j, "window", "vsync", c.window.vsync);
            }
        }
        path(doc, "sourceImage", c.sourceImage, true);
        path(doc, "documentDir", c.documentDir, false);
        path(doc, "backgroundImage", c.backgroundImage, true);
        if (doc.contains("sourceBlur")) {
            if (doc["sourceBlur"].is_number() && doc["sourceBlur"].get<double>() >= 0) c.sourceBlur = doc["sourceBlur"].get<float>();
            else errors.push_back("sourceBlur must be a number >= 0");
        }
        if (doc.contains("strokeTextures")) {
            const json& t = doc["strokeTextures"];
            if (!t.is_object()) errors.push_back("strokeTextures must map names to image files");
            else
                for (auto it = t.begin(); it != t.end(); ++it) {
                    if (!it.value().is_string()) {
                        errors.push_back("strokeTextures." + it.key() + " must be a path");
                        continue;
                    }
                    std::filesystem::path p = it.value().get<std::string>();
                    if (p.is_relative()) p = base / p;
                    c.strokeTextures.emplace_back(it.key(), p); // unreadable ones are reported at load
                }
        }
    } catch (const json::exception& e) {
        errors.push_back(std::string("malformed: ") + e.what());
    }
    if (doc.contains("undo")) {
        const json& u = doc["undo"];
        if (u.is_boolean()) {
            c.undo = u.get<bool>();
        } else if (!u.is_object()) {
            errors.push_back("undo must be false or {\"levels\": 50.., \"memoryMiB\": ..}");
        } else {
            for (const auto& [k, v] : u.items())
                if (k != "levels" && k != "memoryMiB") errors.push_back("undo." + k + " is not a setting (levels, memoryMiB)");
            integer(u, "undo", "levels", c.undoOptions.levels, 1, 100000);
            int mib = int(c.undoOptions.memoryBytes >> 20);
            integer(u, "undo", "memoryMiB", mib, 16, 1 << 20);
            c.undoOptions.memoryBytes = size_t(mib) << 20;
        }
    }
    c.interface = ui::singlePalette(c.canvas.width, c.canvas.height);
    ui::readInterfaceSection(doc, c.canvas.width, c.canvas.height, c.interface, errors);
    throwIfProblems(file, errors);
    return c;
}

} // namespace npr
