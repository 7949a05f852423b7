// npr-input: touch diagnostics. Parses the command line and hands over to input/input_tool.h:
// descriptors, the digitizers hidapi sees, touch frames as JSON lines, calibration targets.
#include "input/input_tool.h"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
    // Frames go to stdout; everything said about them to stderr.
    spdlog::set_default_logger(spdlog::stderr_color_mt("npr-input"));
    CLI::App app{"npr-input: touch input diagnostics (docs/INPUT.md).\n"
                 "  npr-input list                                   touch screens and touch pads "
                 "hidapi can see\n"
                 "  npr-input dump --hid-descriptor FILE.txt         the parsed layout of a report "
                 "descriptor, as JSON\n"
                 "  npr-input dump --hid-replay FILE.hid [--fast]    one JSON line per touch frame "
                 "of a hid-recorder file\n"
                 "  npr-input dump --hid-device VID:PID|/dev/hidrawN one JSON line per touch frame "
                 "of a device, until Ctrl-C\n"
                 "  npr-input dump --tuio PORT                       one JSON line per TUIO 1.1 / "
                 "2.0 frame received on UDP PORT\n"
                 "  npr-input points --config C --hid-device ID --out touches.json\n"
                 "                                                   record touch calibration "
                 "targets for npr-calibrate touch"};
    app.require_subcommand(1);
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI::App* list = app.add_subcommand(
        "list", "List the touch screens and touch pads (usage page 0x0D, usage 0x04 or 0x05)");
    CLI::App* dump =
        app.add_subcommand("dump", "Print a descriptor's layout, or touch frames as JSON lines");
    CLI::App* points = app.add_subcommand(
        "points", "Record touch calibration targets: touch the grid pattern's crossings as asked");
    npr::input::ToolSource s;
    const auto addSources = [&](CLI::App* sub, bool withDescriptor) {
        auto* sources = sub->add_option_group("source", "what to read");
        if (withDescriptor)
            sources
                ->add_option("--hid-descriptor", s.descriptor,
                             "A report descriptor: hex text with # comments, or raw bytes (sysfs)")
                ->check(CLI::ExistingFile);
        sources->add_option("--hid-replay", s.replay, "A hid-recorder file (R:, N:, I:, E: lines)")
            ->check(CLI::ExistingFile);
        sources->add_option("--hid-device", s.device,
                            "A digitizer: VID:PID in hex (see npr-input list) or /dev/hidrawN");
        sources
            ->add_option("--tuio", s.tuioPort,
                         "Listen for TUIO bundles on this UDP port (3333 is TUIO's own)")
            ->check(CLI::Range(1, 65535));
        sources->require_option(1);
        sub->add_flag("--fast", s.fast,
                      "--hid-replay: as fast as possible instead of at the recorded pace");
        sub->add_flag("--no-input-mode", s.noInputMode,
                      "--hid-device: do not set the Input Mode feature to multi-input");
        sub->add_flag("--filter", s.filter, "Smooth positions with the 1-euro filter");
        sub->add_flag(
            "--keep-palms", s.keepPalms,
            "Report contacts the device marks as palms (Confidence 0) instead of dropping them");
        sub->add_option("--release-timeout", s.releaseTimeout,
                        "Seconds of silence after which a contact is released")
            ->default_val(0.5)
            ->check(CLI::Range(0.01, 60.0));
        sub->add_option("--seconds", s.seconds,
                        "Stop after this many seconds (devices and TUIO; 0: until Ctrl-C)")
            ->check(CLI::Range(0.0, 1e6));
    };
    addSources(dump, true);
    addSources(points, false);
    npr::input::PointsOptions p;
    points
        ->add_option("--config", p.config, "The wall's config (its canvas size places the targets)")
        ->required()
        ->check(CLI::ExistingFile);
    points->add_option("--out", p.out, "The npr-touch-points file to write")->required();
    points
        ->add_option(
            "--grid", p.grid,
            "Targets, COLSxROWS, at the grid pattern's crossings from 10% to 90% of the canvas")
        ->default_val("3x3");
    points->add_option("--min-seconds", p.aim.minSeconds, "Shortest touch taken as an aim")
        ->default_val(0.15)
        ->check(CLI::Range(0.0, 10.0));
    points
        ->add_option("--max-travel", p.aim.maxTravel,
                     "Farthest a resting finger may wander, in sensor units")
        ->default_val(0.02)
        ->check(CLI::Range(0.0, 1.0));
    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    if (*list)
        return npr::input::listDevicesTool();
    if (*dump)
        return npr::input::dumpTool(s);
    return npr::input::pointsTool(s, p);
}
