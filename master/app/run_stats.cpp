// RunStats: percentiles and per-layer counts.
#include "app/run_stats.h"

#include "core/hash.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>

namespace npr {

void RunStats::addFrame(double stepMs, const ChangeSet& c) {
    stepMs_.push_back(stepMs);
    dirtyTiles_.push_back(c.dirtyTiles);
    visited_ += c.visited;
    created_ += c.created.size();
    updated_ += c.updated.size();
    removed_ += c.removed.size();
    linesCreated_ += c.createdLines.size();
    linesUpdated_ += c.updatedLines.size();
    linesRemoved_ += c.removedLines.size();
}

nlohmann::json RunStats::toJson(const Canvas& canvas) const {
    auto percentile = [](std::vector<double> v, double q) {
        if (v.empty())
            return 0.0;
        std::sort(v.begin(), v.end());
        return v[size_t(std::min(double(v.size() - 1), q * double(v.size() - 1) + 0.5))];
    };
    const double total = std::accumulate(stepMs_.begin(), stepMs_.end(), 0.0);
    const uint64_t tiles = std::accumulate(dirtyTiles_.begin(), dirtyTiles_.end(), uint64_t(0));
    nlohmann::json layers = nlohmann::json::array();
    size_t primitives = 0;
    for (const auto& layer : canvas.layers()) {
        size_t kinds[kPrimitiveKindCount] = {};
        for (const Primitive& p : layer->primitives.liveRecords())
            if (p.flags & kPrimitiveAlive)
                ++kinds[int(p.kind)];
        nlohmann::json byKind = nlohmann::json::object();
        for (int k = 0; k < kPrimitiveKindCount; ++k)
            if (kinds[k])
                byKind[toString(PrimitiveKind(k))] = kinds[k];
        // A line is one primitive of kind "line", however many control points it has.
        const size_t lines = layer->lines.size();
        if (lines)
            byKind["line"] = lines;
        layers.push_back({{"id", layer->id},
                          {"name", layer->name},
                          {"visible", layer->visible},
                          {"primitives", layer->primitives.liveCount() + lines},
                          {"byKind", byKind}});
        primitives += layer->primitives.liveCount() + lines;
    }
    const size_t n = stepMs_.size();
    return {
        {"frames", n},
        {"canvas",
         {{"width", canvas.config().width},
          {"height", canvas.config().height},
          {"bufferScale", canvas.config().bufferScale},
          {"tiles", canvas.geometry().tileCount()}}},
        {"stepMs",
         {{"mean", n ? total / double(n) : 0.0},
          {"p50", percentile(stepMs_, 0.5)},
          {"p99", percentile(stepMs_, 0.99)},
          {"max", percentile(stepMs_, 1.0)},
          {"total", total}}},
        {"dirtyTiles",
         {{"mean", n ? double(tiles) / double(n) : 0.0},
          {"max",
           dirtyTiles_.empty() ? 0u : *std::max_element(dirtyTiles_.begin(), dirtyTiles_.end())},
          {"total", tiles}}},
        {"visited", visited_},
        {"changes",
         {{"created", created_},
          {"updated", updated_},
          {"removed", removed_},
          {"lines",
           {{"created", linesCreated_}, {"updated", linesUpdated_}, {"removed", linesRemoved_}}}}},
        {"primitives", {{"total", primitives}, {"perLayer", layers}}},
        {"stateHash", hexDigest(canvas.stateHash())},
    };
}

} // namespace npr
