// The config's input section: every problem at once, the file named; the maps to the canvas.
#include "core/error.h"
#include "input/input_config.h"
#include "input/input_hub.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

using namespace npr::input;
namespace fs = std::filesystem;

/// A file the tests write, removed when the program ends (also after a failed test).
fs::path scratchFile(const std::string& name) {
    static struct Written {
        std::vector<fs::path> files;
        ~Written() {
            std::error_code ec;
            for (const fs::path& f : files)
                fs::remove(f, ec);
        }
    } written;
    written.files.push_back(fs::temp_directory_path() /
                            ("npr-input-" + name + "-" + std::to_string(::getpid()) + ".json"));
    return written.files.back();
}

fs::path write(const std::string& name, const std::string& input) {
    const fs::path file = scratchFile(name);
    std::ofstream(file)
        << R"({"format": "npr-config", "version": 1, "canvas": {"width": 1000, "height": 500}, "input": )"
        << input << "}";
    return file;
}

TEST(InputConfig, EveryProblemAtOnceNamingTheFile) {
    const fs::path file = write("bad", R"({"windows": 3, "sources": [
        {"type": "usb"},
        {"type": "hid"},
        {"type": "hid-replay", "file": "nowhere.hid", "pace": "slow"},
        {"type": "tuio", "port": 70000, "user": 9},
        {"type": "tuio", "port": 3333, "map": "calibration"},
        {"type": "tuio", "port": 3333, "map": [0, 0, -1, 5]},
        7]})");
    try {
        loadInputConfig(file, {}, 1000, 500);
        FAIL() << "accepted";
    } catch (const npr::InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(file.string() + ": 12 problem(s)"), std::string::npos) << m;
        for (const char* p : {"input.windows must be true or false", "sources[0].type must be",
                              "sources[1].device must be VID:PID", "nowhere.hid does not exist",
                              "sources[2].pace must be", "sources[3].port must be a UDP port",
                              "sources[3].user must be a user slot 0..7",
                              "no wall.calibration.touch", "port 3333 is used by another",
                              "rectangle needs a positive width", "sources[6] must be an object"})
            EXPECT_NE(m.find(p), std::string::npos) << p << " in\n" << m;
    }
}

TEST(InputConfig, MapsToTheCanvasARectangleOrTheTouchCalibration) {
    const std::vector<double> calibration{1000, 0, 0, 0, -500,
                                          500,  0, 0, 1}; // a sensor mounted upside down
    const InputConfig c = loadInputConfig(write("good", R"({"sources": [
        {"type": "tuio", "port": 4000},
        {"type": "tuio", "port": 4001, "map": [100, 50, 200, 100], "user": 3},
        {"type": "tuio", "port": 4002, "map": "calibration"}]})"),
                                          calibration, 1000, 500);
    ASSERT_EQ(c.sources.size(), 3u);
    EXPECT_TRUE(c.windows);
    const glm::vec2 a = InputHub::map(c.sources[0].toCanvas, 0.5, 0.25);
    EXPECT_FLOAT_EQ(a.x, 500);
    EXPECT_FLOAT_EQ(a.y, 125);
    const glm::vec2 b = InputHub::map(c.sources[1].toCanvas, 1.0, 1.0);
    EXPECT_FLOAT_EQ(b.x, 300);
    EXPECT_FLOAT_EQ(b.y, 150);
    EXPECT_EQ(c.sources[1].user, 3);
    const glm::vec2 d = InputHub::map(c.sources[2].toCanvas, 0.0, 0.0);
    EXPECT_FLOAT_EQ(d.x, 0);
    EXPECT_FLOAT_EQ(d.y, 500);
    // A config without the section: windows only.
    const fs::path none = scratchFile("none");
    std::ofstream(none) << R"({"format": "npr-config", "version": 1})";
    EXPECT_TRUE(loadInputConfig(none, {}, 10, 10).sources.empty());
}

TEST(InputHub, AReplayedDigitizerArrivesInCanvasPixelsWithStamps) {
    InputConfig c;
    SourceConfig s;
    s.type = SourceType::HidReplay;
    s.file = fs::path(NPR_SOURCE_DIR) / "tests/data/fixtures/hid/ilitek_222a_001c.synthetic.hid";
    s.fast = true;
    s.user = 2;
    s.toCanvas = {1000, 0, 0, 0, 500, 0, 0, 0, 1};
    c.sources.push_back(s);
    // A source that cannot open: logged and retried, the others unaffected.
    SourceConfig missing;
    missing.type = SourceType::Hid;
    missing.device = "dead:beef";
    c.sources.push_back(missing);
    InputHub hub(c);
    std::vector<CanvasTouch> all, some;
    // Until the recording has played to its end (fast: at once).
    for (int i = 0; i < 250 && (i < 5 || hub.stats()[0].running); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    hub.drain(some);
    all.insert(all.end(), some.begin(), some.end());
    ASSERT_EQ(all.size(),
              29u); // every contact event of the recording (its down, move and up lines)
    EXPECT_EQ(all[0].state, ContactState::Down);
    EXPECT_NEAR(all[0].position.x, 250,
                0.5); // the fixture's first touch is at a quarter of the sensor
    EXPECT_NEAR(all[0].position.y, 125, 0.5);
    EXPECT_EQ(all[0].user, 2);
    EXPECT_EQ(all[0].key >> 24, 1u);
    EXPECT_GT(all[0].readMicros, 0u);
    for (size_t i = 1; i < all.size(); ++i)
        EXPECT_GE(all[i].readMicros, all[i - 1].readMicros);
    const auto stats = hub.stats();
    EXPECT_GE(stats[1].failures, 1u);
    EXPECT_FALSE(stats[1].running);
}

} // namespace
