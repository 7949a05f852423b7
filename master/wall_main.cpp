// npr-wall: a whole wall on this machine (the simulated cluster): the master and one render
// node process per tile, restarting a node that dies; with --out, each tile's last frame and
// wall.png, the tiles composited at their canvas rectangles.
#include "core/error.h"
#include "image/image_io.h"
#include "wall/wall_config.h"
#include "projection.h"
#include "wall_calibration.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <fstream>
#include <map>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

std::filesystem::path selfDir() {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::current_path() : exe.parent_path();
}

/// A sibling program: beside this one (installed), or in the build tree's folder for it.
std::filesystem::path program(const std::string& name, const std::string& buildFolder) {
    const auto dir = selfDir();
    for (const auto& candidate : {dir / name, dir.parent_path() / buildFolder / name})
        if (std::filesystem::exists(candidate)) return candidate;
    return name; // from PATH
}

pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) throw std::runtime_error("cannot start " + args[0]);
    return pid;
}

struct NodeProcess {
    std::string tile;
    std::vector<std::string> args;
    pid_t pid = -1;
    int restarts = 0;
};

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"npr-wall: runs a whole wall on this machine: npr-master and one npr-render-node per tile of the config,\n"
                 "restarting a node that dies. On a real cluster run the same binaries one per machine (docs/DEPLOY.md).\n"
                 "Example: npr-wall --config configs/small-2x2.json --session configs/sessions/figure1.json --headless --out out/wall"};
    std::filesystem::path config, session, out, save;
    bool headless = false, stats = false, reference = false, trace = false;
    uint64_t frames = 0;
    std::string level = "info";
    double startDelay = 10;
    app.add_option("--config", config, "Wall config (canvas, wall.master, wall.tiles)")->required()->check(CLI::ExistingFile);
    app.add_option("--session", session, "Scripted session for the master to play")->check(CLI::ExistingFile);
    app.add_option("--frames", frames, "Frames to run (default: the session's length; without a session, until Ctrl-C)");
    app.add_flag("--headless", headless, "No windows: every tile renders offscreen");
    app.add_option("--out", out, "Write each tile's last frame (tile-ID.png), wall.png and master-stats.json here");
    app.add_flag("--stats", stats, "Print the wall's statistics at the end (JSON on stdout; input to present, p50 and p99, on stderr)");
    app.add_option("--save", save, "The master writes the final canvas here as a document folder");
    app.add_flag("--reference", reference, "Also run a node drawing the whole canvas at canvas resolution (reference.png in --out)");
    app.add_flag("--trace", trace, "With --out: the master's state hash per frame (master.hash) and every tile's presented frames (present-ID.log)");
    app.add_option("--start-delay", startDelay, "Longest wait for the tiles to join before the first frame, seconds")->default_val(10);
    app.add_option("--log-level", level, "trace, debug, info, warn, error")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    spdlog::set_pattern("[%H:%M:%S.%e] [wall] [%l] %v");
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    try {
        const npr::WallConfig wall = npr::loadWallConfig(config);
        if (!wall.hasWall()) throw npr::InputError(config, "has no wall section (configs/small-2x2.json is an example)");
        if (!out.empty()) std::filesystem::create_directories(out);
        const auto master = program("npr-master", "master"), node = program("npr-render-node", "render_node");
        std::vector<std::string> masterArgs{master.string(), "--config", config.string(), "--log-level", level,
                                            "--start-delay", std::to_string(startDelay)};
        if (!session.empty()) masterArgs.insert(masterArgs.end(), {"--session", session.string()});
        if (frames) masterArgs.insert(masterArgs.end(), {"--frames", std::to_string(frames)});
        if (headless) masterArgs.push_back("--headless");
        if (!save.empty()) masterArgs.insert(masterArgs.end(), {"--save", save.string()});
        const auto statsFile = (out.empty() ? std::filesystem::temp_directory_path() / ("npr-wall-" + std::to_string(getpid()) + ".json")
                                            : out / "master-stats.json");
        masterArgs.insert(masterArgs.end(), {"--stats-json", statsFile.string()});
        if (trace && !out.empty()) masterArgs.insert(masterArgs.end(), {"--hash-log", (out / "master.hash").string()});

        std::vector<NodeProcess> nodes;
        std::vector<std::string> tiles;
        for (const auto& t : wall.tiles) tiles.push_back(std::to_string(t.id));
        if (reference) tiles.push_back("canvas");
        for (const auto& t : tiles) {
            NodeProcess p;
            p.tile = t;
            p.args = {node.string(), "--config", config.string(), "--tile", t, "--log-level", level};
            if (headless) p.args.push_back("--headless");
            if (!out.empty()) p.args.insert(p.args.end(), {"--last-frame", (out / (t == "canvas" ? "reference.png" : "tile-" + t + ".png")).string()});
            if (trace && !out.empty()) p.args.insert(p.args.end(), {"--present-log", (out / ("present-" + t + ".log")).string()});
            nodes.push_back(p);
        }
        const pid_t masterPid = spawn(masterArgs);
        for (auto& p : nodes) p.pid = spawn(p.args);
        spdlog::info("started the master (pid {}) and {} render node(s)", masterPid, nodes.size());

        int masterStatus = 0;
        bool masterDone = false;
        auto stopDeadline = Clock::time_point::max();
        bool forwarded = false;
        while (true) {
            if (gStop && !forwarded) {
                kill(masterPid, SIGTERM); // the master says bye to the nodes
                forwarded = true;
            }
            int status = 0;
            const pid_t pid = waitpid(-1, &status, WNOHANG);
            if (pid == masterPid) {
                masterDone = true;
                masterStatus = status;
                stopDeadline = Clock::now() + std::chrono::seconds(5);
                spdlog::info("the master finished ({})", WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                                                            : "signal " + std::to_string(WTERMSIG(status)));
            } else if (pid > 0) {
                for (auto& p : nodes) {
                    if (p.pid != pid) continue;
                    p.pid = -1;
                    const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
                    if (!masterDone && !gStop && !clean) {
                        ++p.restarts;
                        spdlog::warn("tile {} died ({}): restarting it (restart {})", p.tile,
                                     WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "exit " + std::to_string(WEXITSTATUS(status)),
                                     p.restarts);
                        p.pid = spawn(p.args);
                    }
                }
            } else {
                const bool anyNode = std::any_of(nodes.begin(), nodes.end(), [](const NodeProcess& p) { return p.pid > 0; });
                if (masterDone && !anyNode) break;
                if (masterDone && Clock::now() > stopDeadline) {
                    for (auto& p : nodes)
                        if (p.pid > 0) spdlog::warn("tile {} did not stop after the master: killing it", p.tile), kill(p.pid, SIGKILL);
                    stopDeadline = Clock::time_point::max();
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        }

        nlohmann::json masterStats = nlohmann::json::object();
        {
            std::ifstream in(statsFile);
            if (in) masterStats = nlohmann::json::parse(in, nullptr, false);
            if (out.empty()) std::filesystem::remove(statsFile);
        }
        if (!out.empty()) {
            std::vector<npr::Image> shown;
            int placed = 0;
            for (const auto& t : wall.tiles) {
                const auto file = out / ("tile-" + std::to_string(t.id) + ".png");
                if (!std::filesystem::exists(file)) {
                    spdlog::error("tile {} wrote no last frame ({})", t.id, file.string());
                    shown.emplace_back();
                    continue;
                }
                shown.push_back(npr::readImage(file));
                ++placed;
            }
            npr::Image composite;
            if (wall.calibration.present) {
                // Calibrated tiles are projector pictures (warped, blended, lifted): wall.png is
                // the light they would put on the table, simulated.
                try {
                    const auto cal = npr::calib::loadWallCalibration(wall);
                    const double b = wall.calibration.blackLevel;
                    std::vector<npr::calib::CanvasRect> rects;
                    for (const auto& t : cal.tiles) rects.push_back(t.rect);
                    const int n = npr::calib::BlendLayout(rects, {}).maxCoverage();
                    composite = npr::calib::lightToSignal(npr::calib::simulateProjection(cal, shown, wall.canvasWidth, wall.canvasHeight, {b, 1}),
                                                          n * b, b, wall.calibration.contentGamma);
                } catch (const std::exception& e) {
                    spdlog::error("wall.png: {}", e.what());
                }
            } else {
                composite.width = wall.canvasWidth;
                composite.height = wall.canvasHeight;
                composite.channels = 4;
                composite.pixels.assign(size_t(composite.width) * size_t(composite.height) * 4, 0.0f);
                for (size_t i = 0; i < wall.tiles.size(); ++i) {
                    const auto& t = wall.tiles[i];
                    npr::Image image = shown[i];
                    if (image.pixels.empty()) continue;
                    if (image.width != t.width || image.height != t.height) image = npr::resizeImage(image, t.width, t.height);
                    for (int y = 0; y < t.height; ++y)
                        for (int x = 0; x < t.width; ++x)
                            for (int c = 0; c < 4; ++c)
                                composite.row(t.y + y)[size_t(t.x + x) * 4 + size_t(c)] =
                                    c < image.channels ? image.row(y)[size_t(x) * size_t(image.channels) + size_t(c)] : 1.0f;
                }
            }
            if (!composite.pixels.empty()) {
                npr::writeImage(out / "wall.png", composite);
                spdlog::info("wrote {} ({} of {} tiles{})", (out / "wall.png").string(), placed, wall.tiles.size(),
                             wall.calibration.present ? ", the simulated light of the calibrated projectors" : "");
            }
        }
        if (stats) {
            int restarts = 0;
            for (const auto& p : nodes) restarts += p.restarts;
            masterStats["nodeRestarts"] = restarts;
            std::printf("%s\n", masterStats.dump(2).c_str());
            const nlohmann::json& l = masterStats.is_object() && masterStats.contains("inputToPresentMs") ? masterStats["inputToPresentMs"] : nlohmann::json();
            if (l.is_object() && l.value("frames", 0) > 0)
                spdlog::info("input to present over {} frame(s) with input: p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms (a frame is {:.1f} ms; goal: "
                             "at most two)",
                             l["frames"].get<int>(), l["p50"].get<double>(), l["p99"].get<double>(), l["max"].get<double>(),
                             l["framePeriodMs"].get<double>());
            else
                spdlog::info("input to present: no input reached the wall");
        }
        return WIFEXITED(masterStatus) ? WEXITSTATUS(masterStatus) : 1;
    } catch (const npr::InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}
