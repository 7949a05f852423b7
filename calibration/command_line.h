// npr-calibrate's command line: its subcommands, their options and where the values land.
#pragma once

#include "calibration/tool.h"

#include <CLI/CLI.hpp>

#include <filesystem>

namespace npr::calib {

/// The values of every subcommand's options, and the subcommands (true once parsed when the
/// command line named them).
struct CalibrateCommandLine {
    InspectOptions inspect;
    std::filesystem::path exportConfig, exportOut;
    ImportOptions import;
    CaptureOptions capture;
    std::filesystem::path captureConfig;
    TouchOptions touch;
    PatternsOptions patterns;
    PreviewOptions preview;

    CLI::App* inspectSubcommand = nullptr;
    CLI::App* exportSubcommand = nullptr;
    CLI::App* importSubcommand = nullptr;
    CLI::App* captureSubcommand = nullptr;
    CLI::App* touchSubcommand = nullptr;
    CLI::App* patternsSubcommand = nullptr;
    CLI::App* previewSubcommand = nullptr;
};

/// Adds inspect, export, import, capture, touch, patterns and preview (in that order) to `app`,
/// their options bound to `cl`'s members.
void addSubcommands(CLI::App& app, CalibrateCommandLine& cl);

} // namespace npr::calib
