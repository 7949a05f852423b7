// The label atlas, through OpenImageIO's text rendering.
#include "image/text_atlas.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace npr {

const std::string& labelFont() {
    static const std::string font = [] {
        for (const char* path :
             {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
              "/usr/share/fonts/TTF/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"})
            if (std::filesystem::exists(path))
                return std::string(path);
        spdlog::warn("no DejaVuSans.ttf under /usr/share/fonts (Debian: fonts-dejavu-core): "
                     "interface labels are left out");
        return std::string();
    }();
    return font;
}

TextAtlas buildTextAtlas(std::span<const std::string> labels, int maxWidth) {
    using namespace OIIO;
    TextAtlas atlas;
    const std::string& font = labelFont();
    constexpr int kPad = 4, kBaseline = 40;
    // Shelf packing: labels left to right, a new row when one does not fit.
    int x = 0, y = 0, widest = 1;
    for (const std::string& text : labels) {
        int w = 2 * kPad;
        if (!font.empty() && !text.empty()) {
            const ROI size = ImageBufAlgo::text_size(text, TextAtlas::kPixelHeight, font);
            if (size.defined())
                w = std::min(size.width() + 2 * kPad, maxWidth);
        }
        if (x + w > maxWidth)
            x = 0, y += TextAtlas::kCellHeight;
        atlas.entries.push_back({x, y, w});
        x += w;
        widest = std::max(widest, x);
    }
    atlas.width = widest;
    atlas.height = y + TextAtlas::kCellHeight;
    atlas.coverage.assign(size_t(atlas.width) * size_t(atlas.height), 0);
    if (font.empty())
        return atlas;
    ImageBuf buf(ImageSpec(atlas.width, atlas.height, 1, TypeDesc::FLOAT));
    ImageBufAlgo::zero(buf);
    const float white[] = {1.0f};
    for (size_t i = 0; i < labels.size(); ++i) {
        const TextAtlas::Entry& e = atlas.entries[i];
        if (labels[i].empty())
            continue;
        // Clipped to its own cell, so a label never bleeds into its neighbour.
        const ROI cell(e.x, e.x + e.width, e.y, e.y + TextAtlas::kCellHeight, 0, 1, 0, 1);
        if (!ImageBufAlgo::render_text(
                buf, e.x + kPad, e.y + kBaseline, labels[i], TextAtlas::kPixelHeight, font, white,
                ImageBufAlgo::TextAlignX::Left, ImageBufAlgo::TextAlignY::Baseline, 0, cell))
            spdlog::warn("label \"{}\": {}", labels[i], buf.geterror());
    }
    std::vector<float> pixels(atlas.coverage.size());
    buf.get_pixels(ROI::All(), TypeDesc::FLOAT, pixels.data());
    for (size_t i = 0; i < pixels.size(); ++i)
        atlas.coverage[i] = uint8_t(std::lround(std::clamp(pixels[i], 0.0f, 1.0f) * 255.0f));
    return atlas;
}

} // namespace npr
