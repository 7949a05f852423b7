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

    /// A step's use of the above, its state kept here: split the list, time each thread's run
    /// [begin, end), then learn from what each run held and took.
    void split(std::span<const size_t> upTo) { bounds(upTo, bounds_); }
    int begin(int thread) const { return bounds_[size_t(thread)]; }
    int end(int thread) const { return bounds_[size_t(thread) + 1]; }
    void took(int thread, double seconds) { seconds_[size_t(thread)] = seconds; }
    void learn(std::span<const size_t> upTo);

  private:
    std::vector<double> share_;
    std::vector<int> bounds_;     ///< the last split
    std::vector<size_t> records_; ///< records in each run of the last split
    std::vector<double> seconds_; ///< how long each run took
};

} // namespace npr
