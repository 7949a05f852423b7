// A time-lapse of a session from its journal: the inputs replayed from the first checkpoint,
// the canvas drawn every N frames into a numbered image sequence.
#pragma once

#include <cstdint>
#include <filesystem>

namespace npr {

struct TimelapseOptions {
    std::filesystem::path journal; ///< a wall.journal.dir (kept with its history)
    std::filesystem::path out;     ///< folder for frame-NNNNNN.png (created)
    uint64_t every = 30;           ///< canvas frames between pictures
    int width = 1400, height = 1050;
};

/// Returns the exit code (0, or 1 with the problem logged naming the file). Progress is logged
/// every tenth of the journal.
int runTimelapse(const TimelapseOptions& options);

} // namespace npr
