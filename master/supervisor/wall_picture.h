// wall.png: what the whole wall showed, from the tiles' last frames. Plain tiles are placed at
// their canvas rectangles; calibrated tiles are projector pictures (warped, blended, lifted),
// so their picture is the light they would put on the table, simulated.
#pragma once

#include "image/image_io.h"
#include "wall/wall_config.h"

#include <filesystem>
#include <vector>

namespace npr {

/// The tiles placed at their rectangles (a missing picture, empty, leaves its place clear).
Image placeTiles(const WallConfig& wall, const std::vector<Image>& tiles);

/// Reads `out`/tile-ID.png of every tile and writes `out`/wall.png; a tile that wrote no
/// picture is logged and left out. False when there was nothing to write.
bool writeWallPicture(const WallConfig& wall, const std::filesystem::path& out);

} // namespace npr
