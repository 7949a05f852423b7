// runMasterProgram: from npr-master's options to the mode that runs.
#include "app/master_program.h"

#include "app/desktop.h"
#include "app/master_config.h"
#include "app/wall_master.h"
#include "core/error.h"
#include "journal/journal.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace npr {
namespace {

int generateKeySet(const std::filesystem::path& dir) {
    try {
        const auto [master, node] = generateKeys(dir);
        spdlog::info("wrote {} (keep it on the master) and {} (copy it to every render node); "
                     "point the config's "
                     "wall.security.masterKeys and nodeKeys at them",
                     master.string(), node.string());
        return 0;
    } catch (const std::exception& e) {
        spdlog::error("--gen-keys {}: {}", dir.string(), e.what());
        return 1;
    }
}

bool parseSize(const std::string& size, HeadlessOptions& o) {
    return std::sscanf(size.c_str(), "%dx%d", &o.renderWidth, &o.renderHeight) == 2 &&
           o.renderWidth > 0 && o.renderHeight > 0 && o.renderWidth <= 65536 &&
           o.renderHeight <= 65536;
}

/// A config with a wall section runs the wall master, one without runs desktop mode (with a
/// window) or nothing (nullopt: --headless goes on without the config).
std::optional<int> runWithConfig(const MasterProgramOptions& o) {
    try {
        const MasterConfig config = loadMasterConfig(o.config);
        const std::filesystem::path resume = resolveResume(o.resume, config.wall.journalDir);
        const HeadlessOptions& h = o.headless;
        if (config.wall.hasWall())
            return runWallMaster(config, {o.config, h.session, h.frames, h.statsJson, o.hashLog,
                                          h.save, o.startDelay, o.noWindow, resume});
        if (!o.noWindow)
            return runDesktop(config, {o.config, h.frames, h.save, h.render, o.dump});
        return std::nullopt;
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}

/// Without a config: a time-lapse, a print of a document, or a headless session.
int runWithoutConfig(MasterProgramOptions& o) {
    if (!o.timelapse.journal.empty()) {
        if (o.timelapse.out.empty())
            o.timelapse.out = "timelapse";
        o.timelapse.width = o.headless.renderWidth, o.timelapse.height = o.headless.renderHeight;
        return runTimelapse(o.timelapse);
    }
    if (!o.headless.document.empty() && o.headless.session.empty())
        return runDocumentExport(o.headless);
    if (o.headless.session.empty()) {
        spdlog::error(
            "nothing to do: give --config FILE or --session FILE --headless (see --help)");
        return 2;
    }
    if (!o.noWindow) {
        spdlog::error("a session plays headless: add --headless (the window is --config)");
        return 2;
    }
    return runHeadless(o.headless);
}

} // namespace

int checkConfig(const std::filesystem::path& config) {
    try {
        const MasterConfig c = loadMasterConfig(config);
        const WallConfig& wall = c.wall;
        const size_t palettes =
            wall.hasWall() ? c.interface.palettes.size() : c.desktop.interface.palettes.size();
        if (!wall.masterKeys.empty())
            (void)loadMasterKeys(wall.masterKeys);
        if (!wall.nodeKeys.empty())
            (void)loadNodeKeys(wall.nodeKeys);
        spdlog::info("{}: valid; {}x{} canvas, {}, {} touch source(s), {} palette(s)",
                     config.string(), wall.canvasWidth, wall.canvasHeight,
                     wall.hasWall() ? std::to_string(wall.tiles.size()) + " tile(s), master " +
                                          wall.controlEndpoint()
                                    : std::string("one window"),
                     c.input.sources.size(), palettes);
        return 0;
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}

std::filesystem::path resolveResume(const std::filesystem::path& resume,
                                    const std::filesystem::path& journalDir) {
    if (resume == "auto") {
        const bool found = !journalDir.empty() && hasJournal(journalDir);
        spdlog::info("--resume auto: {}", found ? "resuming " + journalDir.string()
                                                : "no journal to resume, starting afresh");
        return found ? journalDir : std::filesystem::path();
    }
    if (!resume.empty() && !std::filesystem::is_directory(resume))
        throw InputError(std::string("--resume ") + resume.string(), "no such journal folder");
    return resume;
}

int runMasterProgram(MasterProgramOptions o) {
    if (o.genKeys)
        return generateKeySet(o.genKeys->empty() ? std::filesystem::path("keys") : *o.genKeys);
    if (!parseSize(o.size, o.headless)) {
        spdlog::error("--size {}: expected WIDTHxHEIGHT, each 1..65536", o.size);
        return 2;
    }
    if (o.check) {
        if (o.config.empty()) {
            spdlog::error("--check needs --config FILE");
            return 2;
        }
        return checkConfig(o.config);
    }
    if (!o.config.empty())
        if (const auto code = runWithConfig(o))
            return *code;
    return runWithoutConfig(o);
}

} // namespace npr
