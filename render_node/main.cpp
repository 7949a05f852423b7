// npr-render-node: one projector's share of the wall.
#include "node.h"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
    CLI::App app{
        "npr-render-node: joins the wall's master, keeps a replica of the canvas, renders its tile "
        "and presents it\n"
        "in lock-step with the other tiles (READY / SWAP).\n"
        "Example: npr-render-node --config configs/table-2x2.json --tile 2 --master 10.0.0.1"};
    npr::NodeOptions o;
    std::string tile, level = "info";
    app.add_option("--config", o.config,
                   "Wall config (the master's; tiles and endpoints are read from it)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option(
           "--tile", tile,
           "Tile id from the config, or \"canvas\" for the whole canvas at canvas resolution")
        ->required();
    app.add_option("--master", o.masterHost,
                   "Master host name or address, as HOST or tcp://HOST (the ports are the "
                   "config's; default: wall.master.host)");
    app.add_flag("--headless", o.headless,
                 "Render offscreen (EGL) even when a display is available");
    app.add_option("--dump", o.dump,
                   "Write every presented frame into this folder as frame-NNNNNN.png");
    app.add_option("--dump-format", o.dumpFormat,
                   "File type of the --dump pictures (png, exr, pfm, ...)");
    app.add_option(
        "--last-frame", o.lastFrame,
        "On exit, write the last presented frame here (and its frame number beside it as .json)");
    app.add_option("--pattern", o.pattern,
                   "Show a set-up pattern through the tile's calibration instead of the canvas: "
                   "grid (every 100 canvas px), ramps, "
                   "white, gray:N (N 0..255). Headless: drawn once into --last-frame");
    app.add_option("--present-log", o.presentLog,
                   "Append \"frame state-hash microseconds\" for every presented frame");
    app.add_option("--texture-cache", o.textureCache,
                   "Folder of the textures the master sent (one file each, named by its hash; "
                   "made when needed), so a restart does not ask again")
        ->capture_default_str();
    app.add_option("--log-level", level, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    spdlog::set_pattern("[%H:%M:%S.%e] [node " + tile + "] [%l] %v");
    if (o.masterHost.rfind("tcp://", 0) == 0)
        o.masterHost = o.masterHost.substr(6);
    if (const auto colon = o.masterHost.rfind(':'); colon != std::string::npos &&
                                                    o.masterHost.find(']') == std::string::npos &&
                                                    o.masterHost.find(':') == colon) {
        spdlog::warn("--master {}: the ports come from the config (wall.master), using host {}",
                     o.masterHost, o.masterHost.substr(0, colon));
        o.masterHost = o.masterHost.substr(0, colon);
    }
    if (tile == "canvas")
        o.tile = npr::kWholeCanvas;
    else {
        try {
            size_t used = 0;
            o.tile = std::stoi(tile, &used);
            if (used != tile.size() || o.tile < 0)
                throw std::invalid_argument(tile);
        } catch (const std::exception&) {
            spdlog::error("--tile {}: expected a tile id (0, 1, ...) or \"canvas\"", tile);
            return 2;
        }
    }
    return npr::runNode(o);
}
