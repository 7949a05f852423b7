// The commands of npr-calibrate, as functions a test can call: inspect, export, import,
// touch, patterns, capture and preview. Each returns the process exit code and reports
// problems through the log, naming the file.
#pragma once

#include "calibration/capture.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>

namespace npr::calib {

struct InspectOptions {
    std::filesystem::path file;
    bool strict = false; ///< exit 2 when the file breaks the standard
    bool pfmTopFirst = false;
};
int inspectCommand(const InspectOptions& o);

int exportCommand(const std::filesystem::path& config, const std::filesystem::path& out);

struct ImportOptions {
    std::filesystem::path config, mpcdi;
    bool lenient = false, pfmTopFirst = false, dryRun = false;
};
/// Validates the file against the wall, then points the config's calibration at it and
/// takes the regions' rectangles for the tiles. Nothing is written when anything is wrong.
int importCommand(const ImportOptions& o);

struct TouchOptions {
    std::filesystem::path config, points;
    bool dryRun = false;
};
/// Fits the touch sensor (0..1) to canvas mapping from touched targets and stores it.
int touchCommand(const TouchOptions& o);

struct PatternsOptions {
    int width = 1400, height = 1050; ///< projector pixels
    std::filesystem::path out;
    double gamma = 2.2; ///< the projector's, which the signals compensate
    int period = 16, shifts = 8;
};
int patternsCommand(const PatternsOptions& o);

/// Runs one command; an error is logged (the file and the problem) and gives exit code 1.
int runCommand(const std::function<int()>& command);

int captureCommand(const std::filesystem::path& config, const CaptureOptions& o);

struct PreviewOptions {
    std::filesystem::path config, out, image; ///< image: a canvas picture to project (optional)
    int step = 2;                             ///< simulate every step-th canvas pixel
};
int previewCommand(const PreviewOptions& o);

/// Rewrites a JSON config in place, keeping its key order: the old file stays as FILE.bak,
/// the new one is written beside it and renamed over. Throws InputError naming the file.
void updateConfigFile(const std::filesystem::path& file,
                      const std::function<void(nlohmann::ordered_json&)>& change);

} // namespace npr::calib
