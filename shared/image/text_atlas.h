// Text for the interface: labels rasterised by OpenImageIO (FreeType, the DejaVu font Debian
// installs) into one coverage atlas that the overlay draws from.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

struct TextAtlas {
    static constexpr int kPixelHeight = 40; ///< the font's nominal size in atlas pixels
    static constexpr int kCellHeight = 52;  ///< every label's cell: ascent and descent with room
    int width = 0, height = 0;
    std::vector<uint8_t> coverage; ///< one byte a pixel, rows top to bottom
    struct Entry {
        int x = 0, y = 0, width = 0; ///< the label's cell, atlas pixels (kCellHeight high)
    };
    std::vector<Entry> entries; ///< per label, in order
};

/// The font labels use: DejaVu Sans from the system's fonts (fonts-dejavu-core), found once.
/// Empty when there is none (labels are then left out, with one warning in the log).
const std::string& labelFont();

/// Lays the labels out in rows of an atlas at most `maxWidth` wide and renders them.
TextAtlas buildTextAtlas(std::span<const std::string> labels, int maxWidth = 2048);

} // namespace npr
