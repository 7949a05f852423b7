// Before the node runs: which tile it draws and the GL context it draws into.
#pragma once

#include "node.h"
#include "render/gl_context.h"
#include "wall/wall_config.h"

#include "protocol/message.h"

#include <chrono>
#include <memory>

namespace npr {

class GlfwWindow;
class Renderer;

/// The tile the options name: one of the config's, or the whole canvas at canvas size. An
/// unknown id is an InputError that lists the config's tiles.
TileConfig chooseTile(const NodeOptions& options, const WallConfig& wall);
/// A window on the tile's projector when there is a display (and not --headless), else
/// headless EGL at the tile's output size; `window` is the window or nullptr.
std::unique_ptr<GlContext> openTileContext(const NodeOptions& options, const TileConfig& tile,
                                           GlfwWindow*& window);
/// While the snapshot is on its way: a first draw compiles the shader variants and uploads
/// the built-in textures, so the first real frame is not late.
void warmUp(Renderer& renderer, const GlContext& context);
/// The log's first line about the tile: what it shows, its rectangle and output, the master.
void logStart(const TileConfig& tile, const std::string& master);

/// The node's loop (node.cpp) on a chosen tile and context, until the master's bye, the window
/// closing or `stop` saying so (a signal); returns the exit code.
int runJoinedNode(const NodeOptions& options, const WallConfig& wall, const TileConfig& tile,
                  GlContext& context, GlfwWindow* window, bool (*stop)());

/// The monotonic clock in microseconds (the master's input stamps are on the same clock).
inline uint64_t micros() {
    return uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count());
}
inline NodeRect rectOf(const TileConfig& t) {
    return {float(t.x), float(t.y), float(t.width), float(t.height)};
}

} // namespace npr
