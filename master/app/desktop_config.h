// The desktop config file: canvas, window, source image, document folder; validated whole.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "interface/interface.h"

#include "canvas/canvas.h"
#include "render/glfw_window.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace npr {

struct DesktopConfig {
    CanvasConfig canvas;
    WindowOptions window;
    std::filesystem::path sourceImage; ///< loaded into the first layer at start (and by I)
    float sourceBlur = 2.0f;
    std::filesystem::path documentDir;     ///< S saves here, O opens from here
    std::filesystem::path backgroundImage; ///< a picture behind every layer
    /// Watched for the artists' pictures: stroke textures, and image primitives in images/
    std::filesystem::path textureDir;
    std::vector<std::pair<std::string, std::filesystem::path>> strokeTextures; ///< user textures
    /// The palettes ("interface"); one at the bottom left when the config places none.
    ui::InterfaceState interface;
    bool hasInterface =
        false; ///< the config has an interface section (a wall without one has no palettes)
    /// "undo": {"levels": 64, "memoryMiB": 512}; "undo": false turns it off.
    bool undo = true;
    UndoOptions undoOptions;
};

/// The canvas, window, pictures, textures, undo and palettes of a config already read
/// (master_config.h reads the file once); problems are added to `problems`. Relative paths
/// are resolved against the config's folder.
DesktopConfig parseDesktopConfig(const nlohmann::json& doc, const std::filesystem::path& file,
                                 std::vector<std::string>& problems);

} // namespace npr
