// The render node's side of calibration: the tile's calibration (from the config's MPCDI
// file or the layout) handed to shared/render's warp-and-blend pass, reloaded when the file
// changes, the previous one kept when the new one is bad.
#pragma once

#include "render/warp_blend_pass.h"
#include "wall_calibration.h"

#include <filesystem>
#include <optional>

namespace npr {

/// The pass's plain arrays for one tile.
PassCalibration toPass(const calib::TileCalibration& tile);

/// Watches the calibration a config names for one tile.
class TileCalibrationSource {
public:
    TileCalibrationSource(const WallConfig& wall, int tile);
    /// The first load: the config's calibration, or the layout's blend when that fails (the
    /// error is logged); nothing when the config has no calibration section.
    std::optional<PassCalibration> initial();
    /// A new calibration when the MPCDI file changed since the last look and reads well; a
    /// bad file is logged and nothing is returned (the wall keeps what it shows).
    std::optional<PassCalibration> poll();
    const std::string& source() const { return source_; }

private:
    std::optional<PassCalibration> load();
    const WallConfig& wall_;
    int tile_;
    std::filesystem::file_time_type stamp_{};
    std::string source_;
};

} // namespace npr
