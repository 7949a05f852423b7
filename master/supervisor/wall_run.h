// npr-wall's run: the master and one render node per tile of the config on this machine
// (the simulated cluster), supervised; then each tile's last frame, wall.png and the stats.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace npr {

struct WallRunOptions {
    std::filesystem::path config, session, out, save;
    bool headless = false;
    bool stats = false;     ///< print the master's stats (JSON on stdout) and the latency in words
    bool reference = false; ///< also a node drawing the whole canvas (reference.png)
    bool trace = false;     ///< with out: master.hash and present-ID.log
    bool netns = false;     ///< every process in a network namespace of its own (root only)
    std::string linkRate;   ///< with netns: every link capped (tc rate syntax, "100mbit")
    uint64_t frames = 0;
    std::string logLevel = "info";
    double startDelay = 10;
};

/// Runs the wall until the master finishes (or SIGINT/SIGTERM); returns the master's exit
/// code, 1 for a config that cannot run a wall.
int runWall(const WallRunOptions& options);

} // namespace npr
