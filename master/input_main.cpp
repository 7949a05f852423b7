// npr-input: touch diagnostics. Parses descriptors, lists digitizers, and prints the touch
// frames of a device, a recording or a TUIO port as JSON lines, exactly as the master sees them.
#include "core/error.h"
#include "input/hid_source.h"
#include "input/hid_touch.h"
#include "input/tuio.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>

namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) { gStop = 1; }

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
                 "  npr-input dump --tuio PORT                       one JSON line per TUIO 1.1 / 2.0 frame received on UDP PORT"};
    app.require_subcommand(1);
    std::string level = "info";
    app.add_option("--log-level", level, "trace, debug, info, warn, error")->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
    CLI::App* list = app.add_subcommand("list", "List the touch screens and touch pads (usage page 0x0D, usage 0x04 or 0x05)");
    CLI::App* dump = app.add_subcommand("dump", "Print a descriptor's layout, or touch frames as JSON lines");
    std::string descriptorFile, replayFile, device;
    int tuioPort = 0;
    bool fast = false, noInputMode = false, filter = false, keepPalms = false;
    double releaseTimeout = 0.5, seconds = 0;
    auto* sources = dump->add_option_group("source", "what to read");
    sources->add_option("--hid-descriptor", descriptorFile, "A report descriptor: hex text with # comments, or raw bytes (sysfs)")
        ->check(CLI::ExistingFile);
    sources->add_option("--hid-replay", replayFile, "A hid-recorder file (R:, N:, I:, E: lines)")->check(CLI::ExistingFile);
    sources->add_option("--hid-device", device, "A digitizer: VID:PID in hex (see npr-input list) or /dev/hidrawN");
    sources->add_option("--tuio", tuioPort, "Listen for TUIO bundles on this UDP port (3333 is TUIO's own)")->check(CLI::Range(1, 65535));
    sources->require_option(1);
    dump->add_flag("--fast", fast, "--hid-replay: as fast as possible instead of at the recorded pace");
    dump->add_flag("--no-input-mode", noInputMode, "--hid-device: do not set the Input Mode feature to multi-input");
    dump->add_flag("--filter", filter, "Smooth positions with the 1-euro filter");
    dump->add_flag("--keep-palms", keepPalms, "Report contacts the device marks as palms (Confidence 0) instead of dropping them");
    dump->add_option("--release-timeout", releaseTimeout, "Seconds of silence after which a contact is released")
        ->default_val(0.5)
        ->check(CLI::Range(0.01, 60.0));
    dump->add_option("--seconds", seconds, "Stop after this many seconds (devices and TUIO; 0: until Ctrl-C)")->check(CLI::Range(0.0, 1e6));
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
        if (tuioPort) {
            TuioReceiver receiver(tuioPort);
            spdlog::info("listening for TUIO on UDP port {}", receiver.port());
            while (!gStop && std::chrono::steady_clock::now() < deadline) receiver.poll(100, printLine);
            spdlog::info("{} bundle(s), {} frame(s), {} late frame(s) dropped, {} malformed message(s)", receiver.stats().bundles,
                         receiver.stats().frames, receiver.stats().lateFrames, receiver.stats().malformed);
            return 0;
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
        while (!gStop && std::chrono::steady_clock::now() < deadline && reader.poll(100, printLine)) {
        }
        spdlog::info("{} report(s) read, {} not touch reports", reader.reports(), reader.rejected());
        return 0;
    } catch (const npr::InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}
