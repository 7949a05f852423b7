// FrameOutput: what a node writes of the frames it presents, for tests and technicians: every
// frame as a picture (--dump), a line per frame with its state hash (--present-log), and the
// last frame with its number (--last-frame).
#pragma once

#include "image/image_io.h"
#include "node.h"
#include "wall/wall_config.h"

#include <cstdint>
#include <filesystem>
#include <fstream>

namespace npr {

/// A dumped picture: through OpenImageIO, or as PFM (which it does not write) for tools that
/// read pictures without it (the capture test's camera).
void writeDump(const std::filesystem::path& file, const Image& image);

class FrameOutput {
  public:
    /// Opens the present log and makes the dump folder; InputError when they cannot be written.
    explicit FrameOutput(const NodeOptions& options);

    /// Whether presented frames must be read back (a dump or a last frame is wanted).
    bool wantsPixels() const { return !options_.dump.empty() || !options_.lastFrame.empty(); }
    /// Frame `frame` was presented: its log line and its dump; `image` becomes the last frame.
    void presented(uint64_t frame, uint64_t stateHash, Image&& image);
    bool dumping() const { return !options_.dump.empty(); }
    /// A capture pattern as shown (with --dump only).
    void pattern(uint64_t sequence, const Image& image) const;
    /// On exit: the last presented frame and its .json, when --last-frame asks for them.
    void writeLast(const TileConfig& tile, uint64_t presentedCount) const;

  private:
    const NodeOptions& options_;
    std::ofstream presentLog_;
    Image last_;
    uint64_t lastFrame_ = 0;
};

} // namespace npr
