// The headless run: a session through the canvas for N frames, then a document and stats.
#pragma once

#include <cstdint>
#include <filesystem>

namespace npr {

struct HeadlessOptions {
    std::filesystem::path session;
    uint64_t frames = 0;                         ///< 0: the session's own length
    std::filesystem::path save;                  ///< document folder to write, or empty
    std::filesystem::path statsJson;             ///< stats file to write, or empty
    std::filesystem::path render;                ///< image of the end state to write, or empty
    int renderWidth = 1400, renderHeight = 1050; ///< any size: above 4096 it is drawn in tiles
    std::filesystem::path document; ///< instead of a session: render this saved document
    /// With render: the active layer's buffer of this name (canvas/buffer_view.h) instead of
    /// the canvas; empty: the canvas
    std::string showBuffer;
};

/// Runs and returns the process exit code: 0 on success, 1 when an input (session, image,
/// output path) is bad; the error is logged naming the file and the problem.
int runHeadless(const HeadlessOptions& options);

/// `--document DIR --render FILE --size WxH`: a saved canvas drawn again at any size (a print).
int runDocumentExport(const HeadlessOptions& options);

} // namespace npr
