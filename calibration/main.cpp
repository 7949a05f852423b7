// npr-calibrate: calibrates a wall's projectors (blend, warp, black level, touch) and reads
// and writes MPCDI.
#include "calibration/command_line.h"
#include "calibration/tool.h"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
    // Logs go to stderr: stdout carries the JSON summaries.
    spdlog::set_default_logger(spdlog::stderr_color_mt("npr-calibrate"));
    spdlog::set_pattern("[%H:%M:%S] [%l] %v");
    CLI::App app{
        "npr-calibrate: calibrates the wall's projectors and reads and writes MPCDI.\n"
        "  inspect FILE.mpcdi              a JSON summary and the violations of the standard\n"
        "  export --config C --out F       the wall's calibration as MPCDI (layout blend or its "
        "file)\n"
        "  import --config C --mpcdi F     makes F the wall's calibration (validated first)\n"
        "  capture --config C ...          structured light through the render nodes and a camera\n"
        "  touch --config C --points P     the touch sensor's mapping from touched targets\n"
        "  patterns --width W --height H   the structured-light pictures, for a camera rig's own "
        "tools\n"
        "  preview --config C --out DIR    pictures of the blend, the warps and the simulated "
        "table\n"
        "Docs: docs/CALIBRATION.md"};
    app.require_subcommand(1);
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));

    npr::calib::CalibrateCommandLine cl;
    npr::calib::addSubcommands(app, cl);

    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    using namespace npr::calib;
    if (*cl.inspectSubcommand)
        return runCommand([&] { return inspectCommand(cl.inspect); });
    if (*cl.exportSubcommand)
        return runCommand([&] { return exportCommand(cl.exportConfig, cl.exportOut); });
    if (*cl.importSubcommand)
        return runCommand([&] { return importCommand(cl.import); });
    if (*cl.captureSubcommand)
        return runCommand([&] { return captureCommand(cl.captureConfig, cl.capture); });
    if (*cl.touchSubcommand)
        return runCommand([&] { return touchCommand(cl.touch); });
    if (*cl.patternsSubcommand)
        return runCommand([&] { return patternsCommand(cl.patterns); });
    return runCommand([&] { return previewCommand(cl.preview); });
}
