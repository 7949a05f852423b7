// SwapSync: how a node's present lines up with the other tiles' (Tide's SwapSynchronizer).
// Every kind keeps the master's two-phase commit, READY N then SWAP N, so all tiles agree on
// which frame they show. The software kind presents when SWAP arrives (the network barrier
// aligns the swaps to a few hundred microseconds); the hardware kind joins a GLX_NV_swap_group
// so the driver flips every member on the same retrace.
#pragma once

#include "wall/wall_config.h"

#include <cstdint>
#include <memory>
#include <string>

namespace npr {

class GlContext;
class GlfwWindow;
class MasterChannel;

class SwapSync {
  public:
    virtual ~SwapSync() = default;
    /// "software" or "hardware": what the node reports in its stats.
    virtual const char* name() const = 0;
    /// Frame `frame` is drawn and its GL work finished: tell the master (READY).
    virtual void ready(uint64_t frame) = 0;
    /// The master's SWAP for that frame arrived: show it.
    virtual void swap() = 0;
};

/// The network barrier alone: READY to the master, present at SWAP.
class SoftwareSwapSync final : public SwapSync {
  public:
    SoftwareSwapSync(GlContext& context, MasterChannel& channel)
        : context_(context), channel_(channel) {}
    const char* name() const override { return "software"; }
    void ready(uint64_t frame) override;
    void swap() override;

  private:
    GlContext& context_;
    MasterChannel& channel_;
};

/// A hardware swap group (render/swap_group.h) under the same READY/SWAP agreement. Mesa has
/// no swap groups, so this is the part of the node that only runs on NVIDIA's driver.
class HardwareSwapSync final : public SwapSync {
  public:
    /// Joins swap group 1 (and barrier 1 when the driver offers barriers, for several machines).
    HardwareSwapSync(GlfwWindow& window, MasterChannel& channel, unsigned maxBarriers);
    const char* name() const override { return "hardware"; }
    void ready(uint64_t frame) override;
    void swap() override;

  private:
    GlfwWindow& window_;
    MasterChannel& channel_;
};

/// The swap sync `mode` asks for: "hardware" where the window's driver has no swap group (or
/// the node is headless) is an InputError naming the config; "auto" takes the group when the
/// driver offers one and otherwise falls back to software, saying why in the log.
std::unique_ptr<SwapSync> makeSwapSync(const WallConfig& wall, int tileId, GlContext& context,
                                       GlfwWindow* window, MasterChannel& channel);

} // namespace npr
