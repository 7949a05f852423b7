// A step's dirty tiles split among its threads by how fast each went.
#include "canvas/thread_split.h"

#include <algorithm>
#include <cassert>

namespace npr {
namespace {

/// How far a step's measurement moves the shares: half way, so a lasting difference between
/// cores is followed within a few steps and one step's noise moves them only half as much.
constexpr double kFollow = 0.5;
/// No thread's share falls below this fraction of an even share, so a thread that was slow
/// once (descheduled for a moment) is still timed on enough work to be seen recovering.
constexpr double kLeast = 0.25;

} // namespace

ThreadSplit::ThreadSplit(int threads)
    : share_(size_t(std::max(1, threads)), 1.0 / double(std::max(1, threads))),
      bounds_(share_.size() + 1, 0), records_(share_.size(), 0), seconds_(share_.size(), 0.0) {}

void ThreadSplit::learn(std::span<const size_t> upTo) {
    const auto before = [&](int k) { return k > 0 ? upTo[size_t(k) - 1] : size_t(0); };
    for (size_t i = 0; i < records_.size(); ++i)
        records_[i] = before(bounds_[i + 1]) - before(bounds_[i]);
    measured(records_, seconds_);
}

void ThreadSplit::bounds(std::span<const size_t> upTo, std::span<int> out) const {
    assert(out.size() == share_.size() + 1);
    const size_t total = upTo.empty() ? 0 : upTo.back();
    out.front() = 0;
    double before = 0;
    for (size_t i = 1; i < share_.size(); ++i) {
        before += share_[i - 1];
        // The first entry whose records take the run past its share.
        const auto want = size_t(before * double(total));
        const auto at = std::upper_bound(upTo.begin(), upTo.end(), want);
        out[i] = std::max(out[i - 1], int(at - upTo.begin()));
    }
    out.back() = int(upTo.size());
}

void ThreadSplit::measured(std::span<const size_t> records, std::span<const double> seconds) {
    assert(records.size() == share_.size() && seconds.size() == share_.size());
    double sum = 0; // of the threads' rates, records a second
    for (size_t i = 0; i < share_.size(); ++i) {
        if (records[i] < kMinimumRecords || seconds[i] <= 0)
            return;
        sum += double(records[i]) / seconds[i];
    }
    // Both the shares and the fair ones sum to 1, and so does the blend; the shares raised to
    // the least are paid for by the others, in proportion.
    const double least = kLeast / double(share_.size());
    double raised = 0, above = 0;
    for (size_t i = 0; i < share_.size(); ++i) {
        const double fair = double(records[i]) / seconds[i] / sum;
        share_[i] += kFollow * (fair - share_[i]);
        if (share_[i] <= least)
            raised += least - share_[i], share_[i] = least;
        else
            above += share_[i];
    }
    for (double& s : share_)
        if (s > least)
            s -= raised * (s / above);
}

} // namespace npr
