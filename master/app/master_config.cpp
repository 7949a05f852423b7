// loadMasterConfig: the file once, every section into one list of problems.
#include "app/master_config.h"

#include "core/error.h"
#include "core/json_file.h"
#include "core/json_keys.h"

#include <nlohmann/json.hpp>

namespace npr {

MasterConfig loadMasterConfig(const std::filesystem::path& file) {
    const nlohmann::json doc = readJsonFile(file, "npr-config", "config");
    if (!doc.contains("version") || doc["version"] != 1)
        throw InputError(file, "unsupported config version");
    std::vector<std::string> problems;
    reportUnknownKeys(doc, "",
                      {"format", "version", "canvas", "window", "sourceImage", "sourceBlur",
                       "documentDir", "backgroundImage", "strokeTextures", "textureDir", "undo",
                       "interface", "wall", "input"},
                      problems);
    MasterConfig c;
    c.file = file;
    c.desktop = parseDesktopConfig(doc, file, problems);
    c.wall = parseWallConfig(doc, file, problems, true); // the desktop's parse checked the canvas
    c.input = input::parseInputConfig(doc, file, c.wall.calibration.touch, c.wall.canvasWidth,
                                      c.wall.canvasHeight, problems);
    if (c.desktop.hasInterface) {
        // The same section the desktop read (its problems are listed already), without the
        // desktop's default palette: a wall without palettes in its config has none.
        std::vector<std::string> again;
        ui::readInterfaceSection(doc, c.wall.canvasWidth, c.wall.canvasHeight, c.interface, again);
        c.interface.picture = c.desktop.interface.picture;
        c.interface.pictureBlur = c.desktop.interface.pictureBlur;
    }
    throwIfProblems(file, problems);
    return c;
}

} // namespace npr
