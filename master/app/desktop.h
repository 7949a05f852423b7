// Desktop mode: one window showing the whole canvas, the mouse as a contact, keys for tools.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace npr {

struct MasterConfig;

struct DesktopOptions {
    std::filesystem::path config; ///< configs/desktop.json
    uint64_t frames = 0;          ///< quit after this many frames (0: when the window closes)
    std::filesystem::path save;   ///< save the document here on exit (as well as the S key)
    std::filesystem::path render; ///< write the last frame here on exit
    std::filesystem::path dump;   ///< write every presented frame here as frame-NNNNNN.png
};

/// Runs desktop mode; returns the exit code. Without a display it runs headless on EGL (for
/// --frames, default 1) so the same command works in CI.
int runDesktop(const MasterConfig& config, const DesktopOptions& options);

/// The keys, for --help and the docs.
extern const char* const kDesktopKeys;

} // namespace npr
