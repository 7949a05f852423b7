// chooseTile and openTileContext.
#include "node_setup.h"

#include "core/error.h"
#include "render/glfw_window.h"
#include "render/headless_egl.h"
#include "render/renderer.h"

namespace npr {

TileConfig chooseTile(const NodeOptions& o, const WallConfig& wall) {
    TileConfig tile;
    if (o.tile == kWholeCanvas) {
        tile.id = kWholeCanvas;
        tile.width = tile.outputWidth = wall.canvasWidth;
        tile.height = tile.outputHeight = wall.canvasHeight;
        return tile;
    }
    if (const TileConfig* t = wall.tile(o.tile))
        return *t;
    std::string ids;
    for (const TileConfig& t : wall.tiles)
        ids += (ids.empty() ? "" : ", ") + std::to_string(t.id);
    throw InputError(o.config,
                     "has no tile " + std::to_string(o.tile) + " (its tiles: " + ids + ")");
}

std::unique_ptr<GlContext> openTileContext(const NodeOptions& o, const TileConfig& tile,
                                           GlfwWindow*& window) {
    window = nullptr;
    if (o.headless || !GlfwWindow::displayAvailable())
        return std::make_unique<HeadlessEgl>(tile.outputWidth, tile.outputHeight);
    WindowOptions w;
    w.title = tile.id == kWholeCanvas ? "NPR wall: whole canvas"
                                      : "NPR wall: tile " + std::to_string(tile.id);
    w.width = tile.outputWidth;
    w.height = tile.outputHeight;
    w.fullscreen = tile.fullscreen;
    w.monitor = tile.monitor;
    w.vsync = false; // the master's SWAP paces the wall
    auto made = std::make_unique<GlfwWindow>(w);
    window = made.get();
    return made;
}

void warmUp(Renderer& renderer, const GlContext& context) {
    std::vector<Primitive> one(kPrimitiveKindCount);
    for (int k = 0; k < kPrimitiveKindCount; ++k)
        one[size_t(k)].kind = PrimitiveKind(k), one[size_t(k)].id = uint32_t(k + 1),
        one[size_t(k)].size = 4;
    const RenderLayer warm{one, true, 1.0f};
    renderer.draw(std::span(&warm, 1), RenderView{0, 0, 64, 64}, context.width(), context.height(),
                  {0, 0, 0});
    Renderer::finish();
}

} // namespace npr
