// chooseTile and openTileContext, and runNode: the config, the tile, the context, then the
// set-up pattern or the node's loop.
#include "node_setup.h"

#include "protocol/buffer_image.h"

#include "core/error.h"
#include "pattern_mode.h"
#include "render/glfw_window.h"
#include "render/headless_egl.h"
#include "render/renderer.h"

#include <spdlog/spdlog.h>

#include <csignal>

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

void logStart(const TileConfig& tile, const std::string& master) {
    spdlog::info(
        "tile {}: {} of canvas rectangle {},{} {}x{} on a {}x{} output, master {}", tile.id,
        tile.showBuffer >= 0 ? std::string("the ") + kBufferViewNames[tile.showBuffer] + " buffer"
                             : std::string("the canvas"),
        tile.x, tile.y, tile.width, tile.height, tile.outputWidth, tile.outputHeight, master);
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

namespace {

volatile std::sig_atomic_t gStop = 0;
void onSignal(int) {
    gStop = 1;
}
bool stopRequested() {
    return gStop != 0;
}

int startNode(const NodeOptions& o) {
    const WallConfig wall = loadWallConfig(o.config);
    if (!wall.hasWall())
        throw InputError(o.config, "has no wall section: a render node needs the wall's tiles");
    const TileConfig tile = chooseTile(o, wall);
    GlfwWindow* window = nullptr;
    const std::unique_ptr<GlContext> context = openTileContext(o, tile, window);
    if (!o.pattern.empty())
        return runPatternMode(o, wall, tile, *context, window, stopRequested);
    return runJoinedNode(o, wall, tile, *context, window, stopRequested);
}

} // namespace

int runNode(const NodeOptions& o) {
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    try {
        return startNode(o);
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {}", o.tile, e.what());
        return 1;
    }
}

} // namespace npr
