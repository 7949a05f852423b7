// The master of a wall: the canvas (from a session or the config), stepped at the wall's
// rate, each step broadcast to the render nodes through the swap barrier.
#pragma once

#include <cstdint>
#include <filesystem>

namespace npr {

struct MasterConfig;

struct WallMasterOptions {
    std::filesystem::path config;    ///< a config with a wall section
    std::filesystem::path session;   ///< scripted gestures to play (optional)
    uint64_t frames = 0;             ///< 0: the session's length, or until stopped without one
    std::filesystem::path statsJson; ///< wall statistics at the end
    std::filesystem::path hashLog;   ///< "frame hash" per frame (tests)
    std::filesystem::path save;      ///< the final canvas as a document
    double startDelaySeconds = 0;    ///< longest wait for the tiles to join before the first frame
    bool headless = false;           ///< no master window even with a display
    std::filesystem::path resume;    ///< a journal folder to resume from (after a crash)
};

/// `config` is `options.config` as loadMasterConfig read it (with a wall section).
int runWallMaster(const MasterConfig& config, const WallMasterOptions& options);

} // namespace npr
