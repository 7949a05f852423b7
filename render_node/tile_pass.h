// TilePass: the tile's warp-and-blend pass and the calibration it shows, reloaded when the
// config or its MPCDI file changes (looked at every 2 s; a bad file keeps what is shown).
// Without a calibration there is no pass and the tile is a bit-exact crop of the canvas.
#pragma once

#include "render/warp_blend_pass.h"
#include "tile_calibration.h"
#include "wall/wall_config.h"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>

namespace npr {

class GlContext;

class TilePass {
  public:
    TilePass(const WallConfig& wall, int tileId) : source_(wall, tileId) {}
    TilePass(const TilePass&) = delete;
    TilePass& operator=(const TilePass&) = delete;

    /// Loads the tile's first calibration (the GL context must be current).
    void start() { set(source_.initial()); }
    bool active() const { return pass_ != nullptr; }
    /// The calibration's arrays on the CPU, to map the pointer back (nullptr: no pass).
    const PassCalibration* calibration() const { return cpu_ ? &*cpu_ : nullptr; }

    /// Draws through the pass when there is one: `draw(width, height)` renders the tile's
    /// picture into the pass's offscreen target of the tile's output size, then the pass
    /// writes the context's framebuffer; without a pass `draw` renders straight into it.
    void draw(const TileConfig& tile, int framebufferWidth, int framebufferHeight,
              const std::function<void(int width, int height)>& draw);

    /// Every 2 s: takes a changed calibration (context made current) and the tile's new
    /// rectangle (an import may move it; the output keeps its size). True when it changed.
    bool reloadIfChanged(GlContext& context, TileConfig& tile);
    /// Reads the calibration again now, changed or not (the status page's reload).
    bool reloadNow(GlContext& context, TileConfig& tile);
    /// For the status page: where the calibration came from ("none" without one), whether it
    /// loaded, and the last error reading it.
    nlohmann::json status() const;

  private:
    void set(std::optional<PassCalibration> calibration);

    TileCalibrationSource source_;
    std::unique_ptr<WarpBlendPass> pass_;
    std::optional<PassCalibration> cpu_;
    std::chrono::steady_clock::time_point lastLook_ = std::chrono::steady_clock::now();
};

} // namespace npr
