// npr-calibrate: calibrates a wall's projectors (blend, warp, black level, touch) and reads
// and writes MPCDI.
#include "core/error.h"
#include "homography.h"
#include "tool.h"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
    // Logs go to stderr: stdout carries the JSON summaries.
    spdlog::set_default_logger(spdlog::stderr_color_mt("npr-calibrate"));
    spdlog::set_pattern("[%H:%M:%S] [%l] %v");
    CLI::App app{"npr-calibrate: calibrates the wall's projectors and reads and writes MPCDI.\n"
                 "  inspect FILE.mpcdi              a JSON summary and the violations of the standard\n"
                 "  export --config C --out F       the wall's calibration as MPCDI (layout blend or its file)\n"
                 "  import --config C --mpcdi F     makes F the wall's calibration (validated first)\n"
                 "  capture --config C ...          structured light through the render nodes and a camera\n"
                 "  touch --config C --points P     the touch sensor's mapping from touched targets\n"
                 "  patterns --width W --height H   the structured-light pictures, for a camera rig's own tools\n"
                 "  preview --config C --out DIR    pictures of the blend, the warps and the simulated table\n"
                 "Docs: docs/CALIBRATION.md"};
    app.require_subcommand(1);
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));

    npr::calib::InspectOptions inspect;
    auto* in = app.add_subcommand("inspect", "Print a JSON summary of an MPCDI file: profile, levels, regions, warp grid and map sizes, violations");
    in->add_option("file", inspect.file, "The .mpcdi file")->required()->check(CLI::ExistingFile);
    in->add_flag("--strict", inspect.strict, "Exit with 2 when the file breaks the standard");
    in->add_flag("--pfm-top-first", inspect.pfmTopFirst, "The PFM rows are stored top first (SGCT) rather than bottom first (netpbm)");

    std::filesystem::path config, out;
    auto* ex = app.add_subcommand("export", "Write the wall's calibration as a conformant MPCDI 2.0 file (profile 2d)");
    ex->add_option("--config", config, "Wall config")->required()->check(CLI::ExistingFile);
    ex->add_option("--out", out, "The .mpcdi to write")->required();

    npr::calib::ImportOptions import;
    auto* im = app.add_subcommand("import", "Make an MPCDI file the wall's calibration (tiles take its regions' rectangles); nothing changes if it does not fit");
    im->add_option("--config", import.config, "Wall config (rewritten; the old one is kept as .bak)")->required()->check(CLI::ExistingFile);
    im->add_option("--mpcdi", import.mpcdi, "The .mpcdi file")->required()->check(CLI::ExistingFile);
    im->add_flag("--lenient", import.lenient, "Accept a file that breaks the standard (another tool's), with warnings");
    im->add_flag("--pfm-top-first", import.pfmTopFirst, "The PFM rows are stored top first (SGCT)");
    im->add_flag("--dry-run", import.dryRun, "Only check that the file fits the wall");

    npr::calib::CaptureOptions capture;
    std::filesystem::path captureConfig;
    auto* ca = app.add_subcommand("capture", "Structured-light calibration: the render nodes show Gray-code and phase-shift patterns (stop the master "
                                             "first: npr-calibrate takes its ports), a camera photographs each, the maps are written as MPCDI");
    ca->add_option("--config", captureConfig, "Wall config")->required()->check(CLI::ExistingFile);
    ca->add_option("--captures", capture.captures, "Folder of the camera pictures (tile-ID/NN-pattern.png)")->required();
    ca->add_option("--camera-command", capture.cameraCommand,
                   "Shell command taking one picture into {file} (also {tile}, {index}), e.g. "
                   "\"gphoto2 --capture-image-and-download --filename {file}\" or "
                   "\"ffmpeg -loglevel error -f v4l2 -i /dev/video0 -frames:v 1 -y {file}\"; without it the pictures already in --captures are decoded");
    ca->add_option("--fiducials", capture.fiducials, "npr-fiducials JSON: canvas points and where the camera sees them (four or more)")->required()->check(CLI::ExistingFile);
    ca->add_option("--out", capture.out, "The .mpcdi to write (then: npr-calibrate import)")->required();
    ca->add_option("--tile", capture.tiles, "Only these tiles (repeatable; default all)");
    ca->add_option("--settle-ms", capture.settleMs, "Wait after a pattern is shown, before the picture");
    ca->add_option("--bind", capture.masterHost, "Interface to bind the wall's ports on (default all)");
    ca->add_option("--picture-format", capture.pictureFormat, "The camera's file type, as an extension (jpg, png, tif, pfm)");
    ca->add_option("--period", capture.period, "Phase-shift period, projector pixels")->check(CLI::Range(4, 512));
    ca->add_option("--shifts", capture.shifts, "Phase steps per axis")->check(CLI::Range(3, 32));

    npr::calib::TouchOptions touch;
    auto* to = app.add_subcommand("touch", "Fit the touch sensor (0..1) to canvas mapping from four or more touched targets and store it in the config");
    to->add_option("--config", touch.config, "Wall config (rewritten; the old one is kept as .bak)")->required()->check(CLI::ExistingFile);
    to->add_option("--points", touch.points, "npr-touch-points JSON: {\"points\": [{\"sensor\": [x, y], \"canvas\": [x, y]}, ...]}")->required()->check(CLI::ExistingFile);
    to->add_flag("--dry-run", touch.dryRun, "Only report the fit");

    int width = 1400, height = 1050, period = 16, shifts = 8;
    double gamma = 2.2;
    std::filesystem::path patternsOut;
    auto* pa = app.add_subcommand("patterns", "Write the structured-light sequence for one projector as PNG signals");
    pa->add_option("--width", width, "Projector pixels across")->required();
    pa->add_option("--height", height, "Projector pixels down")->required();
    pa->add_option("--out", patternsOut, "Folder")->required();
    pa->add_option("--gamma", gamma, "Projector gamma the signals compensate");
    pa->add_option("--period", period, "Sinusoid period, projector pixels");
    pa->add_option("--shifts", shifts, "Phase steps per axis");

    npr::calib::PreviewOptions preview;
    auto* pr = app.add_subcommand("preview", "Pictures of the blend maps, the warps and the simulated light on the table (seams.png: grey is on target)");
    pr->add_option("--config", preview.config, "Wall config")->required()->check(CLI::ExistingFile);
    pr->add_option("--out", preview.out, "Folder")->required();
    pr->add_option("--image", preview.image, "A canvas picture to project through the calibration (simulated-image.png)")->check(CLI::ExistingFile);
    pr->add_option("--step", preview.step, "Simulate every N-th canvas pixel");

    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    try {
        if (*in) return npr::calib::inspectCommand(inspect);
        if (*ex) return npr::calib::exportCommand(config, out);
        if (*im) return npr::calib::importCommand(import);
        if (*ca) return npr::calib::captureCommand(captureConfig, capture);
        if (*to) return npr::calib::touchCommand(touch);
        if (*pa) return npr::calib::patternsCommand(width, height, patternsOut, gamma, period, shifts);
        if (*pr) return npr::calib::previewCommand(preview);
    } catch (const npr::InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
    return 0;
}
