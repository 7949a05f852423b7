// npr-master: the canvas's owner. Parses the command line and hands over to the library.
#include "app/desktop.h"
#include "app/desktop_config.h"
#include "app/headless.h"
#include "app/timelapse.h"
#include "app/wall_master.h"
#include "input/input_config.h"
#include "journal/journal.h"
#include "core/error.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

int main(int argc, char** argv) {
    CLI::App app{std::string("npr-master: runs the NPR canvas (layers of rendering primitives over interaction buffers).\n"
                 "Desktop: npr-master --config configs/desktop.json (a window; the mouse paints).\n"
                 "Headless: npr-master --session configs/sessions/figure1.json --headless --save out/doc "
                 "--stats-json out/stats.json --render out/figure1.png\n"
                 "Print: npr-master --document out/doc --render out/print.tif --size 16800x12600 (the primitives drawn again)\n"
                 "Time-lapse: npr-master --timelapse /var/lib/npr-wall/journal --out out/timelapse --every 30 --size 1400x1050\n") +
                 npr::kDesktopKeys};
    std::filesystem::path config;
    std::filesystem::path dump;
    app.add_option("--dump", dump, "Desktop mode: write every presented frame to this folder (frame-NNNNNN.png)");
    app.add_option("--config", config, "Desktop config (canvas, window, source image, document folder)")
        ->check(CLI::ExistingFile);
    npr::HeadlessOptions options;
    bool headless = false;
    std::string level = "info";
    app.add_option("--session", options.session, "Scripted session (JSON gestures) to play")->check(CLI::ExistingFile);
    app.add_flag("--headless", headless, "Play --session without a window (and, with a wall config, no master window)");
    app.add_option("--frames", options.frames, "Frames to run (default: until the session's last event ends)");
    app.add_option("--save", options.save, "Write the final canvas as a document folder");
    app.add_option("--stats-json", options.statsJson, "Write run statistics (primitives per layer, step times, dirty tiles)");
    app.add_option("--render", options.render, "Render the end state to an image (PNG, EXR, ... by extension)");
    std::string size = "1400x1050";
    app.add_option("--size", size, "Size of --render, WIDTHxHEIGHT, up to 65536x65536 (above 4096 drawn in tiles: a print)")
        ->default_val("1400x1050");
    app.add_option("--document", options.document, "Render this saved document (a folder --save wrote) with --render and --size")
        ->check(CLI::ExistingDirectory);
    app.add_option("--log-level", level, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    std::filesystem::path genKeys, hashLog, resume;
    bool check = false;
    app.add_flag("--check", check, "Validate --config (every problem at once) and exit");
    app.add_option("--resume", resume,
                   "Wall mode: rebuild the canvas from this journal folder after a crash; \"auto\": from wall.journal.dir if it "
                   "holds a checkpoint, else start afresh (what the systemd unit does)");
    double startDelay = 0;
    app.add_option("--gen-keys", genKeys, "Write a CURVE key set (master.keys, node.keys) into this folder (default: keys) and exit")
        ->expected(0, 1);
    app.add_option("--hash-log", hashLog, "Wall mode: append \"frame state-hash\" for every frame (for tests)");
    app.add_option("--start-delay", startDelay, "Wall mode: seconds to let nodes join before the first frame")->check(CLI::Range(0.0, 600.0));
    npr::TimelapseOptions timelapse;
    app.add_option("--timelapse", timelapse.journal,
                   "Replay this journal folder (wall.journal.dir) from its start and write a picture every --every frames "
                   "into --out (frame-NNNNNN.png, --size each)")
        ->check(CLI::ExistingDirectory);
    app.add_option("--out", timelapse.out, "--timelapse: the folder for the image sequence (default: timelapse)");
    app.add_option("--every", timelapse.every, "--timelapse: canvas frames between pictures (default 30)")->check(CLI::Range(1, 1000000));
    CLI11_PARSE(app, argc, argv);
    if (app.count("--gen-keys")) {
        if (genKeys.empty()) genKeys = "keys";
        try {
            const auto [master, node] = npr::generateKeys(genKeys);
            spdlog::info("wrote {} (keep it on the master) and {} (copy it to every render node); point the config's "
                         "wall.security.masterKeys and nodeKeys at them",
                         master.string(), node.string());
            return 0;
        } catch (const std::exception& e) {
            spdlog::error("--gen-keys {}: {}", genKeys.string(), e.what());
            return 1;
        }
    }
    spdlog::set_level(spdlog::level::from_str(level));
    if (std::sscanf(size.c_str(), "%dx%d", &options.renderWidth, &options.renderHeight) != 2 ||
        options.renderWidth <= 0 || options.renderHeight <= 0 || options.renderWidth > 65536 ||
        options.renderHeight > 65536) {
        spdlog::error("--size {}: expected WIDTHxHEIGHT, each 1..65536", size);
        return 2;
    }

    if (check) {
        if (config.empty()) {
            spdlog::error("--check needs --config FILE");
            return 2;
        }
        try {
            (void)npr::loadDesktopConfig(config);
            const npr::WallConfig wall = npr::loadWallConfig(config);
            const npr::input::InputConfig input = npr::input::loadInputConfig(config, wall.calibration.touch, wall.canvasWidth, wall.canvasHeight);
            const npr::ui::InterfaceState ui = npr::ui::loadInterfaceConfig(config, wall.canvasWidth, wall.canvasHeight);
            if (!wall.masterKeys.empty()) (void)npr::loadMasterKeys(wall.masterKeys);
            if (!wall.nodeKeys.empty()) (void)npr::loadNodeKeys(wall.nodeKeys);
            spdlog::info("{}: valid; {}x{} canvas, {}, {} touch source(s), {} palette(s)", config.string(), wall.canvasWidth, wall.canvasHeight,
                         wall.hasWall() ? std::to_string(wall.tiles.size()) + " tile(s), master " + wall.controlEndpoint() : std::string("one window"),
                         input.sources.size(), ui.palettes.size());
            return 0;
        } catch (const npr::InputError& e) {
            spdlog::error("{}", e.what());
            return 1;
        }
    }
    if (!config.empty()) {
        try {
            const npr::WallConfig wallConfig = npr::loadWallConfig(config);
            if (resume == "auto") {
                resume.clear();
                if (!wallConfig.journalDir.empty() && npr::hasJournal(wallConfig.journalDir)) resume = wallConfig.journalDir;
                spdlog::info("--resume auto: {}", resume.empty() ? "no journal to resume, starting afresh" : "resuming " + resume.string());
            } else if (!resume.empty() && !std::filesystem::is_directory(resume)) {
                spdlog::error("--resume {}: no such journal folder", resume.string());
                return 1;
            }
            if (wallConfig.hasWall())
                return npr::runWallMaster({config, options.session, options.frames, options.statsJson, hashLog, options.save, startDelay, headless, resume});
        } catch (const npr::InputError& e) {
            spdlog::error("{}", e.what());
            return 1;
        }
    }
    if (!config.empty() && !headless) {
        return npr::runDesktop({config, options.frames, options.save, options.render, dump});
    }
    if (!timelapse.journal.empty()) {
        if (timelapse.out.empty()) timelapse.out = "timelapse";
        timelapse.width = options.renderWidth, timelapse.height = options.renderHeight;
        return npr::runTimelapse(timelapse);
    }
    if (!options.document.empty() && options.session.empty()) return npr::runDocumentExport(options);
    if (options.session.empty()) {
        spdlog::error("nothing to do: give --config FILE or --session FILE --headless (see --help)");
        return 2;
    }
    if (!headless) {
        spdlog::error("a session plays headless: add --headless (the window is --config)");
        return 2;
    }
    return npr::runHeadless(options);
}
