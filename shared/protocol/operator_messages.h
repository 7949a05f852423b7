// The status page's traffic between the master and one tile (docs/OPERATOR.md): the master
// asks a tile for a set-up pattern, a calibration reload, a restart or a thumbnail; the tile
// answers a thumbnail request with its last presented frame, small. Both are bounded and
// decoded with every field checked (tests/fuzz/fuzz_operator_messages.cpp).
#pragma once

#include "protocol/message.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

struct OperatorMessage {
    enum class Action : uint8_t {
        Pattern = 1,           ///< show `pattern` instead of the canvas (through the calibration)
        PatternOff = 2,        ///< back to the canvas
        ReloadCalibration = 3, ///< read the tile's calibration again now
        Restart = 4,           ///< exit, to be started again (npr-wall, systemd's Restart=always)
        Thumbnail = 5,         ///< send a thumbnail of the last presented frame
    };
    static constexpr size_t kMaxPattern = 32;
    Action action = Action::Thumbnail;
    std::string pattern;    ///< Pattern: grid, ramps, white, gray:N
    uint16_t maxSide = 320; ///< Thumbnail: its longer side at most this many pixels
    uint64_t request = 0;   ///< echoed in the thumbnail
};
std::vector<uint8_t> encode(const OperatorMessage& m);
bool decode(std::span<const uint8_t> bytes, OperatorMessage& out, std::string& error);
const char* toString(OperatorMessage::Action action);
/// Whether `text` names a set-up pattern: grid, ramps, white or gray:N (N 0..255; grey too).
bool checkSetupPattern(const std::string& text, std::string& error);

/// RGB, 8 bits, top row first.
struct ThumbnailMessage {
    static constexpr int kMaxSide = 512;
    uint32_t node = 0;
    uint64_t request = 0; ///< the OperatorMessage's it answers
    uint64_t frame = 0;   ///< the frame it shows
    uint16_t width = 0, height = 0;
    std::vector<uint8_t> rgb; ///< width * height * 3 bytes
};
std::vector<uint8_t> encode(const ThumbnailMessage& m);
bool decode(std::span<const uint8_t> bytes, ThumbnailMessage& out, std::string& error);

} // namespace npr
