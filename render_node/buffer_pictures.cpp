// A render node's buffer pictures: which it shows, as the renderer's background.
#include "buffer_pictures.h"

#include "image/image_io.h"
#include "render/canvas_window.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace npr {

bool BufferPictures::arrived(BufferImageMessage&& m, Renderer& renderer, const Replica& replica) {
    ++received_;
    const bool forTile = !m.overlay && tile_.showBuffer == int(m.view);
    // The palette's view is for the canvas tiles; a tile given over to a buffer keeps it.
    const bool forCanvas = m.overlay && tile_.showBuffer < 0;
    if (!forTile && !forCanvas)
        return false;
    if (forCanvas && m.width == 0) { // the view is off: the canvas again
        overlayView_ = -1;
        if (!shown_)
            return false;
        shown_ = false, picture_ = {};
        renderer.setBackgroundImage({}, 0, 0);
        loadBackground(renderer, replica);
        spdlog::info("tile {}: the canvas again", tile_.id);
        return true;
    }
    picture_ = {};
    picture_.width = m.width, picture_.height = m.height, picture_.channels = 3;
    picture_.pixels.resize(m.rgb.size());
    for (size_t i = 0; i < m.rgb.size(); ++i)
        picture_.pixels[i] = float(m.rgb[i]) * (1.0f / 255.0f);
    renderer.setBackgroundImage(picture_, float(replica.canvasWidth()),
                                float(replica.canvasHeight()), true);
    if (!shown_ || (forCanvas && overlayView_ != int(m.view)))
        spdlog::info("tile {}: showing the {} buffer of layer {}", tile_.id,
                     kBufferViewNames[m.view], m.layer);
    if (forCanvas)
        overlayView_ = int(m.view);
    shown_ = true;
    ++used_;
    return true;
}

void BufferPictures::loadBackground(Renderer& renderer, const Replica& replica) {
    const float w = float(replica.canvasWidth()), h = float(replica.canvasHeight());
    if (shown_)
        return renderer.setBackgroundImage(picture_, w, h, true);
    loadScene(renderer, {{}, {}, sceneFromJson(replica.scene()).background}, int(w), int(h));
}

void BufferPictures::stats(nlohmann::json& out) const {
    out["show"] = tile_.showBuffer >= 0
                      ? std::string("buffer:") + kBufferViewNames[tile_.showBuffer]
                      : std::string(overlayView_ >= 0 ? "canvas+view" : "canvas");
    out["bufferImages"] = {{"received", received_}, {"shown", used_}};
}

std::vector<uint32_t> heldRegions(const WallConfig& wall, const TileConfig& tile) {
    if (tile.showBuffer >= 0)
        return {};
    return wall.regionGrid().around(
        {float(tile.x), float(tile.y), float(tile.width), float(tile.height)});
}

} // namespace npr
