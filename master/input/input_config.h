// The config's "input" section: which touch sources the master reads and how each maps to
// canvas coordinates (the whole canvas, a rectangle of it, or the table's touch calibration).
//
//   "input": {
//     "windows": true,          // the mouse in the master's window and in every tile window
//     "sources": [
//       {"type": "hid", "device": "0eef:790a", "map": "calibration"},
//       {"type": "hid-replay", "file": "touches.hid", "pace": "recorded", "loop": true, "map": [0,
//       0, 1400, 1050]},
//       {"type": "tuio", "port": 3333, "user": 1}
//     ]
//   }
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace npr::input {

enum class SourceType : uint8_t { Hid, HidReplay, Tuio };
const char* toString(SourceType type);

struct SourceConfig {
    SourceType type = SourceType::Hid;
    std::string device;              ///< hid: VID:PID or /dev/hidrawN
    std::filesystem::path file;      ///< hid-replay
    bool fast = false, loop = false; ///< hid-replay
    int port = 3333;                 ///< tuio
    int user = 0;                    ///< the parameter buffer's user slot its contacts paint with
    /// sensor (0..1, y down) -> canvas pixels, row-major 3x3
    std::array<double, 9> toCanvas{1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::string mapName = "canvas"; ///< "canvas", "calibration" or "rect" (for logs)
    bool filter = false, keepPalms = false, setInputMode = true;
    double releaseTimeout = 0.5;
    bool objects = false; ///< TUIO objects and blobs paint too (default: fingers only)
};

struct InputConfig {
    bool windows = true;
    std::vector<SourceConfig> sources;
};

/// Reads the "input" section of a config (none: windows only), every problem at once in one
/// InputError naming the file. `touchCalibration` is wall.calibration.touch.sensorToCanvas
/// (empty when the wall has none); canvas size for "map": "canvas".
InputConfig loadInputConfig(const std::filesystem::path& file,
                            const std::vector<double>& touchCalibration, int canvasWidth,
                            int canvasHeight);
/// The same from a config already read, its problems added to `problems`.
InputConfig parseInputConfig(const nlohmann::json& doc, const std::filesystem::path& file,
                             const std::vector<double>& touchCalibration, int canvasWidth,
                             int canvasHeight, std::vector<std::string>& problems);

} // namespace npr::input
