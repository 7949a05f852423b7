// npr-calibrate's subcommands and their options, bound to a CalibrateCommandLine.
#include "calibration/command_line.h"

namespace npr::calib {

namespace {

void addInspect(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* in = cl.inspectSubcommand =
        app.add_subcommand("inspect", "Print a JSON summary of an MPCDI file: profile, levels, "
                                      "regions, warp grid and map sizes, violations");
    in->add_option("file", cl.inspect.file, "The .mpcdi file")
        ->required()
        ->check(CLI::ExistingFile);
    in->add_flag("--strict", cl.inspect.strict, "Exit with 2 when the file breaks the standard");
    in->add_flag("--pfm-top-first", cl.inspect.pfmTopFirst,
                 "The PFM rows are stored top first (SGCT) rather than bottom first (netpbm)");
}

void addExport(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* ex = cl.exportSubcommand = app.add_subcommand(
        "export", "Write the wall's calibration as a conformant MPCDI 2.0 file (profile 2d)");
    ex->add_option("--config", cl.exportConfig, "Wall config")
        ->required()
        ->check(CLI::ExistingFile);
    ex->add_option("--out", cl.exportOut, "The .mpcdi to write")->required();
}

void addImport(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* im = cl.importSubcommand =
        app.add_subcommand("import", "Make an MPCDI file the wall's calibration (tiles take its "
                                     "regions' rectangles); nothing changes if it does not fit");
    im->add_option("--config", cl.import.config,
                   "Wall config (rewritten; the old one is kept as .bak)")
        ->required()
        ->check(CLI::ExistingFile);
    im->add_option("--mpcdi", cl.import.mpcdi, "The .mpcdi file")
        ->required()
        ->check(CLI::ExistingFile);
    im->add_flag("--lenient", cl.import.lenient,
                 "Accept a file that breaks the standard (another tool's), with warnings");
    im->add_flag("--pfm-top-first", cl.import.pfmTopFirst,
                 "The PFM rows are stored top first (SGCT)");
    im->add_flag("--dry-run", cl.import.dryRun, "Only check that the file fits the wall");
}

void addCapture(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* ca = cl.captureSubcommand =
        app.add_subcommand("capture", "Structured-light calibration: the render nodes show "
                                      "Gray-code and phase-shift patterns (stop the master "
                                      "first: npr-calibrate takes its ports), a camera photographs "
                                      "each, the maps are written as MPCDI");
    ca->add_option("--config", cl.captureConfig, "Wall config")
        ->required()
        ->check(CLI::ExistingFile);
    ca->add_option("--captures", cl.capture.captures,
                   "Folder of the camera pictures (tile-ID/NN-pattern.png)")
        ->required();
    ca->add_option("--camera-command", cl.capture.cameraCommand,
                   "Shell command taking one picture into {file} (also {tile}, {index}), e.g. "
                   "\"gphoto2 --capture-image-and-download --filename {file}\" or "
                   "\"ffmpeg -loglevel error -f v4l2 -i /dev/video0 -frames:v 1 -y {file}\"; "
                   "without it the pictures already in --captures are decoded");
    ca->add_option(
          "--fiducials", cl.capture.fiducials,
          "npr-fiducials JSON: canvas points and where the camera sees them (four or more)")
        ->required()
        ->check(CLI::ExistingFile);
    ca->add_option("--out", cl.capture.out, "The .mpcdi to write (then: npr-calibrate import)")
        ->required();
    ca->add_option("--tile", cl.capture.tiles, "Only these tiles (repeatable; default all)");
    ca->add_option("--settle-ms", cl.capture.settleMs,
                   "Wait after a pattern is shown, before the picture");
    ca->add_option("--bind", cl.capture.masterHost,
                   "Interface to bind the wall's ports on (default all)");
    ca->add_option("--picture-format", cl.capture.pictureFormat,
                   "The camera's file type, as an extension (jpg, png, tif, pfm)");
    ca->add_option("--period", cl.capture.period, "Phase-shift period, projector pixels")
        ->check(CLI::Range(4, 512));
    ca->add_option("--shifts", cl.capture.shifts, "Phase steps per axis")->check(CLI::Range(3, 32));
}

void addTouch(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* to = cl.touchSubcommand =
        app.add_subcommand("touch", "Fit the touch sensor (0..1) to canvas mapping from four or "
                                    "more touched targets and store it in the config");
    to->add_option("--config", cl.touch.config,
                   "Wall config (rewritten; the old one is kept as .bak)")
        ->required()
        ->check(CLI::ExistingFile);
    to->add_option(
          "--points", cl.touch.points,
          "npr-touch-points JSON: {\"points\": [{\"sensor\": [x, y], \"canvas\": [x, y]}, ...]}")
        ->required()
        ->check(CLI::ExistingFile);
    to->add_flag("--dry-run", cl.touch.dryRun, "Only report the fit");
}

void addPatterns(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* pa = cl.patternsSubcommand = app.add_subcommand(
        "patterns", "Write the structured-light sequence for one projector as PNG signals");
    pa->add_option("--width", cl.patterns.width, "Projector pixels across")->required();
    pa->add_option("--height", cl.patterns.height, "Projector pixels down")->required();
    pa->add_option("--out", cl.patterns.out, "Folder")->required();
    pa->add_option("--gamma", cl.patterns.gamma, "Projector gamma the signals compensate");
    pa->add_option("--period", cl.patterns.period, "Sinusoid period, projector pixels");
    pa->add_option("--shifts", cl.patterns.shifts, "Phase steps per axis");
}

void addPreview(CLI::App& app, CalibrateCommandLine& cl) {
    CLI::App* pr = cl.previewSubcommand =
        app.add_subcommand("preview", "Pictures of the blend maps, the warps and the simulated "
                                      "light on the table (seams.png: grey is on target)");
    pr->add_option("--config", cl.preview.config, "Wall config")
        ->required()
        ->check(CLI::ExistingFile);
    pr->add_option("--out", cl.preview.out, "Folder")->required();
    pr->add_option("--image", cl.preview.image,
                   "A canvas picture to project through the calibration (simulated-image.png)")
        ->check(CLI::ExistingFile);
    pr->add_option("--step", cl.preview.step, "Simulate every N-th canvas pixel");
}

} // namespace

void addSubcommands(CLI::App& app, CalibrateCommandLine& cl) {
    addInspect(app, cl);
    addExport(app, cl);
    addImport(app, cl);
    addCapture(app, cl);
    addTouch(app, cl);
    addPatterns(app, cl);
    addPreview(app, cl);
}

} // namespace npr::calib
