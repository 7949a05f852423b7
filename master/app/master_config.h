// The master's config: one file, read once, every section validated together so a
// technician sees every problem of every section in one list (npr-master --check).
// Sections: canvas and window (desktop_config.h), wall (shared/wall), input, interface.
#pragma once

#include "app/desktop_config.h"
#include "input/input_config.h"
#include "interface/interface.h"
#include "wall/wall_config.h"

#include <filesystem>

namespace npr {

struct MasterConfig {
    std::filesystem::path file;
    DesktopConfig desktop; ///< canvas, window, pictures, textures, undo, the desktop's palettes
    WallConfig wall;       ///< no tiles: a desktop config
    input::InputConfig input;
    ui::InterfaceState interface; ///< the wall's palettes: the config's, or none
};

/// Reads `file` once and validates every section; one InputError naming the file lists
/// every problem (unknown keys too). Relative paths are resolved against its folder.
MasterConfig loadMasterConfig(const std::filesystem::path& file);

} // namespace npr
