// The step's threads: their runs follow how fast each went, and no split changes a result.
#include "canvas/canvas.h"
#include "canvas/thread_split.h"
#include "core/hash.h"
#include "test_util.h"
#include "tools/dab.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <numeric>
#include <random>
#include <vector>

namespace npr {
namespace {

/// upTo for `records` records in each of `tiles` tiles.
std::vector<size_t> evenTiles(int tiles, size_t records) {
    std::vector<size_t> upTo(static_cast<size_t>(tiles));
    for (int k = 0; k < tiles; ++k)
        upTo[size_t(k)] = records * size_t(k + 1);
    return upTo;
}

TEST(ThreadSplit, StartsEvenAndCoversEveryTileOnce) {
    ThreadSplit split(3);
    for (double s : split.shares())
        EXPECT_DOUBLE_EQ(s, 1.0 / 3.0);
    std::vector<int> bounds(4);
    split.bounds(evenTiles(300, 10), bounds);
    EXPECT_EQ(bounds, (std::vector<int>{0, 100, 200, 300}));
    split.bounds({}, bounds); // nothing dirty: every run empty
    EXPECT_EQ(bounds, (std::vector<int>{0, 0, 0, 0}));
    const std::vector<size_t> one{5000}; // one tile: one thread takes it
    split.bounds(one, bounds);
    EXPECT_EQ(bounds.front(), 0);
    EXPECT_EQ(bounds.back(), 1);
    EXPECT_TRUE(std::is_sorted(bounds.begin(), bounds.end()));
}

TEST(ThreadSplit, ASlowerThreadGetsFewerRecordsUntilTheyEndTogether) {
    ThreadSplit split(2);
    // Thread 1 goes at half thread 0's speed: the fair shares are 2/3 and 1/3.
    for (int step = 0; step < 20; ++step) {
        std::vector<int> bounds(3);
        const auto upTo = evenTiles(1000, 100);
        split.bounds(upTo, bounds);
        const size_t first = size_t(bounds[1]) * 100, second = 100000 - first;
        const std::vector<size_t> records{first, second};
        const std::vector<double> seconds{double(first) * 1e-9, double(second) * 2e-9};
        split.measured(records, seconds);
    }
    EXPECT_NEAR(split.shares()[0], 2.0 / 3.0, 0.01);
    EXPECT_NEAR(split.shares()[0] + split.shares()[1], 1.0, 1e-12);
    std::vector<int> bounds(3);
    split.bounds(evenTiles(1000, 100), bounds);
    EXPECT_NEAR(bounds[1], 667, 10);
}

TEST(ThreadSplit, AStepSplitTimedAndLearnedFromGivesTheSlowerThreadLess) {
    ThreadSplit split(2);
    const auto upTo = evenTiles(1000, 100);
    split.split(upTo);
    EXPECT_EQ(split.begin(0), 0);
    EXPECT_EQ(split.end(0), 500);
    EXPECT_EQ(split.begin(1), 500);
    EXPECT_EQ(split.end(1), 1000);
    split.took(0, 1e-3);
    split.took(1, 3e-3); // the same records at a third of the speed: fair is 3/4 and 1/4
    split.learn(upTo);
    EXPECT_NEAR(split.shares()[0], 0.5 + 0.5 * (0.75 - 0.5), 1e-9);
    split.split(upTo);
    EXPECT_EQ(split.end(0), 625);
    EXPECT_EQ(split.begin(1), 625);
}

TEST(ThreadSplit, SmallStepsAreNotTimedAndNoThreadIsStarved) {
    ThreadSplit split(2);
    const std::vector<size_t> few{100, 100};
    split.measured(few, std::vector<double>{1e-6, 1.0}); // too few records to tell
    EXPECT_DOUBLE_EQ(split.shares()[0], 0.5);
    const std::vector<size_t> many{50000, 50000};
    for (int step = 0; step < 50; ++step) // thread 1 stalled for a whole second each time
        split.measured(many, std::vector<double>{1e-3, 1.0});
    EXPECT_GE(split.shares()[1], 0.25 / 2 - 1e-9);
    EXPECT_NEAR(split.shares()[0] + split.shares()[1], 1.0, 1e-12);
}

/// Hashes what a step reported: every update (mask and record), removal and creation.
uint64_t changesHash(const ChangeSet& c) {
    StateHasher h;
    h.value(c.frame);
    for (const PrimitiveUpdate& u : c.updated) {
        h.value(u.mask);
        h.value(u.state);
    }
    h.span(std::span<const uint32_t>(c.removed));
    h.span(std::span<const Primitive>(c.created));
    return h.digest();
}

/// Twenty thousand primitives (so the step runs in parallel) painted by colour, orientation,
/// motion and erase dabs and stepped with every buffer dirty between them, on `threads`
/// threads: the hash of every step's changes and of the canvas at the end.
std::vector<uint64_t> paintOn(int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads); // a canvas takes its thread count when it is made
    auto c = test::smallCanvas(1400, 1050, 0.5f, 9);
    omp_set_num_threads(before);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> ux(0.0f, 1400.0f), uy(0.0f, 1050.0f);
    for (int i = 0; i < 20000; ++i)
        c->createPrimitive(PrimitiveKind::Stroke, 0, ux(rng), uy(rng));
    std::vector<uint64_t> hashes{changesHash(c->step())};
    ToolSettings tools[4];
    tools[0].tool = ToolKind::Colour, tools[0].colour = {0.9f, 0.2f, 0.4f};
    tools[1].tool = ToolKind::Orientation, tools[1].orientationMode = OrientationMode::Circular;
    tools[2].tool = ToolKind::Motion, tools[2].motionMode = MotionMode::Repel;
    tools[3].tool = ToolKind::Eraser, tools[3].eraseProbability = 0.2f;
    for (int step = 0; step < 24; ++step) {
        ToolSettings& t = tools[step % 4];
        t.radius = 500;
        applyDab(c->activeStack(), t, {{200.0f + 40.0f * float(step), 500}, {1, 0}, {3, 1}},
                 c->stencils());
        if (step % 3 == 2)
            c->activeStack().markAllDirty();
        hashes.push_back(changesHash(c->step()));
    }
    hashes.push_back(c->stateHash());
    return hashes;
}

TEST(ThreadSplit, TheStepGivesTheSameChangesOnOneTwoAndThreeThreads) {
    // The runs differ with the thread count and, from step to step, with how fast each thread
    // went: the changes may not.
    const std::vector<uint64_t> one = paintOn(1);
    ASSERT_EQ(one.size(), 26u);
    EXPECT_NE(one[3], one[4]); // the steps changed something, differently
    for (int threads : {2, 3}) {
        SCOPED_TRACE(testing::Message() << threads << " threads");
        const std::vector<uint64_t> many = paintOn(threads);
        for (size_t i = 0; i < one.size(); ++i)
            ASSERT_EQ(many[i], one[i]) << (i + 1 == one.size() ? "the canvas" : "step ") << i;
    }
}

} // namespace
} // namespace npr
