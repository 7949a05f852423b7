// TilePass: the calibration pass of one tile and its hot reload.
#include "tile_pass.h"

#include "render/gl_context.h"

#include <nlohmann/json.hpp>

namespace npr {

void TilePass::set(std::optional<PassCalibration> calibration) {
    if (!calibration) {
        pass_.reset();
    } else {
        if (!pass_)
            pass_ = std::make_unique<WarpBlendPass>();
        pass_->set(*calibration);
    }
    cpu_ = std::move(calibration);
}

void TilePass::draw(const TileConfig& tile, int framebufferWidth, int framebufferHeight,
                    const std::function<void(int width, int height)>& draw) {
    if (!pass_)
        return draw(framebufferWidth, framebufferHeight);
    pass_->begin(tile.outputWidth, tile.outputHeight);
    draw(tile.outputWidth, tile.outputHeight);
    pass_->apply(framebufferWidth, framebufferHeight);
}

bool TilePass::reloadNow(GlContext& context, TileConfig& tile) {
    source_.forgetStamps();
    lastLook_ = {};
    return reloadIfChanged(context, tile);
}

nlohmann::json TilePass::status() const {
    return {{"source", source_.source().empty() ? "none" : source_.source()},
            {"loaded", source_.error().empty() && (pass_ != nullptr || source_.source().empty())},
            {"error", source_.error()}};
}

bool TilePass::reloadIfChanged(GlContext& context, TileConfig& tile) {
    const auto now = std::chrono::steady_clock::now();
    if (now - lastLook_ < std::chrono::seconds(2))
        return false;
    lastLook_ = now;
    auto update = source_.poll();
    if (!update)
        return false;
    context.makeCurrent();
    set(std::move(update->pass));
    tile.x = update->tile.x, tile.y = update->tile.y;
    tile.width = update->tile.width, tile.height = update->tile.height;
    return true;
}

} // namespace npr
