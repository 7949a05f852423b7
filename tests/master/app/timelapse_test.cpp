// The time-lapse: a journaled session replayed from its first checkpoint gives a picture
// every N frames, and the last one is the canvas as the session left it, pixel for pixel.
#include "app/render_canvas.h"
#include "app/timelapse.h"
#include "journal/journal.h"
#include "session/session_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

namespace npr {
namespace {

TEST(Timelapse, PicturesEveryNFramesEndingOnTheFinalCanvas) {
    const auto dir =
        std::filesystem::path(NPR_TEST_OUT) / ("timelapse-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    const Session session =
        loadSession(std::filesystem::path(NPR_SOURCE_DIR) / "tests/data/wall_session.json");
    Canvas canvas(session.canvas);
    canvas.enableUndo();
    SessionRunner runner(session, canvas);
    const uint64_t frames = 125;
    {
        // Checkpoints every step: the time-lapse still starts from the first one.
        Journal journal(dir / "journal", 0.0, canvas, {{0, &runner.contacts()}},
                        R"({"strokes": []})");
        runner.setRecorder(&journal, 0);
        for (uint64_t f = 0; f < frames; ++f) {
            runner.applyFrame(f);
            canvas.step();
            journal.stepped(canvas);
        }
    }
    const JournalSpan span = journalSpan(dir / "journal");
    EXPECT_EQ(span.firstFrame, 0u);
    EXPECT_EQ(span.lastFrame, frames);
    TimelapseOptions o;
    o.journal = dir / "journal";
    o.out = dir / "frames";
    o.every = 20;
    o.width = 320, o.height = 240;
    ASSERT_EQ(runTimelapse(o), 0);
    size_t pictures = 0;
    for (const auto& e : std::filesystem::directory_iterator(o.out))
        pictures += e.path().extension() == ".png";
    EXPECT_EQ(pictures, 7u) << "frames 20, 40, ... 120 and the last, 125";
    const Image last = readImage(o.out / "frame-000006.png");
    const Image expected = renderCanvasHeadless(canvas, o.width, o.height);
    const ImageDifference d = compareImages(last, expected, 0.0f);
    EXPECT_FALSE(d.sizeMismatch);
    EXPECT_LT(d.maxError, 0.5 / 255.0)
        << "the last picture is the final canvas, every 8-bit value alike";
    const Image early = readImage(o.out / "frame-000000.png");
    EXPECT_GT(compareImages(early, expected, 0.02f).pixelsOver, 1000u)
        << "and the first one is an earlier state";
    // Not a journal: named.
    o.journal = dir / "frames";
    EXPECT_EQ(runTimelapse(o), 1);
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace npr
