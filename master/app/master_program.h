// npr-master's modes, chosen from its command line: make keys, check a config, run a wall
// master (resuming its journal), desktop mode, a time-lapse, a print of a document, or a
// headless session. main.cpp only fills MasterProgramOptions.
#pragma once

#include "app/headless.h"
#include "app/timelapse.h"

#include <filesystem>
#include <optional>
#include <string>

namespace npr {

struct MasterProgramOptions {
    std::filesystem::path config;
    std::filesystem::path dump;     ///< desktop mode: every presented frame
    HeadlessOptions headless;       ///< session, frames, save, stats, render and its size, document
    bool noWindow = false;          ///< --headless
    std::string size = "1400x1050"; ///< --size, parsed into headless.renderWidth/Height
    std::optional<std::filesystem::path> genKeys; ///< --gen-keys [DIR]
    std::filesystem::path hashLog;
    std::filesystem::path resume; ///< a journal folder, or "auto"
    bool check = false;
    double startDelay = 0;
    TimelapseOptions timelapse;
};

/// Runs the mode the options ask for; returns the exit code (2: the command line is wrong,
/// 1: an input is bad, named in the log).
int runMasterProgram(MasterProgramOptions options);

/// `--check`: every section of the config validated; 0 when it is valid.
int checkConfig(const std::filesystem::path& config);

/// `--resume auto`: the config's journal folder when it holds a checkpoint, else nothing
/// (start afresh); any other value must be a folder. Throws InputError otherwise.
std::filesystem::path resolveResume(const std::filesystem::path& resume,
                                    const std::filesystem::path& journalDir);

} // namespace npr
