// npr-input's subcommands over the input library.
#include "input/input_tool.h"

#include "core/error.h"
#include "input/hid_source.h"
#include "input/hid_touch.h"
#include "input/tuio.h"
#include "wall/wall_config.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>

namespace npr::input {
namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) {
    gStop = 1;
}

using OnFrameFn = std::function<void(const TouchFrame&)>;

void printLine(const TouchFrame& frame) {
    std::printf("%s\n", toJson(frame).dump().c_str());
    std::fflush(stdout);
}

/// Runs `f` with Ctrl-C and SIGTERM ending the read loops, every error logged.
int guarded(const std::function<int()>& f) {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    try {
        return f();
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}

int dumpDescriptor(const std::filesystem::path& file) {
    const auto bytes = readDescriptorFile(file);
    const HidDescriptor d = parseHidDescriptor(bytes, file);
    nlohmann::json j = describeLayout(d, file);
    j["bytes"] = bytes.size();
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
}

/// Reads the source's frames into `onFrame` until it ends, the time is up or Ctrl-C.
void readFrames(const ToolSource& s, const OnFrameFn& onFrame) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(s.seconds > 0 ? s.seconds : 1e9));
    if (s.tuioPort) {
        TuioReceiver receiver(s.tuioPort);
        spdlog::info("listening for TUIO on UDP port {}", receiver.port());
        while (!gStop && std::chrono::steady_clock::now() < deadline)
            receiver.poll(100, onFrame);
        spdlog::info("{} bundle(s), {} frame(s), {} late frame(s) dropped, {} malformed message(s)",
                     receiver.stats().bundles, receiver.stats().frames, receiver.stats().lateFrames,
                     receiver.stats().malformed);
        return;
    }
    HidSourceOptions options;
    options.setInputMode = !s.noInputMode;
    options.tracker.filter = s.filter;
    options.tracker.dropPalms = !s.keepPalms;
    options.tracker.releaseTimeout = s.releaseTimeout;
    std::unique_ptr<HidTransport> transport =
        !s.replay.empty() ? openReplay(readHidRecording(s.replay),
                                       s.fast ? ReplayPace::Fast : ReplayPace::Recorded)
                          : openDevice(s.device);
    HidTouchReader reader(std::move(transport), options);
    spdlog::info("{}: {} touch report(s) of {} contact(s) each", reader.transport().name(),
                 reader.layout().reports.size(), reader.layout().slotsPerReport());
    while (!gStop && std::chrono::steady_clock::now() < deadline && reader.poll(100, onFrame)) {
    }
    spdlog::info("{} report(s) read, {} not touch reports", reader.reports(), reader.rejected());
}

void askFor(const TouchPointRecorder& r, size_t k) {
    spdlog::info("target {} of {}: touch the grid crossing at canvas ({}, {})", k + 1, r.count(),
                 r.nextTarget().x, r.nextTarget().y);
}

/// One frame into the recorder, the technician told what happened and what comes next.
void feedRecorder(TouchPointRecorder& recorder, const TouchFrame& f) {
    std::string message;
    const size_t k = recorder.recorded();
    switch (recorder.feed(f, message)) {
    case TouchPointRecorder::Result::None:
        return;
    case TouchPointRecorder::Result::Rejected:
        spdlog::warn("target {}: {}; touch it again", k + 1, message);
        return;
    case TouchPointRecorder::Result::Recorded:
        spdlog::info("target {} of {}: {}", k + 1, recorder.count(), message);
        if (!recorder.done())
            askFor(recorder, k + 1);
        else
            gStop = 1;
    }
}

int writePoints(const TouchPointRecorder& recorder, const PointsOptions& p) {
    if (!recorder.done()) {
        spdlog::error("{} of {} targets touched: {} not written", recorder.recorded(),
                      recorder.count(), p.out.string());
        return 1;
    }
    std::ofstream out(p.out, std::ios::trunc);
    out << recorder.toJson().dump(2) << "\n";
    if (!out)
        throw InputError(p.out, "cannot be written");
    spdlog::info("wrote {}; fit and store the mapping: npr-calibrate touch --config {} --points {}",
                 p.out.string(), p.config.string(), p.out.string());
    return 0;
}

} // namespace

int listDevicesTool() {
    return guarded([] {
        const auto devices = listTouchDevices();
        nlohmann::ordered_json out = nlohmann::ordered_json::array();
        for (const HidDeviceInfo& d : devices) {
            char id[16];
            std::snprintf(id, sizeof id, "%04x:%04x", d.vendor, d.product);
            out.push_back({{"id", id},
                           {"path", d.path},
                           {"usage", d.usage == 0x04 ? "touch screen" : "touch pad"},
                           {"manufacturer", d.manufacturer},
                           {"product", d.productName},
                           {"interface", d.interfaceNumber}});
        }
        std::printf("%s\n", out.dump(2).c_str());
        if (devices.empty())
            spdlog::info("no touch screen or touch pad found (is the user allowed to read "
                         "/dev/hidraw*? docs/INPUT.md)");
        return 0;
    });
}

int dumpTool(const ToolSource& source) {
    return guarded([&] {
        if (!source.descriptor.empty())
            return dumpDescriptor(source.descriptor);
        readFrames(source, printLine);
        return 0;
    });
}

int pointsTool(const ToolSource& source, const PointsOptions& p) {
    int cols = 0, rows = 0;
    if (std::sscanf(p.grid.c_str(), "%dx%d", &cols, &rows) != 2 || cols < 2 || rows < 2 ||
        cols * rows > 100) {
        spdlog::error("--grid {}: expected COLSxROWS, at least 2x2 (four targets fit a homography)",
                      p.grid);
        return 2;
    }
    return guarded([&] {
        const WallConfig wall = loadWallConfig(p.config);
        TouchPointRecorder recorder(gridTargets(cols, rows, wall.canvasWidth, wall.canvasHeight),
                                    p.aim);
        spdlog::info("show the grid on the table (npr-render-node --config {} --tile N --pattern "
                     "grid on every tile), then "
                     "touch each target and hold still a moment",
                     p.config.string());
        askFor(recorder, 0);
        readFrames(source, [&](const TouchFrame& f) { feedRecorder(recorder, f); });
        return writePoints(recorder, p);
    });
}

} // namespace npr::input
