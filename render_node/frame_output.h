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
    /// The present log has a line for every frame of the master's from the snapshot on, each
    /// with the hash of what the tile holds at that frame: the frames presented with the time,
    /// the others (they did not change the tile: its picture was already theirs; or a later
    /// one was drawn before their swap) with time 0. A snapshot (re)starts it.
    void started(uint64_t frame, uint64_t stateHash);
    /// Frame `frame` was drawn (its swap comes next).
    void drawn(uint64_t frame, uint64_t stateHash);
    /// The frame drawn was presented: its log line and its dump; `image` becomes the last
    /// frame.
    void presented(uint64_t frame, Image&& image);
    /// The master's last frame was `frame`: the log runs to it.
    void ended(uint64_t frame);
    bool dumping() const { return !options_.dump.empty(); }
    /// A set-up pattern as shown (the status page's): it becomes the last frame, named so.
    void shown(const std::string& pattern, Image&& image);
    /// A capture pattern as shown (with --dump only).
    void pattern(uint64_t sequence, const Image& image) const;
    /// On exit: the last presented frame and its .json, when --last-frame asks for them; false
    /// (logged) when it was asked for and none was presented or it could not be written.
    bool writeLast(const TileConfig& tile, uint64_t presentedCount) const;

  private:
    void line(uint64_t frame, uint64_t stateHash, uint64_t micros);
    /// Logs the frames after the last logged up to `until` (excluded) as unchanged.
    void unchangedUntil(uint64_t until);

    const NodeOptions& options_;
    std::ofstream presentLog_;
    bool logging_ = false, pending_ = false;
    uint64_t loggedFrame_ = 0, loggedHash_ = 0, pendingFrame_ = 0, pendingHash_ = 0;
    Image last_;
    uint64_t lastFrame_ = 0;
    std::string lastPattern_; ///< the last frame is this set-up pattern (empty: the canvas)
};

} // namespace npr
