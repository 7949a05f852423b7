// The render node: joins the master, keeps a replica from a snapshot and the deltas that
// follow it, renders its tile, says READY and presents at SWAP.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace npr {

struct NodeOptions {
    std::filesystem::path config;
    int tile = 0;                     ///< a tile id of the config, or kWholeCanvas
    std::string masterHost;           ///< overrides the config's master host
    bool headless = false;            ///< no window even with a display
    std::filesystem::path dump;       ///< every presented frame as frame-NNNNNN.png
    std::string dumpFormat = "png";   ///< the dumps' file type (an extension OpenImageIO writes)
    std::filesystem::path lastFrame;  ///< the last presented frame, written on exit (+ .json)
    std::filesystem::path presentLog; ///< "frame hash microseconds" per presented frame
    std::string pattern;              ///< show a set-up pattern instead of joining the master
    /// Textures received from the master, one file each named by its hash (relative: under
    /// the working folder)
    std::filesystem::path textureCache = "texture-cache";
};
inline constexpr int kWholeCanvas = -1;
/// The exit code of a node the status page asked to restart: not 0, so npr-wall and systemd
/// start it again.
inline constexpr int kExitToRestart = 75;

/// Runs until the master says bye (or the window closes); returns the exit code. Test hooks
/// come from the environment, not from here (render_node/test_hooks.h).
int runNode(const NodeOptions& options);

} // namespace npr
