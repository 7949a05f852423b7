// npr-master: the canvas's owner. Parses the command line and hands over to the library
// (app/master_program.h chooses the mode).
#include "app/desktop.h"
#include "app/master_program.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>

int main(int argc, char** argv) {
    CLI::App app{
        std::string(
            "npr-master: runs the NPR canvas (layers of rendering primitives over interaction "
            "buffers).\n"
            "Desktop: npr-master --config configs/desktop.json (a window; the mouse paints).\n"
            "Headless: npr-master --session configs/sessions/figure1.json --headless --save "
            "out/doc "
            "--stats-json out/stats.json --render out/figure1.png\n"
            "Print: npr-master --document out/doc --render out/print.tif --size 16800x12600 (the "
            "primitives drawn again)\n"
            "Time-lapse: npr-master --timelapse /var/lib/npr-wall/journal --out out/timelapse "
            "--every 30 --size 1400x1050\n") +
        npr::kDesktopKeys};
    npr::MasterProgramOptions o;
    npr::HeadlessOptions& options = o.headless;
    std::string level = "info";
    std::filesystem::path genKeys;
    app.add_option("--dump", o.dump,
                   "Desktop mode: write every presented frame to this folder (frame-NNNNNN.png)");
    app.add_option("--config", o.config,
                   "Desktop config (canvas, window, source image, document folder)")
        ->check(CLI::ExistingFile);
    app.add_option("--session", options.session, "Scripted session (JSON gestures) to play")
        ->check(CLI::ExistingFile);
    app.add_flag("--headless", o.noWindow,
                 "Play --session without a window (and, with a wall config, no master window)");
    app.add_option("--frames", options.frames,
                   "Frames to run (default: until the session's last event ends)");
    app.add_option("--save", options.save, "Write the final canvas as a document folder");
    app.add_option("--stats-json", options.statsJson,
                   "Write run statistics (primitives per layer, step times, dirty tiles)");
    app.add_option("--render", options.render,
                   "Render the end state to an image (PNG, EXR, ... by extension)");
    app.add_option(
           "--size", o.size,
           "Size of --render, WIDTHxHEIGHT, up to 65536x65536 (above 4096 drawn in tiles: a print)")
        ->default_val("1400x1050");
    app.add_option("--show-buffer", options.showBuffer,
                   "With --render (of a --session --headless or a --document): draw the active "
                   "layer's buffer instead "
                   "of the canvas (colour, size, orientation, shape, motion)")
        ->check(CLI::IsMember({"colour", "color", "size", "orientation", "shape", "motion"}));
    app.add_option("--document", options.document,
                   "Render this saved document (a folder --save wrote) with --render and --size")
        ->check(CLI::ExistingDirectory);
    app.add_option("--log-level", level, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    app.add_flag("--check", o.check, "Validate --config (every problem at once) and exit");
    app.add_option("--resume", o.resume,
                   "Wall mode: rebuild the canvas from this journal folder after a crash; "
                   "\"auto\": from wall.journal.dir if it "
                   "holds a checkpoint, else start afresh (what the systemd unit does)");
    app.add_option("--gen-keys", genKeys,
                   "Write a CURVE key set (master.keys, node.keys) into this folder (default: "
                   "keys) and exit")
        ->expected(0, 1);
    app.add_option("--hash-log", o.hashLog,
                   "Wall mode: append \"frame state-hash\" for every frame (for tests)");
    app.add_option("--start-delay", o.startDelay,
                   "Wall mode: seconds to let nodes join before the first frame")
        ->check(CLI::Range(0.0, 600.0));
    app.add_option("--timelapse", o.timelapse.journal,
                   "Replay this journal folder (wall.journal.dir) from its start and write a "
                   "picture every --every frames "
                   "into --out (frame-NNNNNN.png, --size each)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--out", o.timelapse.out,
                   "--timelapse: the folder for the image sequence (default: timelapse)");
    app.add_option("--every", o.timelapse.every,
                   "--timelapse: canvas frames between pictures (default 30)")
        ->check(CLI::Range(1, 1000000));
    CLI11_PARSE(app, argc, argv);
    if (app.count("--gen-keys"))
        o.genKeys = genKeys;
    spdlog::set_level(spdlog::level::from_str(level));
    return npr::runMasterProgram(std::move(o));
}
