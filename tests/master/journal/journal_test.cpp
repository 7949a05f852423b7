// The journal: replaying a checkpoint and the inputs after it rebuilds the canvas exactly.
#include "core/error.h"
#include "core/hash.h"
#include "journal/journal.h"
#include "session/session_runner.h"

#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

namespace npr {
namespace {

const std::filesystem::path kData = std::filesystem::path(NPR_SOURCE_DIR) / "tests/data";

std::filesystem::path freshDir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("npr-journal-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    return dir;
}

/// Plays `frames` frames of the wall session with a journal, returns the canvas's hash.
uint64_t playJournaled(const std::filesystem::path& dir, double checkpointSeconds,
                       uint64_t frames) {
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    Journal journal(dir, checkpointSeconds, canvas, {{0, &runner.contacts()}},
                    R"({"strokes": []})");
    runner.setRecorder(&journal, 0);
    for (uint64_t f = 0; f < frames; ++f) {
        runner.applyFrame(f);
        canvas.step();
        journal.stepped(canvas);
    }
    return canvas.stateHash();
}

TEST(Journal, ReplayFromTheFirstCheckpointGivesTheSameCanvas) {
    const auto dir = freshDir("first");
    const uint64_t expected = playJournaled(dir, 1e6, 124);
    const Resumed r = resumeJournal(dir);
    EXPECT_EQ(r.checkpointFrame, 0u);
    EXPECT_EQ(r.replayedFrames, 124u);
    EXPECT_EQ(r.canvas->frame(), 124u);
    EXPECT_EQ(r.canvas->stateHash(), expected);
    EXPECT_EQ(r.scene, R"({"strokes": []})");
    std::filesystem::remove_all(dir);
}

// The status page's "checkpoint now" may come twice in one frame (a paused canvas): the
// second checkpoint's inputs file is the first one's, and what came between is kept.
TEST(Journal, TwoCheckpointsInOneFrameKeepTheInputsBetweenAndAfter) {
    const auto dir = freshDir("twice");
    const Session session = loadSession(kData / "wall_session.json");
    Canvas canvas(session.canvas);
    SessionRunner runner(session, canvas);
    uint64_t expected = 0;
    {
        Journal journal(dir, 1e6, canvas, {{0, &runner.contacts()}}, "{}");
        runner.setRecorder(&journal, 0);
        LayerDefaults defaults;
        for (uint64_t f = 0; f < 90; ++f) {
            runner.applyFrame(f);
            canvas.step();
            journal.stepped(canvas);
            if (f == 60) {
                journal.checkpoint(canvas);
                defaults.size = 12;
                canvas.addLayer("between", defaults);
                journal.layerAdded("between", defaults);
                journal.checkpoint(canvas); // the same frame: events-61 is opened again
                defaults.size = 40;
                canvas.addLayer("after", defaults);
                journal.layerAdded("after", defaults);
            }
        }
        expected = canvas.stateHash();
    }
    const Resumed r = resumeJournal(dir);
    EXPECT_EQ(r.checkpointFrame, 61u);
    EXPECT_EQ(r.canvas->frame(), 90u);
    EXPECT_NE(r.canvas->findLayer("between"), nullptr);
    EXPECT_NE(r.canvas->findLayer("after"), nullptr) << "the input after the second checkpoint";
    EXPECT_EQ(r.canvas->stateHash(), expected);
    std::filesystem::remove_all(dir);
}

TEST(Journal, GesturesOnAPaletteReplayToTheSameCanvasAndPalette) {
    for (const double every : {1e6, 0.0}) { // from the first checkpoint; from one after every step
        const auto dir = freshDir("palette");
        const Session session = loadSession(kData / "wall_session.json");
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        ui::InterfaceState state;
        state.palettes.push_back(ui::Palette{});
        state.palettes[0].centre = {470, 330};
        state.palettes[0].scale = 0.4f;
        ui::Interface ui(canvas, state);
        runner.setInterface(&ui);
        ContactTools hand(canvas); // a second source: someone at the palette
        Journal journal(dir, every, canvas, {{0, &runner.contacts()}, {1, &hand}}, "{}", &ui);
        runner.setRecorder(&journal, 0);
        const ui::Palette& p = ui.palettes()[0];
        // Frame by frame: paint dragged into the mixing area, a slider, the rim, a menu choice.
        std::vector<std::pair<const char*, glm::vec2>> script = {
            {"down", p.toCanvas(ui::Palette::wellCentre(1))},
            {"move", p.toCanvas({-120, -40})},
            {"up", {}},
            {"down", p.toCanvas({ui::layout::kSliderX0, ui::Palette::sliderY(0)})},
            {"move", p.toCanvas({0, ui::Palette::sliderY(0)})},
            {"up", {}},
            {"down", p.toCanvas({0, -ui::layout::kHalf.y + 6})},
            {"move", p.toCanvas({0, -ui::layout::kHalf.y + 6}) + glm::vec2(-40, 10)},
            {"up", {}},
            {"down", {100, 100}},
            {"move", {160, 120}},
            {"up", {}},
        };
        uint32_t id = 1;
        glm::vec2 last{};
        for (uint64_t f = 0; f < 90; ++f) {
            runner.applyFrame(f);
            if (f >= 20 && f - 20 < script.size()) {
                const auto& [op, at] = script[f - 20];
                const std::string o = op;
                if (o == "down")
                    ui.down(hand, 1, id, at), journal.contactDown(1, id, at, 0), last = at;
                if (o == "move")
                    ui.move(hand, 1, id, at), journal.contactMove(1, id, at), last = at;
                if (o == "up")
                    ui.up(hand, 1, id), journal.contactUp(1, id), ++id;
            }
            canvas.step();
            journal.stepped(canvas);
        }
        ASSERT_EQ(ui.palettes()[0].blobs.size(), 1u);
        ASSERT_NE(ui.palettes()[0].centre, glm::vec2(470, 330)) << "the rim drag moved it";
        const Resumed r = resumeJournal(dir);
        EXPECT_EQ(r.canvas->stateHash(), canvas.stateHash())
            << "checkpoints every " << every << " s";
        EXPECT_EQ(r.interface, ui.state());
        EXPECT_EQ(r.canvas->parameters(), canvas.parameters());
        std::filesystem::remove_all(dir);
    }
}

TEST(Journal, ACheckpointMidStrokeKeepsTheContactsDown) {
    const auto dir = freshDir("every");
    // A checkpoint after every step: the newest is mid-way through strokes that are down.
    const uint64_t expected = playJournaled(dir, 0.0, 75);
    const Resumed r = resumeJournal(dir);
    EXPECT_EQ(r.checkpointFrame, 75u);
    EXPECT_EQ(r.canvas->stateHash(), expected);
    size_t down = 0;
    for (const auto& [source, contacts] : r.contacts)
        down += contacts.size();
    EXPECT_GT(down, 0u); // frame 75 is inside the colour stroke (frames 80..110) or the motion one
    // The first checkpoint (the history, for a time-lapse) and the two newest are kept.
    size_t kept = 0, inputs = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        kept += e.path().filename().string().rfind("checkpoint-", 0) == 0;
        inputs += e.path().filename().string().rfind("events-", 0) == 0;
    }
    EXPECT_EQ(kept, 3u);
    EXPECT_EQ(inputs, 76u) << "every frame's inputs since the start";
    // A newest checkpoint that was damaged (a power cut, a disk error): the one before it and
    // both input files give the same canvas.
    std::filesystem::remove(dir / "checkpoint-75/document/document.json");
    const Resumed older = resumeJournal(dir);
    EXPECT_EQ(older.checkpointFrame, 74u);
    EXPECT_EQ(older.canvas->frame(), 75u);
    EXPECT_EQ(older.canvas->stateHash(), expected);
    std::filesystem::remove_all(dir);
}

// A checkpoint in the middle of a line being drawn: the resume gives the same canvas, with the
// contact still drawing that line.
TEST(Journal, LineDrawnAcrossACheckpointResumesTheSameLine) {
    const auto dir = freshDir("line");
    const Session session = loadSession(kData / "wall_palette_session.json");
    uint64_t expected = 0, lines = 0;
    {
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        for (uint64_t f = 0; f < 111; ++f) {
            runner.applyFrame(f);
            canvas.step();
        }
        expected = canvas.stateHash();
        for (const auto& l : canvas.layers())
            lines += l->lines.size();
    }
    ASSERT_GT(lines, 0u) << "the session draws lines";
    {
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        Journal journal(dir, 1e6, canvas, {{0, &runner.contacts()}}, "{}");
        runner.setRecorder(&journal, 0);
        for (uint64_t f = 0; f < 111; ++f) { // the line's contact is down from 106 to 116
            runner.applyFrame(f);
            canvas.step();
            journal.stepped(canvas);
            if (f == 108)
                journal.checkpoint(canvas);
        }
    }
    Resumed r = resumeJournal(dir);
    ASSERT_EQ(r.canvas->frame(), 111u);
    EXPECT_EQ(r.checkpointFrame, 109u) << "the checkpoint after frame 108";
    EXPECT_EQ(r.canvas->stateHash(), expected);
    size_t down = 0;
    for (const auto& [source, contacts] : r.contacts)
        for (const auto& [id, c] : contacts)
            down += c.line != 0;
    EXPECT_GT(down, 0u) << "the checkpoint keeps the line a contact is drawing";
    std::filesystem::remove_all(dir);
}

/// A picture added while the run goes on (as a drop on a window or a file in textureDir does).
Texture dropped() {
    Image im;
    im.width = im.height = 32;
    im.channels = 1;
    for (int i = 0; i < 32 * 32; ++i)
        im.pixels.push_back(float((i * 7) % 32) / 31.0f);
    return makeTexture(im, TextureKind::Stroke, "dropped");
}

// The session adds a picture at its first frame and captures a texture at frame 40; a third
// joins by hand at frame 60, and strokes are made in it: the checkpoint at the start has none.
TEST(Journal, TexturesAddedBetweenCheckpointsReplayFromTheJournalsOwnCopy) {
    const auto dir = freshDir("textures");
    const Session session = loadSession(kData / "wall_texture_session.json");
    uint64_t expected = 0;
    std::vector<uint64_t> hashes;
    {
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        Journal journal(dir, 1e6, canvas, {{0, &runner.contacts()}}, "{}");
        runner.setRecorder(&journal, 0);
        for (uint64_t f = 0; f < 130; ++f) {
            runner.applyFrame(f);
            if (f == 60)
                canvas.textures().add(dropped());
            canvas.step();
            journal.stepped(canvas);
        }
        expected = canvas.stateHash();
        for (const Texture& t : canvas.textures().list(TextureKind::Stroke))
            hashes.push_back(t.hash);
    }
    ASSERT_EQ(hashes.size(), size_t(TextureLibrary::builtinCount(TextureKind::Stroke)) + 3);
    size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir / "textures"))
        files += e.path().extension() == ".tex";
    EXPECT_EQ(files, 3u) << "the journal keeps its own copy of each";
    Resumed r = resumeJournal(dir);
    EXPECT_EQ(r.checkpointFrame, 0u);
    EXPECT_EQ(r.canvas->frame(), 130u);
    std::vector<uint64_t> resumed;
    for (const Texture& t : r.canvas->textures().list(TextureKind::Stroke))
        resumed.push_back(t.hash);
    EXPECT_EQ(resumed, hashes) << "the same textures at the same indices";
    EXPECT_EQ(r.canvas->stateHash(), expected);

    // Without the journal's copy of the dropped one the resume names the missing file.
    std::filesystem::remove(dir / "textures" / (hexDigest(hashes.back()) + ".tex"));
    try {
        resumeJournal(dir);
        ADD_FAILURE() << "resumed without the texture";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(hexDigest(hashes.back())), std::string::npos)
            << e.what();
    }
    std::filesystem::remove_all(dir);
}

TEST(Journal, APictureLoadedIntoOrientationAndSizeReplays) {
    const auto dir = freshDir("guides");
    const auto picture = std::filesystem::path(NPR_SOURCE_DIR) / "assets/images/chelsea.png";
    uint64_t expected = 0, colourOnly = 0;
    {
        CanvasConfig c;
        c.width = 400, c.height = 300, c.bufferScale = 0.5f;
        Canvas canvas(c);
        canvas.addLayer("a");
        Journal journal(dir, 1e6, canvas, {}, "{}");
        SourceImageOptions o;
        o.into = ImageTarget::Orientation, o.strength = 0.7f, o.tensorScale = 5;
        loadSourceImage(picture, canvas.activeStack(), o);
        journal.imageLoaded(picture, o);
        o.into = ImageTarget::Size, o.sizeRange = {6, 30};
        loadSourceImage(picture, canvas.activeStack(), o);
        journal.imageLoaded(picture, o);
        canvas.step();
        journal.stepped(canvas);
        expected = canvas.stateHash();
        Canvas plain(c);
        plain.addLayer("a");
        plain.step();
        colourOnly = plain.stateHash();
    }
    ASSERT_NE(expected, colourOnly) << "the buffers changed";
    EXPECT_EQ(resumeJournal(dir).canvas->stateHash(), expected);
    std::filesystem::remove_all(dir);
}

TEST(Journal, PrimitivesSetDirectlyKeepTheirPropertiesThroughACheckpoint) {
    const auto dir = freshDir("direct");
    const Session session = loadSession(kData / "direct_session.json");
    uint64_t expected = 0, indirect = 0;
    size_t flagged = 0;
    {
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        Journal journal(dir, 1e6, canvas, {{0, &runner.contacts()}}, "{}");
        runner.setRecorder(&journal, 0);
        for (uint64_t f = 0; f < 40; ++f) {
            runner.applyFrame(f);
            canvas.step();
            journal.stepped(canvas);
            if (f == 18) // after the direct dabs, before the motion and the shape dab
                journal.checkpoint(canvas);
        }
        expected = canvas.stateHash();
        canvas.activeLayer().primitives.forEach(
            [&](const Primitive& p) { flagged += (p.flags & kPrimitiveDirectSize) != 0; });
    }
    {
        // The same session painted through the buffers: not the same canvas.
        Session plain = session;
        for (auto& e : plain.events)
            if (e.op == SessionOp::Tool && e.settings.contains("direct"))
                e.settings["direct"] = false;
        Canvas canvas(plain.canvas);
        SessionRunner runner(plain, canvas);
        for (uint64_t f = 0; f < 40; ++f)
            runner.applyFrame(f), canvas.step();
        indirect = canvas.stateHash();
    }
    ASSERT_GT(flagged, 3u) << "strokes under the direct dabs";
    ASSERT_NE(expected, indirect);
    Resumed r = resumeJournal(dir);
    EXPECT_GT(r.checkpointFrame, 14u) << "from the checkpoint after the direct dabs";
    EXPECT_EQ(r.canvas->stateHash(), expected);
    size_t resumedFlagged = 0;
    r.canvas->activeLayer().primitives.forEach(
        [&](const Primitive& p) { resumedFlagged += (p.flags & kPrimitiveDirectSize) != 0; });
    EXPECT_EQ(resumedFlagged, flagged);
    std::filesystem::remove_all(dir);
}

TEST(Journal, ATornLastLineIsDroppedAndDamageIsNamed) {
    const auto dir = freshDir("torn");
    const uint64_t expected = playJournaled(dir, 1e6, 50);
    const auto events = dir / "events-0.jsonl";
    {
        std::ofstream out(events, std::ios::app);
        out << R"({"f": 50, "e": "move", "s": 0, "c": 1, "p": [1)"; // what a crash mid-write leaves
    }
    Resumed r = resumeJournal(dir);
    EXPECT_EQ(r.canvas->stateHash(), expected);
    EXPECT_EQ(r.canvas->frame(), 50u);
    // A damaged line in the middle is an error that names the file and the line.
    std::vector<std::string> lines;
    {
        std::ifstream in(events);
        for (std::string l; std::getline(in, l);)
            lines.push_back(l);
    }
    lines[3] = "{not json";
    {
        std::ofstream out(events, std::ios::trunc);
        for (const auto& l : lines)
            out << l << "\n";
    }
    try {
        resumeJournal(dir);
        ADD_FAILURE() << "a damaged journal was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("events-0.jsonl"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
    }
    EXPECT_THROW(resumeJournal(freshDir("missing")), InputError);
    std::filesystem::remove_all(dir);
}

TEST(Journal, AnIntegerThatIsAFractionOrOutOfRangeIsNamedNotConverted) {
    // A contact id of 1.5e36 or 2.5, or a negative one, converted to an unsigned would be
    // undefined behaviour (the journal's fuzz target found the first): each is an error that
    // names the file, the line and the field.
    const auto dir = freshDir("integers");
    playJournaled(dir, 1e6, 50);
    const auto events = dir / "events-0.jsonl";
    std::vector<std::string> lines;
    {
        std::ifstream in(events);
        for (std::string l; std::getline(in, l);)
            lines.push_back(l);
    }
    size_t at = 0;
    while (at < lines.size() && lines[at].find(R"("e":"move")") == std::string::npos)
        ++at;
    ASSERT_LT(at, lines.size()) << "the session journaled no move";
    const std::string original = lines[at];
    const size_t c = original.find(R"("c":)");
    ASSERT_NE(c, std::string::npos) << original;
    const size_t end = original.find_first_of(",}", c);
    for (const std::string bad : {"1.5e36", "2.5", "-3", "4294967296"}) {
        lines[at] = original.substr(0, c) + R"("c":)" + bad + original.substr(end);
        {
            std::ofstream out(events, std::ios::trunc);
            for (const auto& l : lines)
                out << l << "\n";
        }
        try {
            resumeJournal(dir);
            ADD_FAILURE() << "a contact id of " << bad << " was accepted";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("events-0.jsonl"), std::string::npos) << what;
            EXPECT_NE(what.find("line " + std::to_string(at + 1)), std::string::npos) << what;
            EXPECT_NE(what.find(R"("c" is not an integer)"), std::string::npos) << what;
        }
    }
    // The same in a checkpoint's contacts: a contact's line of 2.5 is named with its file.
    std::filesystem::remove_all(dir);
    playJournaled(dir, 1e6, 50);
    std::ofstream(dir / "checkpoint-0" / "contacts.json", std::ios::trunc)
        << R"({"0": [{"c": 1, "u": 0, "last": [1, 2], "carry": 0, "line": 2.5}]})";
    try {
        resumeJournal(dir);
        ADD_FAILURE() << "a contact's line of 2.5 was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("contacts.json"), std::string::npos) << what;
        EXPECT_NE(what.find(R"("line" is not an integer)"), std::string::npos) << what;
    }
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace npr
