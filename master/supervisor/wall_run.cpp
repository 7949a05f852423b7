// runWall: the programs' command lines, the supervision, and what is written at the end.
#include "supervisor/wall_run.h"

#include "core/error.h"
#include "supervisor/netns.h"
#include "supervisor/supervisor.h"
#include "supervisor/wall_picture.h"
#include "wall/wall_config.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace npr {
namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) {
    gStop = 1;
}

/// A sibling program: beside this one (installed), or in the build tree's folder for it.
std::filesystem::path program(const std::string& name, const std::string& buildFolder) {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const auto dir = ec ? std::filesystem::current_path() : exe.parent_path();
    for (const auto& candidate : {dir / name, dir.parent_path() / buildFolder / name})
        if (std::filesystem::exists(candidate))
            return candidate;
    return name; // from PATH
}

std::vector<std::string> masterArgs(const WallRunOptions& o,
                                    const std::filesystem::path& statsFile) {
    std::vector<std::string> a{program("npr-master", "master").string(),
                               "--config",
                               o.config.string(),
                               "--log-level",
                               o.logLevel,
                               "--start-delay",
                               std::to_string(o.startDelay)};
    if (!o.session.empty())
        a.insert(a.end(), {"--session", o.session.string()});
    if (o.frames)
        a.insert(a.end(), {"--frames", std::to_string(o.frames)});
    if (o.headless)
        a.push_back("--headless");
    if (!o.save.empty())
        a.insert(a.end(), {"--save", o.save.string()});
    a.insert(a.end(), {"--stats-json", statsFile.string()});
    if (o.trace && !o.out.empty())
        a.insert(a.end(), {"--hash-log", (o.out / "master.hash").string()});
    return a;
}

/// `tile` is a tile id or "canvas" (the reference node); `master`: the master's address when
/// it is not the config's (in its own network namespace).
std::vector<std::string> nodeArgs(const WallRunOptions& o, const std::string& tile,
                                  const std::string& master) {
    std::vector<std::string> a{program("npr-render-node", "render_node").string(),
                               "--config",
                               o.config.string(),
                               "--tile",
                               tile,
                               "--log-level",
                               o.logLevel};
    if (o.headless)
        a.push_back("--headless");
    if (!master.empty())
        a.insert(a.end(), {"--master", master});
    if (!o.out.empty())
        a.insert(
            a.end(),
            {"--last-frame",
             (o.out / (tile == "canvas" ? "reference.png" : "tile-" + tile + ".png")).string()});
    if (!o.out.empty()) // each node its own cache, as on machines of their own
        a.insert(a.end(), {"--texture-cache", (o.out / ("texture-cache-" + tile)).string()});
    if (o.trace && !o.out.empty())
        a.insert(a.end(), {"--present-log", (o.out / ("present-" + tile + ".log")).string()});
    return a;
}

nlohmann::json readStats(const std::filesystem::path& file, bool keep) {
    nlohmann::json stats = nlohmann::json::object();
    if (std::ifstream in(file); in)
        stats = nlohmann::json::parse(in, nullptr, false);
    if (!keep)
        std::filesystem::remove(file);
    return stats;
}

void printStats(nlohmann::json stats, int restarts) {
    stats["nodeRestarts"] = restarts;
    std::printf("%s\n", stats.dump(2).c_str());
    const nlohmann::json& l = stats.is_object() && stats.contains("inputToPresentMs")
                                  ? stats["inputToPresentMs"]
                                  : nlohmann::json();
    if (l.is_object() && l.value("frames", 0) > 0)
        spdlog::info("input to present over {} frame(s) with input: p50 {:.1f} ms, p99 {:.1f} ms, "
                     "max {:.1f} ms (a frame "
                     "is {:.1f} ms; goal: at most two)",
                     l["frames"].get<int>(), l["p50"].get<double>(), l["p99"].get<double>(),
                     l["max"].get<double>(), l["framePeriodMs"].get<double>());
    else
        spdlog::info("input to present: no input reached the wall");
    if (!stats.is_object() || !stats.contains("egressBytes") || !stats.contains("nodes"))
        return;
    uint64_t busiest = 0;
    for (const auto& n : stats["nodes"])
        busiest = std::max(busiest, n.value("bytesSent", uint64_t(0)));
    spdlog::info("bytes: {} published, {} left the master for {} node(s) (what filtering by "
                 "bounds would send: {:.0f}); the busiest node was sent {}",
                 stats["wireBytes"].get<uint64_t>(), stats["egressBytes"].get<uint64_t>(),
                 stats["nodes"].size(),
                 stats.value("idealEgressRatio", 0.0) * stats.value("streamBytes", 0.0), busiest);
}

/// wall.png, after checking that every output asked for was written (each tile's last frame,
/// the reference's): one missing is an error, not a silence.
bool writeOutputs(const WallRunOptions& o, const WallConfig& wall) {
    bool all = true;
    std::vector<std::string> names;
    for (const auto& t : wall.tiles)
        names.push_back("tile-" + std::to_string(t.id) + ".png");
    if (o.reference)
        names.push_back("reference.png");
    for (const auto& name : names)
        if (!std::filesystem::exists(o.out / name)) {
            spdlog::error("{} was asked for (--out) but not written: see that node's log above",
                          (o.out / name).string());
            all = false;
        }
    return writeWallPicture(wall, o.out) && all;
}

/// The namespaces of this run (after removing those of runs that are gone).
std::unique_ptr<WallNetwork> openNetwork(const WallRunOptions& o,
                                         const std::vector<std::string>& tiles) {
    WallNetwork::requireNetAdmin();
    WallNetwork::removeStaleNamespaces();
    std::vector<std::string> roles;
    for (const auto& t : tiles)
        roles.push_back(t == "canvas" ? "ref" : t);
    auto net = std::make_unique<WallNetwork>(int(getpid()), roles, o.linkRate);
    spdlog::info("network namespaces npr-{}-*: the master at {}{}", net->run(),
                 net->masterAddress(), o.linkRate.empty() ? "" : ", links capped at " + o.linkRate);
    return net;
}

int superviseWall(const WallRunOptions& o, const WallConfig& wall) {
    const auto statsFile = o.out.empty() ? std::filesystem::temp_directory_path() /
                                               ("npr-wall-" + std::to_string(getpid()) + ".json")
                                         : o.out / "master-stats.json";
    std::vector<std::string> tiles;
    for (const auto& t : wall.tiles)
        tiles.push_back(std::to_string(t.id));
    if (o.reference)
        tiles.push_back("canvas");
    // Declared before the supervisor: its children are gone before their namespaces go.
    const std::unique_ptr<WallNetwork> net = o.netns ? openNetwork(o, tiles) : nullptr;
    const auto role = [](const std::string& tile) { return tile == "canvas" ? "ref" : tile; };
    Supervisor supervisor;
    const size_t master = supervisor.start(
        "the master",
        net ? net->inNamespace("m", masterArgs(o, statsFile)) : masterArgs(o, statsFile), false);
    for (const auto& t : tiles) {
        auto args = nodeArgs(o, t, net ? net->masterAddress() : "");
        supervisor.start("tile " + t, net ? net->inNamespace(role(t), std::move(args)) : args,
                         true);
    }
    spdlog::info(
        "started the master (pid {}) and {} render node(s){}", supervisor.pid(master), tiles.size(),
        net ? ", each in its own network namespace (npr-" + std::to_string(net->run()) + "-*)"
            : "");
    const int status = supervisor.run(master, [] { return gStop != 0; });
    const nlohmann::json stats = readStats(statsFile, !o.out.empty());
    const bool written = o.out.empty() || writeOutputs(o, wall);
    if (o.stats)
        printStats(stats, supervisor.totalRestarts());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    return code == 0 && !written ? 1 : code;
}

} // namespace

int runWall(const WallRunOptions& o) {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    try {
        const WallConfig wall = loadWallConfig(o.config);
        if (!wall.hasWall())
            throw InputError(o.config,
                             "has no wall section (configs/small-2x2.json is an example)");
        if (!o.linkRate.empty() && !o.netns)
            throw InputError(o.config, "--link-rate caps the links of --netns: add --netns");
        if (!o.out.empty())
            std::filesystem::create_directories(o.out);
        return superviseWall(o, wall);
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}

} // namespace npr
