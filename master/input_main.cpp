// npr-input: touch diagnostics. Parses descriptors, lists digitizers, and prints the touch
// frames of a device, a recording or a TUIO port as JSON lines, exactly as the master sees them.
#include "core/error.h"
#include "input/hid_source.h"
#include "input/hid_touch.h"
#include "input/touch_points.h"
#include "input/tuio.h"
#include "wall/wall_config.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>

namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

using OnFrameFn = std::function<void(const npr::input::TouchFrame&)>;

void printLine(const npr::input::TouchFrame& frame) {
    std::printf("%s\n", npr::input::toJson(frame).dump().c_str());
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
    // Frames go to stdout; everything said about them to stderr.
    spdlog::set_default_logger(spdlog::stderr_color_mt("npr-input"));
    CLI::App app{"npr-input: touch input diagnostics (docs/INPUT.md).\n"
                 "  npr-input list                                   touch screens and touch pads hidapi can see\n"
                 "  npr-input dump --hid-descriptor FILE.txt         the parsed layout of a report descriptor, as JSON\n"
                 "  npr-input dump --hid-replay FILE.hid [--fast]    one JSON line per touch frame of a hid-recorder file\n"
                 "  npr-input dump --hid-device VID:PID|/dev/hidrawN one JSON line per touch frame of a device, until Ctrl-C\n"
                 "  npr-input dump --tuio PORT                       one JSON line per TUIO 1.1 / 2.0 frame received on UDP PORT\n"
                 "  npr-input points --config C --hid-device ID --out touches.json\n"
                 "                                                   record touch calibration targets for npr-calibrate touch"};
    app.require_subcommand(1);
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI::App* list = app.add_subcommand("list", "List the touch screens and touch pads (usage page 0x0D, usage 0x04 or 0x05)");
    CLI::App* dump = app.add_subcommand("dump", "Print a descriptor's layout, or touch frames as JSON lines");
    CLI::App* points = app.add_subcommand("points", "Record touch calibration targets: touch the grid pattern's crossings as asked");
    std::string descriptorFile, replayFile, device;
    int tuioPort = 0;
    bool fast = false, noInputMode = false, filter = false, keepPalms = false;
    double releaseTimeout = 0.5, seconds = 0;
    const auto addSources = [&](CLI::App* sub, bool withDescriptor) {
        auto* sources = sub->add_option_group("source", "what to read");
        if (withDescriptor)
            sources->add_option("--hid-descriptor", descriptorFile, "A report descriptor: hex text with # comments, or raw bytes (sysfs)")
                ->check(CLI::ExistingFile);
        sources->add_option("--hid-replay", replayFile, "A hid-recorder file (R:, N:, I:, E: lines)")->check(CLI::ExistingFile);
        sources->add_option("--hid-device", device, "A digitizer: VID:PID in hex (see npr-input list) or /dev/hidrawN");
        sources->add_option("--tuio", tuioPort, "Listen for TUIO bundles on this UDP port (3333 is TUIO's own)")->check(CLI::Range(1, 65535));
        sources->require_option(1);
        sub->add_flag("--fast", fast, "--hid-replay: as fast as possible instead of at the recorded pace");
        sub->add_flag("--no-input-mode", noInputMode, "--hid-device: do not set the Input Mode feature to multi-input");
        sub->add_flag("--filter", filter, "Smooth positions with the 1-euro filter");
        sub->add_flag("--keep-palms", keepPalms, "Report contacts the device marks as palms (Confidence 0) instead of dropping them");
        sub->add_option("--release-timeout", releaseTimeout, "Seconds of silence after which a contact is released")
            ->default_val(0.5)
            ->check(CLI::Range(0.01, 60.0));
        sub->add_option("--seconds", seconds, "Stop after this many seconds (devices and TUIO; 0: until Ctrl-C)")->check(CLI::Range(0.0, 1e6));
    };
    addSources(dump, true);
    addSources(points, false);
    std::filesystem::path pointsConfig, pointsOut;
    std::string grid = "3x3";
    npr::input::TouchPointRecorder::Options aim;
    points->add_option("--config", pointsConfig, "The wall's config (its canvas size places the targets)")->required()->check(CLI::ExistingFile);
    points->add_option("--out", pointsOut, "The npr-touch-points file to write")->required();
    points->add_option("--grid", grid, "Targets, COLSxROWS, at the grid pattern's crossings from 10% to 90% of the canvas")->default_val("3x3");
    points->add_option("--min-seconds", aim.minSeconds, "Shortest touch taken as an aim")->default_val(0.15)->check(CLI::Range(0.0, 10.0));
    points->add_option("--max-travel", aim.maxTravel, "Farthest a resting finger may wander, in sensor units")->default_val(0.02)->check(CLI::Range(0.0, 1.0));
    CLI11_PARSE(app, argc, argv);
    spdlog::set_level(spdlog::level::from_str(level));
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    using namespace npr::input;
    try {
        if (*list) {
            const auto devices = listTouchDevices();
            nlohmann::ordered_json out = nlohmann::ordered_json::array();
            for (const HidDeviceInfo& d : devices) {
                char id[16];
                std::snprintf(id, sizeof id, "%04x:%04x", d.vendor, d.product);
                out.push_back({{"id", id}, {"path", d.path}, {"usage", d.usage == 0x04 ? "touch screen" : "touch pad"},
                               {"manufacturer", d.manufacturer}, {"product", d.productName}, {"interface", d.interfaceNumber}});
            }
            std::printf("%s\n", out.dump(2).c_str());
            if (devices.empty()) spdlog::info("no touch screen or touch pad found (is the user allowed to read /dev/hidraw*? docs/INPUT.md)");
            return 0;
        }
        if (!descriptorFile.empty()) {
            const auto bytes = readDescriptorFile(descriptorFile);
            const HidDescriptor d = parseHidDescriptor(bytes, descriptorFile);
            nlohmann::json j = describeLayout(d, descriptorFile);
            j["bytes"] = bytes.size();
            std::printf("%s\n", j.dump(2).c_str());
            return 0;
        }
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                      std::chrono::duration<double>(seconds > 0 ? seconds : 1e9));
        // What every frame goes to: a line each, or the target recorder.
        std::unique_ptr<TouchPointRecorder> recorder;
        if (*points) {
            const npr::WallConfig wall = npr::loadWallConfig(pointsConfig);
            int cols = 0, rows = 0;
            if (std::sscanf(grid.c_str(), "%dx%d", &cols, &rows) != 2 || cols < 2 || rows < 2 || cols * rows > 100) {
                spdlog::error("--grid {}: expected COLSxROWS, at least 2x2 (four targets fit a homography)", grid);
                return 2;
            }
            recorder = std::make_unique<TouchPointRecorder>(gridTargets(cols, rows, wall.canvasWidth, wall.canvasHeight), aim);
            spdlog::info("show the grid on the table (npr-render-node --config {} --tile N --pattern grid on every tile), then touch "
                         "each target and hold still a moment", pointsConfig.string());
            spdlog::info("target 1 of {}: touch the grid crossing at canvas ({}, {})", recorder->count(), recorder->nextTarget().x,
                         recorder->nextTarget().y);
        }
        const OnFrameFn onFrame = [&](const TouchFrame& f) {
            if (!recorder) return printLine(f);
            std::string message;
            const size_t k = recorder->recorded();
            switch (recorder->feed(f, message)) {
            case TouchPointRecorder::Result::None: return;
            case TouchPointRecorder::Result::Rejected: spdlog::warn("target {}: {}; touch it again", k + 1, message); return;
            case TouchPointRecorder::Result::Recorded:
                spdlog::info("target {} of {}: {}", k + 1, recorder->count(), message);
                if (!recorder->done())
                    spdlog::info("target {} of {}: touch the grid crossing at canvas ({}, {})", k + 2, recorder->count(),
                                 recorder->nextTarget().x, recorder->nextTarget().y);
                else
                    gStop = 1;
            }
        };
        const auto finish = [&]() -> int {
            if (!recorder) return 0;
            if (!recorder->done()) {
                spdlog::error("{} of {} targets touched: {} not written", recorder->recorded(), recorder->count(), pointsOut.string());
                return 1;
            }
            std::ofstream out(pointsOut, std::ios::trunc);
            out << recorder->toJson().dump(2) << "\n";
            if (!out) throw npr::InputError(pointsOut, "cannot be written");
            spdlog::info("wrote {}; fit and store the mapping: npr-calibrate touch --config {} --points {}", pointsOut.string(),
                         pointsConfig.string(), pointsOut.string());
            return 0;
        };
        if (tuioPort) {
            TuioReceiver receiver(tuioPort);
            spdlog::info("listening for TUIO on UDP port {}", receiver.port());
            while (!gStop && std::chrono::steady_clock::now() < deadline) receiver.poll(100, onFrame);
            spdlog::info("{} bundle(s), {} frame(s), {} late frame(s) dropped, {} malformed message(s)", receiver.stats().bundles,
                         receiver.stats().frames, receiver.stats().lateFrames, receiver.stats().malformed);
            return finish();
        }
        HidSourceOptions options;
        options.setInputMode = !noInputMode;
        options.tracker.filter = filter;
        options.tracker.dropPalms = !keepPalms;
        options.tracker.releaseTimeout = releaseTimeout;
        std::unique_ptr<HidTransport> transport;
        if (!replayFile.empty()) transport = openReplay(readHidRecording(replayFile), fast ? ReplayPace::Fast : ReplayPace::Recorded);
        else transport = openDevice(device);
        HidTouchReader reader(std::move(transport), options);
        spdlog::info("{}: {} touch report(s) of {} contact(s) each", reader.transport().name(), reader.layout().reports.size(),
                     reader.layout().slotsPerReport());
        while (!gStop && std::chrono::steady_clock::now() < deadline && reader.poll(100, onFrame)) {
        }
        spdlog::info("{} report(s) read, {} not touch reports", reader.reports(), reader.rejected());
        return finish();
    } catch (const npr::InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}
