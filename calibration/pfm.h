// Portable float maps (PFM): the geometry warps of MPCDI files. The sign of the scale gives
// the byte order (negative: little endian); the row order is not in the file, so it is an
// explicit choice (netpbm and the VESA reference library store rows bottom to top, SGCT top
// first).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr::calib {

enum class RowOrder { BottomToTop, TopToBottom };

struct FloatMap {
    int width = 0, height = 0, channels = 0; ///< channels: 3 ("PF") or 1 ("Pf")
    std::vector<float> values; ///< interleaved, rows top first (after the row order is applied)
    float at(int x, int y, int c) const {
        return values[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)];
    }
};

/// Throws InputError naming `source` for a bad header, a truncated body, or a size over
/// `maxValues` floats.
FloatMap readPfm(std::span<const uint8_t> bytes, const std::string& source,
                 RowOrder order = RowOrder::BottomToTop, size_t maxValues = size_t(1) << 26);
/// Little endian (scale -1), in the given row order.
std::vector<uint8_t> writePfm(const FloatMap& map, RowOrder order = RowOrder::BottomToTop);

} // namespace npr::calib
