// npr-wall: a whole wall on this machine (the simulated cluster): the master and one render
// node process per tile, restarting a node that dies; with --out, each tile's last frame and
// wall.png. The work is master/supervisor/ (runWall).
#include "supervisor/wall_run.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
    CLI::App app{"npr-wall: runs a whole wall on this machine: npr-master and one npr-render-node "
                 "per tile of the config,\n"
                 "restarting a node that dies. On a real cluster run the same binaries one per "
                 "machine (docs/DEPLOY.md).\n"
                 "Example: npr-wall --config configs/small-2x2.json --session "
                 "configs/sessions/figure1.json --headless --out out/wall"};
    npr::WallRunOptions o;
    app.add_option("--config", o.config, "Wall config (canvas, wall.master, wall.tiles)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--session", o.session, "Scripted session for the master to play")
        ->check(CLI::ExistingFile);
    app.add_option(
        "--frames", o.frames,
        "Frames to run (default: the session's length; without a session, until Ctrl-C)");
    app.add_flag("--headless", o.headless, "No windows: every tile renders offscreen");
    app.add_option(
        "--out", o.out,
        "Write each tile's last frame (tile-ID.png), wall.png and master-stats.json here");
    app.add_flag("--stats", o.stats,
                 "Print the wall's statistics at the end (JSON on stdout; input to present, p50 "
                 "and p99, on stderr)");
    app.add_option("--save", o.save,
                   "The master writes the final canvas here as a document folder");
    app.add_flag(
        "--reference", o.reference,
        "Also run a node drawing the whole canvas at canvas resolution (reference.png in --out)");
    app.add_flag("--trace", o.trace,
                 "With --out: the master's state hash per frame (master.hash) and every tile's "
                 "presented frames (present-ID.log)");
    app.add_flag("--netns", o.netns,
                 "Run the master and every node in a Linux network namespace of its own, joined by "
                 "a bridge (each its own TCP/IP stack and address, as on a cluster); needs root");
    app.add_option("--link-rate", o.linkRate,
                   "With --netns: cap every link (tc tbf rate, e.g. 100mbit, 1gbit)");
    app.add_option("--start-delay", o.startDelay,
                   "Longest wait for the tiles to join before the first frame, seconds")
        ->default_val(10);
    app.add_option("--log-level", o.logLevel, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(o.logLevel));
    spdlog::set_pattern("[%H:%M:%S.%e] [wall] [%l] %v");
    return npr::runWall(o);
}
