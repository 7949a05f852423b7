// The render node's side of calibration: the tile's calibration (from the config's MPCDI
// file or the layout) handed to shared/render's warp-and-blend pass, reloaded when the file
// changes, the previous one kept when the new one is bad.
#pragma once

#include "calibration/wall_calibration.h"
#include "render/warp_blend_pass.h"

#include <array>
#include <filesystem>
#include <optional>

namespace npr {

/// The pass's plain arrays for one tile.
PassCalibration toPass(const calib::TileCalibration& tile);

/// Where a point of the projector's picture (0..1 across the framebuffer, y down) shows the
/// canvas: through the pass's warp (none: the plain tile), into the tile's rectangle. Nothing
/// where the warp leaves the projector dark.
std::optional<std::array<float, 2>>
framebufferToCanvas(const PassCalibration* pass, const TileConfig& tile, double fx, double fy);

/// Watches the calibration a config names for one tile: the config file itself (an
/// `npr-calibrate import` points it at a new file and moves the tile's rectangle) and the
/// MPCDI file it names (a new capture written over the old one).
class TileCalibrationSource {
  public:
    TileCalibrationSource(const WallConfig& wall, int tile);
    /// The first load: the config's calibration, or the layout's blend when that fails (the
    /// error is logged); nothing when the config has no calibration section.
    std::optional<PassCalibration> initial();
    struct Update {
        std::optional<PassCalibration> pass; ///< empty: the calibration section was removed
        TileConfig tile; ///< the tile as the config now says (its rect may move)
    };
    /// A new calibration when the config or the MPCDI file changed since the last look and
    /// reads well; a bad file is logged and nothing is returned (the wall keeps what it shows).
    std::optional<Update> poll();
    const std::string& source() const { return source_; }
    /// The last load's error (empty when it read well).
    const std::string& error() const { return error_; }
    /// The next poll reads the files again, changed or not.
    void forgetStamps() { configStamp_ = {}, mpcdiStamp_ = {}; }

  private:
    std::optional<PassCalibration> load(const WallConfig& wall);
    WallConfig wall_;
    int tile_;
    std::filesystem::file_time_type configStamp_{}, mpcdiStamp_{};
    std::string source_, error_;
};

} // namespace npr
