// Desktop config parsing and validation.
#include "app/desktop_config.h"

#include "canvas/canvas_json.h"
#include "core/error.h"
#include "core/json_keys.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace npr {

using nlohmann::json;

namespace {

// An integer setting `where.key` within lo..hi, when it is there.
void readInteger(const json& j, const char* where, const char* key, int& out, int lo, int hi,
                 std::vector<std::string>& errors) {
    if (!j.contains(key))
        return;
    if (j[key].is_number_integer() && j[key].get<int64_t>() >= lo && j[key].get<int64_t>() <= hi)
        out = j[key].get<int>();
    else
        errors.push_back(std::string(where) + "." + key + " must be an integer in " +
                         std::to_string(lo) + ".." + std::to_string(hi));
}

void readBoolean(const json& j, const char* where, const char* key, bool& out,
                 std::vector<std::string>& errors) {
    if (!j.contains(key))
        return;
    if (j[key].is_boolean())
        out = j[key].get<bool>();
    else
        errors.push_back(std::string(where) + "." + key + " must be true or false");
}

// A path setting, resolved against `base` (the config's folder) when relative.
void readPath(const json& j, const char* key, std::filesystem::path& out, bool mustExist,
              const std::filesystem::path& base, std::vector<std::string>& errors) {
    if (!j.contains(key))
        return;
    if (!j[key].is_string()) {
        errors.push_back(std::string(key) + " must be a path");
        return;
    }
    out = j[key].get<std::string>();
    if (out.is_relative())
        out = base / out;
    std::error_code ec;
    if (mustExist && !std::filesystem::exists(out, ec))
        errors.push_back(std::string(key) + ": " + out.string() + " does not exist");
}

void readWindowSection(const json& j, WindowOptions& window, std::vector<std::string>& errors) {
    if (!j.is_object()) {
        errors.push_back("window must be an object");
        return;
    }
    reportUnknownKeys(j, "window.", {"title", "width", "height", "monitor", "fullscreen", "vsync"},
                      errors);
    if (j.contains("title")) {
        if (j["title"].is_string())
            window.title = j["title"].get<std::string>();
        else
            errors.push_back("window.title must be a string");
    }
    readInteger(j, "window", "width", window.width, 64, 16384, errors);
    readInteger(j, "window", "height", window.height, 64, 16384, errors);
    readInteger(j, "window", "monitor", window.monitor, 0, 64, errors);
    readBoolean(j, "window", "fullscreen", window.fullscreen, errors);
    readBoolean(j, "window", "vsync", window.vsync, errors);
}

// The source and background pictures, the document folder and the source's blur.
void readPictures(const json& doc, const std::filesystem::path& base, DesktopConfig& c,
                  std::vector<std::string>& errors) {
    readPath(doc, "sourceImage", c.sourceImage, true, base, errors);
    readPath(doc, "documentDir", c.documentDir, false, base, errors);
    readPath(doc, "backgroundImage", c.backgroundImage, true, base, errors);
    readPath(doc, "textureDir", c.textureDir, false, base, errors);
    std::error_code ec;
    if (!c.textureDir.empty() && std::filesystem::exists(c.textureDir, ec) &&
        !std::filesystem::is_directory(c.textureDir, ec))
        errors.push_back("textureDir: " + c.textureDir.string() +
                         " is not a folder (pictures are dropped into a folder)");
    if (doc.contains("sourceBlur")) {
        if (doc["sourceBlur"].is_number() && doc["sourceBlur"].get<double>() >= 0)
            c.sourceBlur = doc["sourceBlur"].get<float>();
        else
            errors.push_back("sourceBlur must be a number >= 0");
    }
}

void readStrokeTextures(const json& t, const std::filesystem::path& base, DesktopConfig& c,
                        std::vector<std::string>& errors) {
    if (!t.is_object()) {
        errors.push_back("strokeTextures must map names to image files");
        return;
    }
    for (auto it = t.begin(); it != t.end(); ++it) {
        if (!it.value().is_string()) {
            errors.push_back("strokeTextures." + it.key() + " must be a path");
            continue;
        }
        std::filesystem::path p = it.value().get<std::string>();
        if (p.is_relative())
            p = base / p;
        c.strokeTextures.emplace_back(it.key(), p); // unreadable ones are reported at load
    }
}

void readUndoSection(const json& u, DesktopConfig& c, std::vector<std::string>& errors) {
    if (u.is_boolean()) {
        c.undo = u.get<bool>();
    } else if (!u.is_object()) {
        errors.push_back("undo must be false or {\"levels\": 50.., \"memoryMiB\": ..}");
    } else {
        for (const auto& [k, v] : u.items())
            if (k != "levels" && k != "memoryMiB")
                errors.push_back("undo." + k + " is not a setting (levels, memoryMiB)");
        readInteger(u, "undo", "levels", c.undoOptions.levels, 1, 100000, errors);
        int mib = int(c.undoOptions.memoryBytes >> 20);
        readInteger(u, "undo", "memoryMiB", mib, 16, 1 << 20, errors);
        c.undoOptions.memoryBytes = size_t(mib) << 20;
    }
}

} // namespace

DesktopConfig parseDesktopConfig(const json& doc, const std::filesystem::path& file,
                                 std::vector<std::string>& errors) {
    DesktopConfig c;
    const std::filesystem::path base = file.parent_path();
    try {
        if (doc.contains("canvas"))
            readCanvasConfig(doc["canvas"], c.canvas, errors);
        if (doc.contains("window"))
            readWindowSection(doc["window"], c.window, errors);
        readPictures(doc, base, c, errors);
        if (doc.contains("strokeTextures"))
            readStrokeTextures(doc["strokeTextures"], base, c, errors);
    } catch (const json::exception& e) {
        errors.push_back(std::string("malformed: ") + e.what());
    }
    if (doc.contains("undo"))
        readUndoSection(doc["undo"], c, errors);
    c.interface = ui::singlePalette(c.canvas.width, c.canvas.height);
    c.hasInterface = doc.contains("interface");
    ui::readInterfaceSection(doc, c.canvas.width, c.canvas.height, c.interface, errors);
    if (!c.sourceImage.empty()) // the palette's "process > picture" loads the source image
        c.interface.picture = c.sourceImage.string(), c.interface.pictureBlur = c.sourceBlur;
    return c;
}

} // namespace npr
