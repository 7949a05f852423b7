// How a step's dirty tiles are shared among its threads.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace npr {

/// Splits a step's dirty tiles into one contiguous run per thread by records, each thread's
/// share following how fast it went in the steps before: a core slowed by another process (or
/// an efficiency core) gets fewer records, and the threads end together. Which thread
/// revisits a tile changes no result, since the runs are gathered in tile order; contiguous
/// runs keep each thread streaming through its own part of the buffers.
class ThreadSplit {
  public:
    explicit ThreadSplit(int threads);

    int threads() const { return int(share_.size()); }
    /// Each thread's share of the records (they sum to 1).
    std::span<const double> shares() const { return share_; }

    /// The runs of a list of tiles whose records up to and including entry k are upTo[k]:
    /// thread i takes entries [bounds[i], bounds[i + 1]); bounds has threads() + 1 entries.
    void bounds(std::span<const size_t> upTo, std::span<int> bounds) const;

    /// After a step: thread i revisited records[i] records in seconds[i]. Steps too small to
    /// time (a thread with fewer than kMinimumRecords) leave the shares as they were.
    void measured(std::span<const size_t> records, std::span<const double> seconds);

    static constexpr size_t kMinimumRecords = 4096;

  private:
    std::vector<double> share_;
};

} // namespace npr
