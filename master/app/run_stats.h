// RunStats: what a headless run measured, written as the --stats-json file.
#pragma once

#include "canvas/canvas.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <vector>

namespace npr {

class RunStats {
  public:
    void addFrame(double stepMs, const ChangeSet& changes);
    /// {"frames", "stepMs": {mean, p50, p99, max, total}, "dirtyTiles": {mean, max, total},
    ///  "visited", "changes": {created, updated, removed}, "primitives": {total, perLayer: [...]},
    ///  "stateHash"}
    nlohmann::json toJson(const Canvas& canvas) const;

  private:
    std::vector<double> stepMs_;
    std::vector<uint32_t> dirtyTiles_;
    uint64_t visited_ = 0, created_ = 0, updated_ = 0, removed_ = 0;
    uint64_t linesCreated_ = 0, linesUpdated_ = 0, linesRemoved_ = 0;
};

} // namespace npr
