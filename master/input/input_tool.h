// npr-input's subcommands (docs/INPUT.md): list the digitizers, print a descriptor's layout,
// print touch frames as JSON lines exactly as the master sees them, record touch calibration
// targets. Frames go to stdout, everything said about them to the log (stderr).
#pragma once

#include "input/touch_points.h"

#include <filesystem>
#include <string>

namespace npr::input {

/// Where `dump` and `points` read from: exactly one of descriptor, replay, device, TUIO port.
struct ToolSource {
    std::filesystem::path descriptor; ///< dump only: a report descriptor file
    std::filesystem::path replay;     ///< a hid-recorder file
    std::string device;               ///< VID:PID or /dev/hidrawN
    int tuioPort = 0;
    bool fast = false;        ///< a replay as fast as possible
    bool noInputMode = false; ///< leave the device's Input Mode feature alone
    bool filter = false, keepPalms = false;
    double releaseTimeout = 0.5;
    double seconds = 0; ///< devices and TUIO: stop after this long (0: until Ctrl-C)
};

struct PointsOptions {
    std::filesystem::path config, out;
    std::string grid = "3x3";
    TouchPointRecorder::Options aim;
};

/// Each returns the exit code: 0, 1 for bad input (named in the log), 2 for a bad option.
int listDevicesTool();
int dumpTool(const ToolSource& source);
int pointsTool(const ToolSource& source, const PointsOptions& points);

} // namespace npr::input
