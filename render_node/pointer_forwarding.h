// PointerForwarding: the mouse in a tile's window paints on the canvas. A point of the
// window is mapped back through the tile's calibration and rectangle to canvas pixels and
// sent to the master (INPUT), which applies it like any touch. Dark pixels are off the canvas.
#pragma once

#include "render/canvas_window.h"
#include "wall/wall_config.h"

namespace npr {

class GlfwWindow;
class MasterChannel;
class TilePass;

class PointerForwarding {
  public:
    /// Binds the window's mouse; the referenced parts (the node's) outlive it. While `paused`
    /// (a capture shows patterns) no new contact starts.
    PointerForwarding(GlfwWindow& window, MasterChannel& channel, const TilePass& pass,
                      const TileConfig& tile, const bool& paused);

  private:
    WindowPointer pointer_;
};

} // namespace npr
