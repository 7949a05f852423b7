// Capture patterns and set-up patterns.
#include "pattern_mode.h"

#include "calibration/structured_light.h"
#include "core/error.h"
#include "frame_output.h"
#include "master_channel.h"
#include "render/glfw_window.h"
#include "render/renderer.h"
#include "tile_pass.h"

#include <spdlog/spdlog.h>

#include <thread>

namespace npr {

CapturePatterns::CapturePatterns(const WallConfig& wall)
    : response_(calib::Response::gamma(wall.calibration.gamma)) {}

void CapturePatterns::show(const PatternMessage& p, GlContext& context, MasterChannel& channel,
                           const FrameOutput& output, int tileId) {
    if (p.index == PatternMessage::kPatternEnd) {
        spdlog::info("tile {}: capture over, back to the canvas", tileId);
        active_ = false;
        return;
    }
    if (!active_)
        spdlog::info("tile {}: structured-light capture: showing patterns", tileId);
    active_ = true;
    const bool mine = p.tile == PatternMessage::kAllTiles || p.tile == channel.nodeId();
    const calib::PatternSequence seq =
        calib::PatternSequence::make(context.width(), context.height(), p.period, p.shifts);
    Image picture;
    if (mine && p.index >= 0 && p.index < seq.count()) {
        picture = seq.signal(p.index, response_);
    } else {
        picture.width = picture.height = 1, picture.channels = 1;
        picture.pixels = {0.0f};
    }
    context.makeCurrent();
    renderer_.drawImage(picture, context.width(), context.height());
    Renderer::finish();
    if (output.dumping())
        output.pattern(p.sequence, Renderer::readPixels(context.width(), context.height()));
    context.present();
    channel.ready(p.sequence);
}

namespace {

void writePatternPictures(const NodeOptions& o, const Image& last, int tileId) {
    for (const auto& file :
         {o.lastFrame, o.dump.empty() ? std::filesystem::path() : o.dump / "pattern.png"}) {
        if (file.empty())
            continue;
        if (file.has_parent_path())
            std::filesystem::create_directories(file.parent_path());
        writeImage(file, last);
        spdlog::info("tile {}: wrote the pattern to {}", tileId, file.string());
    }
}

} // namespace

int runPatternMode(const NodeOptions& o, const WallConfig& wall, TileConfig tile,
                   GlContext& context, GlfwWindow* window, bool (*stopRequested)()) {
    Pattern pattern;
    std::string error;
    if (!parsePattern(o.pattern, pattern, error))
        throw InputError(std::string("--pattern"), error);
    context.makeCurrent();
    TilePass pass(wall, tile.id);
    pass.start();
    PatternRenderer patterns;
    spdlog::info("tile {}: showing the {} pattern{}", tile.id, o.pattern,
                 pass.active() ? " through the calibration" : "");
    Image last;
    do {
        context.makeCurrent();
        const RenderView view{float(tile.x), float(tile.y), float(tile.width), float(tile.height)};
        pass.draw(tile, context.width(), context.height(), [&](int w, int h) {
            patterns.draw(pattern, view, float(wall.canvasWidth), float(wall.canvasHeight), w, h);
        });
        if (!o.lastFrame.empty() || !o.dump.empty())
            last = Renderer::readPixels(context.width(), context.height());
        context.present();
        if (!window)
            break;
        window->pollEvents();
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        pass.reloadIfChanged(context, tile);
    } while (!window->shouldClose() && !stopRequested());
    writePatternPictures(o, last, tile.id);
    return 0;
}

} // namespace npr
