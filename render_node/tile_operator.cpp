// The status page's requests on a tile.
#include "tile_operator.h"

#include "frame_output.h"
#include "master_channel.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "tile_pass.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace npr {

ThumbnailMessage makeThumbnail(const Image& frame, int maxSide) {
    ThumbnailMessage t;
    if (frame.width <= 0 || frame.height <= 0 || frame.channels <= 0)
        return t;
    maxSide = std::clamp(maxSide, 8, ThumbnailMessage::kMaxSide);
    const double scale =
        std::min(1.0, double(maxSide) / double(std::max(frame.width, frame.height)));
    const int w = std::max(1, int(std::lround(frame.width * scale)));
    const int h = std::max(1, int(std::lround(frame.height * scale)));
    const Image small = resizeImage(frame, w, h);
    t.width = uint16_t(w), t.height = uint16_t(h);
    t.rgb.resize(size_t(w) * size_t(h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const float v = small.row(y)[size_t(x) * size_t(small.channels) +
                                             size_t(std::min(c, small.channels - 1))];
                t.rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] =
                    uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
            }
    return t;
}

void TileOperator::drawPattern() {
    p_.context.makeCurrent();
    if (!renderer_)
        renderer_ = std::make_unique<PatternRenderer>();
    const TileConfig& tile = p_.tile;
    const RenderView view{float(tile.x), float(tile.y), float(tile.width), float(tile.height)};
    p_.pass.draw(tile, p_.context.width(), p_.context.height(), [&](int w, int h) {
        renderer_->draw(parsed_, view, float(p_.wall.canvasWidth), float(p_.wall.canvasHeight), w,
                        h);
    });
    Renderer::finish();
}

void TileOperator::redraw() {
    if (!showing())
        return;
    drawPattern();
    Image pixels;
    if (p_.output.wantsPixels())
        pixels = Renderer::readPixels(p_.context.width(), p_.context.height());
    p_.context.present();
    p_.output.shown(pattern_, std::move(pixels));
}

void TileOperator::showPattern(const std::string& text) {
    std::string error;
    if (!parsePattern(text, parsed_, error)) {
        spdlog::warn("tile {}: {}", p_.tile.id, error);
        return;
    }
    pattern_ = text;
    spdlog::info("tile {}: showing the {} set-up pattern (from the status page)", p_.tile.id, text);
    redraw();
}

void TileOperator::sendThumbnail(const OperatorMessage& m) {
    if (showing())
        drawPattern();
    else
        p_.drawCanvas();
    const Image frame = Renderer::readPixels(p_.context.width(), p_.context.height());
    ThumbnailMessage t = makeThumbnail(frame, m.maxSide);
    if (t.rgb.empty())
        return;
    t.node = p_.channel.nodeId();
    t.request = m.request;
    p_.channel.send(encode(t));
}

bool TileOperator::handle(const OperatorMessage& m, bool& canvasBack) {
    canvasBack = false;
    switch (m.action) {
    case OperatorMessage::Action::Pattern:
        showPattern(m.pattern);
        return false;
    case OperatorMessage::Action::PatternOff:
        if (showing())
            spdlog::info("tile {}: set-up pattern off, back to the canvas", p_.tile.id);
        canvasBack = showing();
        pattern_.clear();
        return false;
    case OperatorMessage::Action::ReloadCalibration:
        p_.pass.reloadNow(p_.context, p_.tile);
        canvasBack = !showing();
        redraw();
        return false;
    case OperatorMessage::Action::Thumbnail:
        sendThumbnail(m);
        return false;
    case OperatorMessage::Action::Restart:
        spdlog::warn("tile {}: restart asked for by the status page: exiting to be started again",
                     p_.tile.id);
        return true;
    }
    return false;
}

} // namespace npr
