// The wall section of a config file: where the master listens, how the frame barrier is
// timed, the keys, the journal, and the tiles (each a canvas rectangle shown by one render
// node on one output). Read by the master, npr-wall and every render node.
#pragma once

#include "protocol/regions.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace npr {

struct TileConfig {
    int id = 0;
    int x = 0, y = 0, width = 0, height = 0; ///< the canvas rectangle, canvas pixels
    int outputWidth = 0,
        outputHeight = 0; ///< the projector's pixels (default: the rectangle's size)
    int monitor = 0;
    bool fullscreen = false;
    std::string host;   ///< the machine that drives it (documentation and npr-wall's check)
    std::string region; ///< its region in the calibration's MPCDI file (default "tile<ID>")
    /// "show": "canvas" (the default) or "buffer:NAME" (colour, size, orientation, shape,
    /// motion): the tile shows its rectangle of that buffer of the active layer, as a picture
    /// the master sends (protocol/buffer_image.h), and holds no primitives. -1: the canvas.
    int showBuffer = -1;
};

/// The wall's calibration: blend parameters for maps computed from the layout, or an MPCDI
/// file with measured warps and maps (npr-calibrate writes both); the touch mapping.
struct CalibrationConfig {
    bool present = false;            ///< no section: tiles are shown as rendered (no pass)
    double blendA = 0.5, blendP = 2; ///< Bourke ramp
    double gamma = 2.2;              ///< projector response when there is no measured table
    double contentGamma = 2.2;       ///< how canvas colours are meant to look
    double blackLevel = 0;           ///< a projector's black relative to its white (0: no lift)
    std::filesystem::path response;  ///< measured response table (npr-response JSON)
    std::filesystem::path mpcdi;     ///< warps and maps from this file instead of the layout
    bool mpcdiLenient = false;       ///< read a file from another tool with warnings
    bool pfmTopFirst = false;        ///< the file's PFM rows are stored top first (SGCT)
    double mapScale = 1.0;           ///< computed maps: texels per projector pixel
    std::vector<double> touch; ///< 9 numbers, row-major: touch sensor (0..1) -> canvas pixels;
                               ///< empty: the identity scaled to the canvas
    double touchRmsError = 0;  ///< of the fit that made it, canvas pixels
};

/// wall.operator: the status page and control from a browser (docs/OPERATOR.md).
struct OperatorConfig {
    bool enabled = true;            ///< "listen": "" turns it off
    std::string host = "127.0.0.1"; ///< only this machine unless configured
    int port = 8470;                ///< 0: any free port (logged)
    std::filesystem::path
        tokenFile;                ///< empty: $XDG_CONFIG_HOME (~/.config)/npr-wall/operator.token
    int maxStreams = 16;          ///< simultaneous event streams (more get 503)
    std::filesystem::path webDir; ///< empty: installed beside the programs, else the source's
};

/// How the tiles' swaps are aligned (render_node/swap_sync.h): the network barrier
/// (READY/SWAP), a hardware swap group where the driver has one, or the group when available.
enum class SwapSyncMode { Auto, Software, Hardware };
const char* toString(SwapSyncMode mode);

struct WallConfig {
    std::filesystem::path file;            ///< where it was read from
    int canvasWidth = 0, canvasHeight = 0; ///< from the config's canvas section
    std::string masterHost = "127.0.0.1";
    int publishPort = 5601, controlPort = 5602;
    double rate = 30;                           ///< master ticks per second
    int barrierTimeoutMs = 250;                 ///< longest wait for a late node's READY
    int heartbeatMs = 250;                      ///< how often a node says it is alive
    int heartbeatTimeoutMs = 2000;              ///< silence after which a node is dropped
    SwapSyncMode swapSync = SwapSyncMode::Auto; ///< wall.swapSync: "auto", "software" or "hardware"
    std::filesystem::path masterKeys;           ///< CURVE: both set or neither
    std::filesystem::path nodeKeys;
    std::filesystem::path journalDir; ///< empty: no journal
    double checkpointSeconds = 10;
    bool journalKeepHistory = true; ///< the first checkpoint and every input stay (time-lapses)
    /// wall.regions: what a node receives (shared/protocol/regions.h). Primitives up to
    /// `margin` px in bounding radius travel in regions, larger ones to every node.
    double regionMargin = RegionGrid::kDefaultMargin;
    double regionSmallestMargin = RegionGrid::kDefaultSmallestMargin;
    std::vector<TileConfig> tiles;
    CalibrationConfig calibration;
    OperatorConfig operatorPage;

    bool hasWall() const { return !tiles.empty(); }
    /// The regions of this wall's tiles.
    RegionGrid regionGrid() const;
    const TileConfig* tile(int id) const;
    std::string publishEndpoint(const std::string& host = {}) const;
    std::string controlEndpoint(const std::string& host = {}) const;
};

/// Reads the "canvas" size and the "wall" section of a config file (which also holds the
/// master's own sections); every problem is reported at once in one InputError naming the
/// file. A config without a wall section yields no tiles.
WallConfig loadWallConfig(const std::filesystem::path& file);
/// The canvas size and wall section of a config already read: problems are added to
/// `problems` (the master's one config loader validates every section into one list).
/// `canvasReported`: the caller checks the canvas section itself (its problems once).
WallConfig parseWallConfig(const nlohmann::json& doc, const std::filesystem::path& file,
                           std::vector<std::string>& problems, bool canvasReported = false);

} // namespace npr
