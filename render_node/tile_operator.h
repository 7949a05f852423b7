// The status page's requests on a tile (protocol/operator_messages.h): a set-up pattern drawn
// through the tile's calibration instead of the canvas (the replica keeps following the
// master and the tile stays in the barrier, so turning it off shows the canvas of the moment),
// a calibration reload, a thumbnail of what the tile shows, a restart.
#pragma once

#include "protocol/operator_messages.h"
#include "render/pattern_renderer.h"
#include "wall/wall_config.h"

#include <functional>
#include <memory>
#include <string>

namespace npr {

class FrameOutput;
class GlContext;
class MasterChannel;
class TilePass;

class TileOperator {
  public:
    /// What a request needs of the node: its context, calibration pass, tile, output and
    /// channel, and `drawCanvas` drawing the replica into the framebuffer (no present).
    struct Parts {
        const WallConfig& wall;
        GlContext& context;
        TilePass& pass;
        TileConfig& tile;
        FrameOutput& output;
        MasterChannel& channel;
        std::function<void()> drawCanvas;
    };
    explicit TileOperator(Parts parts) : p_(std::move(parts)) {}

    /// A set-up pattern replaces the canvas.
    bool showing() const { return !pattern_.empty(); }
    const std::string& pattern() const { return pattern_; }
    /// Carries out `m`. Returns true when the node must exit to be started again (Restart);
    /// `canvasBack` is set when the canvas must be drawn and shown again (the pattern is off).
    bool handle(const OperatorMessage& m, bool& canvasBack);
    /// Draws and shows the pattern again (the calibration changed while it showed).
    void redraw();

  private:
    void drawPattern();
    void showPattern(const std::string& text);
    void sendThumbnail(const OperatorMessage& m);

    Parts p_;
    std::unique_ptr<PatternRenderer> renderer_; ///< made on first use (needs the context)
    Pattern parsed_;
    std::string pattern_;
};

/// The framebuffer's picture scaled to fit `maxSide`, as 8-bit RGB (tests use it too).
ThumbnailMessage makeThumbnail(const Image& frame, int maxSide);

} // namespace npr
