// Patterns instead of the canvas: the structured-light pictures npr-calibrate capture asks a
// tile for (drawn raw: no warp, no blend), and the set-up pictures of --pattern (grid, ramps,
// white, gray) drawn through the tile's calibration for a technician to check alignment.
#pragma once

#include "calibration/response.h"
#include "node.h"
#include "protocol/message.h"
#include "render/pattern_renderer.h"
#include "wall/wall_config.h"

namespace npr {

class FrameOutput;
class GlContext;
class GlfwWindow;
class MasterChannel;

/// npr-calibrate capture's side on a node, between the first PATTERN and the end marker.
class CapturePatterns {
  public:
    explicit CapturePatterns(const WallConfig& wall);

    bool active() const { return active_; }
    /// The capture stopped without its end marker (the master said bye).
    void stop() { active_ = false; }
    /// Shows `p`: this tile's pattern, or black when it is another tile's turn; presents it and
    /// answers READY with its sequence number. The end marker returns the node to the canvas
    /// (`active()` false).
    void show(const PatternMessage& p, GlContext& context, MasterChannel& channel,
              const FrameOutput& output, int tileId);

  private:
    PatternRenderer renderer_;
    calib::Response response_;
    bool active_ = false;
};

/// `--pattern`: the set-up picture until the window closes (or once, headless, into
/// --last-frame and --dump/pattern.png); the calibration is reloaded while it shows.
int runPatternMode(const NodeOptions& options, const WallConfig& wall, TileConfig tile,
                   GlContext& context, GlfwWindow* window, bool (*stopRequested)());

} // namespace npr
