// The software barrier, the hardware swap group, and the choice between them.
#include "swap_sync.h"

#include "core/error.h"
#include "master_channel.h"
#include "render/glfw_window.h"
#include "render/swap_group.h"

#include <spdlog/spdlog.h>

namespace npr {

void SoftwareSwapSync::ready(uint64_t frame) {
    channel_.ready(frame);
}
void SoftwareSwapSync::swap() {
    context_.present();
}

HardwareSwapSync::HardwareSwapSync(GlfwWindow& window, MasterChannel& channel, unsigned maxBarriers)
    : window_(window), channel_(channel) {
    joinSwapGroup(window_, 1, maxBarriers > 0 ? 1 : 0);
}

void HardwareSwapSync::ready(uint64_t frame) {
    channel_.ready(frame);
}
// The driver holds this swap until every member of the group has swapped too.
void HardwareSwapSync::swap() {
    window_.present();
}

std::unique_ptr<SwapSync> makeSwapSync(const WallConfig& wall, int tileId, GlContext& context,
                                       GlfwWindow* window, MasterChannel& channel) {
    const SwapSyncMode mode = wall.swapSync;
    if (mode == SwapSyncMode::Software)
        return std::make_unique<SoftwareSwapSync>(context, channel);
    const SwapGroupSupport support =
        window
            ? querySwapGroup(*window)
            : SwapGroupSupport{
                  false, "the node renders headless (EGL): swap groups belong to a window system",
                  0, 0};
    if (support.available) {
        spdlog::info("tile {}: swap sync: hardware (GLX_NV_swap_group, {} group(s), {} barrier(s))",
                     tileId, support.maxGroups, support.maxBarriers);
        return std::make_unique<HardwareSwapSync>(*window, channel, support.maxBarriers);
    }
    if (mode == SwapSyncMode::Hardware)
        throw InputError(wall.file, "wall.swapSync is \"hardware\" but tile " +
                                        std::to_string(tileId) + " has no hardware swap group: " +
                                        support.why + " (use \"auto\" or \"software\")");
    spdlog::info(
        "tile {}: swap sync: software (READY/SWAP over the network); no hardware swap group: {}",
        tileId, support.why);
    return std::make_unique<SoftwareSwapSync>(context, channel);
}

} // namespace npr
