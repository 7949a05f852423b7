// Hardware swap groups (GLX_NV_swap_group, as NVIDIA's Quadro Sync drives them): the driver
// holds every member window's buffer swap until all are ready, and a swap barrier extends the
// group across machines wired by sync cards, so projectors flip on the same retrace.
// Mesa offers no swap groups, so on this project's machines only the query and its refusal
// run; joinSwapGroup is the few calls only NVIDIA's driver can exercise, kept that small.
#pragma once

#include <string>

namespace npr {

class GlfwWindow;

struct SwapGroupSupport {
    bool available = false;
    std::string why;        ///< when not available: what is missing, in words
    unsigned maxGroups = 0; ///< from glXQueryMaxSwapGroupsNV
    unsigned maxBarriers = 0;
};

/// Whether the window's GLX screen offers GLX_NV_swap_group with at least one group.
/// A window not on X11 (Wayland) has no GLX and says so.
SwapGroupSupport querySwapGroup(GlfwWindow& window);

/// Joins the window's drawable to swap group `group` and binds the group to `barrier`
/// (0: no barrier, one machine). Throws GlError when the driver refuses.
void joinSwapGroup(GlfwWindow& window, unsigned group, unsigned barrier);

} // namespace npr
