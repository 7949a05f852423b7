// The desktop config file: canvas, window, source image, document folder; validated whole.
#pragma once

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
    std::filesystem::path documentDir; ///< S saves here, O opens from here
    std::filesystem::path backgroundImage; ///< a picture behind every layer
    std::vector<std::pair<std::string, std::filesystem::path>> strokeTextures; ///< user textures
    /// The palettes ("interface"); one at the bottom left when the config places none.
    ui::InterfaceState interface;
    /// "undo": {"levels": 64, "memoryMiB": 512}; "undo": false turns it off.
    bool undo = true;
    UndoOptions undoOptions;
};

/// Reads a config; every problem is reported at once in one InputError naming the file.
/// Relative paths are resolved against the config's folder.
DesktopConfig loadDesktopConfig(const std::filesystem::path& file);

} // namespace npr
