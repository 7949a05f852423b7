// The composite of the tiles' last frames.
#include "supervisor/wall_picture.h"

#include "calibration/blend.h"
#include "calibration/projection.h"
#include "calibration/wall_calibration.h"

#include <spdlog/spdlog.h>

namespace npr {
namespace {

/// The light the calibrated projectors put on the table, as a picture of the canvas.
Image simulatedLight(const WallConfig& wall, const std::vector<Image>& shown) {
    const auto cal = calib::loadWallCalibration(wall);
    const double b = wall.calibration.blackLevel;
    std::vector<calib::CanvasRect> rects;
    for (const auto& t : cal.tiles)
        rects.push_back(t.rect);
    const int n = calib::BlendLayout(rects, {}).maxCoverage();
    return calib::lightToSignal(
        calib::simulateProjection(cal, shown, wall.canvasWidth, wall.canvasHeight, {b, 1}), n * b,
        b, wall.calibration.contentGamma);
}

} // namespace

Image placeTiles(const WallConfig& wall, const std::vector<Image>& shown) {
    Image composite;
    composite.width = wall.canvasWidth;
    composite.height = wall.canvasHeight;
    composite.channels = 4;
    composite.pixels.assign(size_t(composite.width) * size_t(composite.height) * 4, 0.0f);
    for (size_t i = 0; i < wall.tiles.size() && i < shown.size(); ++i) {
        const auto& t = wall.tiles[i];
        Image image = shown[i];
        if (image.pixels.empty())
            continue;
        if (image.width != t.width || image.height != t.height)
            image = resizeImage(image, t.width, t.height);
        for (int y = 0; y < t.height; ++y)
            for (int x = 0; x < t.width; ++x)
                for (int c = 0; c < 4; ++c)
                    composite.row(t.y + y)[size_t(t.x + x) * 4 + size_t(c)] =
                        c < image.channels
                            ? image.row(y)[size_t(x) * size_t(image.channels) + size_t(c)]
                            : 1.0f;
    }
    return composite;
}

bool writeWallPicture(const WallConfig& wall, const std::filesystem::path& out) {
    std::vector<Image> shown;
    int placed = 0;
    for (const auto& t : wall.tiles) {
        const auto file = out / ("tile-" + std::to_string(t.id) + ".png");
        if (!std::filesystem::exists(file)) {
            spdlog::warn("tile {} wrote no last frame ({}): black in wall.png", t.id,
                         file.string());
            Image black; // what a projector that shows nothing adds
            black.width = t.outputWidth, black.height = t.outputHeight, black.channels = 4;
            black.pixels.assign(size_t(black.width) * size_t(black.height) * 4, 0.0f);
            shown.push_back(std::move(black));
            continue;
        }
        shown.push_back(readImage(file));
        ++placed;
    }
    Image composite;
    if (!wall.calibration.present) {
        composite = placeTiles(wall, shown);
    } else {
        try {
            composite = simulatedLight(wall, shown);
        } catch (const std::exception& e) {
            spdlog::error("wall.png: {}", e.what());
        }
    }
    if (composite.pixels.empty())
        return false;
    writeImage(out / "wall.png", composite);
    spdlog::info(
        "wrote {} ({} of {} tiles{})", (out / "wall.png").string(), placed, wall.tiles.size(),
        wall.calibration.present ? ", the simulated light of the calibrated projectors" : "");
    return true;
}

} // namespace npr
