// Sessions: validation reports every problem; the runner drives the canvas; figure1 plays.
#include "color/ryb.h"
#include "core/error.h"
#include "session/session_runner.h"
#include "test_util.h"

#include <glm/glm.hpp>

#include <set>

namespace npr {
namespace {

TEST(Session, ReportsEveryProblemWithTheFileName) {
    const std::string text = R"({
      "format": "npr-session", "version": 1,
      "canvas": {"width": -5, "bufferScale": 0.3},
      "events": [
        {"op": "fly"},
        {"op": "path", "contact": 1},
        {"op": "tool", "settings": {"tool": "hammer"}},
        {"op": "loadImage", "path": "no-such-image.png"},
        {"op": "activateLayer"}
      ]})";
    try {
        parseSession(text, "broken.json");
        FAIL() << "parsed a broken session";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("broken.json: 7 problem(s)", 0), 0u) << what;
        for (const char* needle : {"canvas.width", "bufferScale", "events[0]", "events[1]",
                                   "events[2]", "no-such-image.png", "events[4]"})
            EXPECT_NE(what.find(needle), std::string::npos) << needle << " in " << what;
    }
}

// A typo is a problem, not a silent default: "into" on loadImage would otherwise load into
// the colour buffer without a word.
TEST(Session, UnknownKeysAreProblemsWithTheOthers) {
    const std::string text = R"({
      "format": "npr-session", "version": 1, "descripton": "typo",
      "canvas": {"width": 64, "height": 64, "sead": 3},
      "events": [
        {"op": "loadImage", "path": "no-such-image.png", "onto": "orientation"},
        {"op": "path", "contact": 1, "points": [[1, 1], [9, 9]], "frames": 2, "presure": 0.5},
        {"op": "tool", "settings": {"tool": "colour", "radious": 12}}
      ]})";
    try {
        parseSession(text, "typos.json");
        FAIL() << "parsed a session with unknown keys";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("typos.json: 6 problem(s)", 0), 0u) << what;
        for (const char* needle :
             {"descripton is not a setting", "canvas.sead is not a setting",
              "events[0].onto is not a setting (known: op, at, path, fit, blur, into, strength, "
              "tensorScale, sizeRange)",
              "no-such-image.png", "events[1].presure is not a setting",
              "events[2].settings.radious is not a setting"})
            EXPECT_NE(what.find(needle), std::string::npos) << needle << " in " << what;
    }
}

TEST(Session, LoadImageIntoABufferAndItsSettingsAreChecked) {
    const std::string dir = std::string(NPR_SOURCE_DIR) + "/assets/images/";
    const Session s = parseSession(R"({"format": "npr-session", "version": 1,
      "canvas": {"width": 64, "height": 64}, "events": [
        {"op": "loadImage", "path": ")" +
                                       dir + R"(chelsea.png", "into": "size", "strength": 0.5,
         "tensorScale": 6, "sizeRange": [4, 20]}]})",
                                   "ok.json");
    ASSERT_EQ(s.events.size(), 1u);
    const SourceImageOptions& o = s.events[0].picture;
    EXPECT_EQ(o.into, ImageTarget::Size);
    EXPECT_EQ(o.strength, 0.5f);
    EXPECT_EQ(o.tensorScale, 6.0f);
    EXPECT_EQ(o.sizeRange, glm::vec2(4, 20));
    try {
        parseSession(R"({"format": "npr-session", "version": 1,
          "canvas": {"width": 64, "height": 64}, "events": [
            {"op": "loadImage", "path": ")" +
                         dir + R"(chelsea.png", "into": "motion",
             "strength": 2, "tensorScale": 0, "sizeRange": [30, 10]}]})",
                     "bad.json");
        FAIL() << "parsed bad loadImage settings";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("bad.json: 4 problem(s)", 0), 0u) << what;
        for (const char* needle : {"\"into\" must be", "\"strength\" must be a fraction in 0..1",
                                   "\"tensorScale\" must be", "\"sizeRange\" must be"})
            EXPECT_NE(what.find(needle), std::string::npos) << needle << " in " << what;
    }
}

TEST(Session, RejectsNonSessions) {
    EXPECT_THROW(parseSession("[1, 2", "a.json"), InputError);
    EXPECT_THROW(parseSession(R"({"format": "something-else"})", "a.json"), InputError);
    EXPECT_THROW(loadSession("/nonexistent/session.json"), InputError);
}

TEST(Session, PathsDriveContacts) {
    const Session s = parseSession(R"({
      "format": "npr-session", "version": 1,
      "canvas": {"width": 400, "height": 300, "bufferScale": 1},
      "events": [
        {"at": 0, "op": "addLayer", "name": "one"},
        {"at": 0, "op": "tool", "user": 2, "settings": {"tool": "create", "radius": 30, "density": 50}},
        {"at": 1, "op": "path", "contact": 9, "user": 2, "points": [[50, 150], [350, 150]], "frames": 10},
        {"at": 5, "op": "addLayer", "name": "two"},
        {"at": 6, "op": "hideLayer", "layer": "one"}
      ]})",
                                   "inline.json");
    EXPECT_EQ(s.length, 12u);
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    std::set<int> activeAt;
    for (uint64_t f = 0; !runner.finished(f); ++f) {
        runner.applyFrame(f);
        if (runner.contacts().activeContacts())
            activeAt.insert(int(f));
        canvas.step();
    }
    EXPECT_EQ(activeAt, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
    const Layer& one = *canvas.layers()[0];
    EXPECT_FALSE(one.visible);
    // The stroke swept 300 x 60 px plus two half discs of radius 30 at 50 per 100x100.
    const double expected = 50.0 * (300.0 * 60.0 + 3.14159 * 30.0 * 30.0) / 10000.0;
    EXPECT_NEAR(double(one.primitives.liveCount()), expected, expected * 0.1);
    EXPECT_EQ(canvas.layers()[1]->primitives.liveCount(), 0u);
    for (const Primitive& p : one.primitives.liveRecords())
        EXPECT_NEAR(p.y, 150, 30.5f);
}

TEST(Session, TexturesByName) {
    const Session s = parseSession(R"({"format": "npr-session", "version": 1,
      "textures": {"strokes": {"mine": "brush.png"}, "images": {"cup": "cup.png"}},
      "events": [
        {"op": "tool", "settings": {"tool": "create", "texture": "bristle-3"}},
        {"op": "tool", "settings": {"tool": "create", "texture": "mine"}},
        {"op": "tool", "settings": {"tool": "create", "kind": "image", "texture": "cup"}}]})",
                                   "/tmp/t.json");
    ASSERT_EQ(s.strokeTextures.size(), 1u);
    EXPECT_EQ(s.strokeTextures[0].second, std::filesystem::path("/tmp/brush.png"));
    EXPECT_EQ(s.events[0].settings["texture"], 2);
    EXPECT_EQ(s.events[1].settings["texture"], 4); // after the four built-in bristles
    EXPECT_EQ(s.events[2].settings["texture"], 2); // after leaf and teapot
    EXPECT_THROW(parseSession(R"({"format": "npr-session", "version": 1,
      "events": [{"op": "tool", "settings": {"texture": "nope"}}]})",
                              "x.json"),
                 InputError);
}

TEST(Session, AddTextureJoinsTheCanvasAndItsNameResolves) {
    const auto dir = test::sourceDir() / "assets/images";
    const Session s = parseSession(R"({"format": "npr-session", "version": 1,
      "canvas": {"width": 320, "height": 240},
      "events": [
        {"at": 0, "op": "addLayer", "name": "paint"},
        {"at": 2, "op": "addTexture", "name": "cat", "path": "chelsea.png"},
        {"at": 3, "op": "tool", "settings": {"tool": "line", "texture": "cat"}}]})",
                                   dir / "session.json");
    EXPECT_EQ(s.events[2].settings["texture"], 4); // after the four built-in bristles
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    for (uint64_t f = 0; f < s.length; ++f)
        runner.applyFrame(f), canvas.step();
    ASSERT_EQ(canvas.textures().list(TextureKind::Stroke).size(), 5u);
    EXPECT_EQ(canvas.textures().list(TextureKind::Stroke)[4].name, "cat");
    EXPECT_EQ(canvas.parameters().users[0].createTexture, 4);
    // A missing picture and a wrong kind are reported with every other problem, by name.
    try {
        parseSession(R"({"format": "npr-session", "version": 1, "events": [
          {"op": "addTexture", "name": "gone", "path": "no-such.png"},
          {"op": "addTexture", "name": "odd", "path": "chelsea.png", "kind": "brush"}]})",
                     dir / "bad.json");
        FAIL() << "a missing texture file passed";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("no-such.png"), std::string::npos) << what;
        EXPECT_NE(what.find("\"kind\""), std::string::npos) << what;
    }
}

TEST(Session, UnknownLayerAtRunTimeNamesTheEvent) {
    const Session s = parseSession(R"({"format": "npr-session", "version": 1,
      "canvas": {"width": 64, "height": 64, "bufferScale": 1},
      "events": [{"op": "addLayer", "name": "a"}, {"at": 2, "op": "activateLayer", "layer": "b"}]})",
                                   "x.json");
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    runner.applyFrame(0);
    runner.applyFrame(1);
    try {
        runner.applyFrame(2);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("x.json: events[1] (frame 2): no layer named \"b\""),
                  std::string::npos)
            << e.what();
    }
}

// Two people paint only through their palettes (configs/sessions/palette.json): afterwards
// each user's tool state is what their gestures chose, and the canvas holds what they painted.
TEST(Session, TwoPeoplePaintThroughTheirPalettes) {
    const Session s = loadSession(test::sourceDir() / "configs/sessions/palette.json");
    ASSERT_TRUE(s.hasInterface);
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    ui::Interface interface(canvas, s.interface);
    runner.setInterface(&interface);
    for (uint64_t f = 0; !runner.finished(f); ++f) {
        runner.applyFrame(f);
        canvas.step();
    }
    const ToolSettings& a = canvas.parameters().users[0];
    const ToolSettings& b = canvas.parameters().users[1];
    // User 0: red and yellow mixed on the palette, a colour picked from its gradient, strength
    // all the way up, the radius slider at 0.85 (log scale 4..256), then create > dots.
    const glm::vec3 red{1, 0, 0}, orange = red + 0.5f * (glm::vec3(0, 1, 0) - red);
    const glm::vec3 picked = red + (540.0f - 474.0f) / 92.0f * (orange - red);
    EXPECT_EQ(a.tool, ToolKind::Create);
    EXPECT_EQ(a.createKind, PrimitiveKind::Dot);
    EXPECT_NEAR(a.colour.y, picked.y, 1e-3);
    EXPECT_NEAR(a.colour.x, picked.x, 1e-3);
    EXPECT_FLOAT_EQ(a.strength, 1.0f);
    EXPECT_NEAR(a.radius, 4.0f * std::pow(64.0f, (873.0f - 550.0f) / 380.0f), 0.05f);
    // User 1: blue and white mixed (light blue), strength up, the colour tool, then create > tiles.
    EXPECT_FLOAT_EQ(b.strength, 1.0f);
    EXPECT_EQ(b.tool, ToolKind::Create);
    EXPECT_EQ(b.createKind, PrimitiveKind::Mosaic);
    EXPECT_NEAR(b.colour.z, 0.5f, 1e-4);
    EXPECT_NEAR(b.colour.x + b.colour.y, 0.0f, 1e-4);
    ASSERT_EQ(interface.palettes()[0].blobs.size(), 1u);
    ASSERT_EQ(interface.palettes()[1].blobs.size(), 1u);
    EXPECT_TRUE(interface.palettes()[0].blobs[0].mixed);
    // The canvas: dots in user 0's band in its colour, tiles along user 1's stroke in theirs.
    const auto near = [](const Primitive& p, glm::vec3 rgb) {
        const glm::vec3 c{float(p.rgba & 0xff) / 255.0f, float((p.rgba >> 8) & 0xff) / 255.0f,
                          float((p.rgba >> 16) & 0xff) / 255.0f};
        return glm::length(c - rgb) < 0.08f;
    };
    size_t dots = 0, dotsInColour = 0, tiles = 0, tilesInColour = 0;
    for (const Primitive& p : canvas.layers()[0]->primitives.liveRecords()) {
        if (p.kind == PrimitiveKind::Dot)
            ++dots, dotsInColour += near(p, rybToRgb(picked));
        if (p.kind == PrimitiveKind::Mosaic)
            ++tiles, tilesInColour += near(p, rybToRgb(b.colour));
    }
    EXPECT_GT(dots, 200u);
    EXPECT_GT(tiles, 50u);
    // Most in the colour itself (the rest under the brush's soft edge, mixed with the paper).
    EXPECT_GT(dotsInColour, dots / 2);
    EXPECT_GT(tilesInColour, tiles / 2);
    EXPECT_EQ(canvas.layers()[0]->primitives.liveCount(), dots + tiles)
        << "nothing painted by a gesture meant for a palette";
}

// configs/sessions/photo-guided.json's first frames: the photograph into the coarse layer's
// colour and orientation; the orientation then varies over the canvas as the fur does.
TEST(Session, PhotoGuidedTakesOrientationFromThePhotograph) {
    const Session s = loadSession(test::sourceDir() / "configs/sessions/photo-guided.json");
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    for (uint64_t f = 0; f < 3; ++f) {
        runner.applyFrame(f);
        canvas.step();
    }
    double c = 0, sn = 0;
    size_t cells = 0;
    for (const glm::vec2 o : canvas.activeStack().orientation.cells()) {
        const double a = 2.0 * std::atan2(o.y, o.x); // axes: doubled angles
        c += std::cos(a), sn += std::sin(a), ++cells;
    }
    // A uniform field has a mean doubled-angle vector of length 1; the photograph's is far from it.
    EXPECT_LT(std::hypot(c, sn) / double(cells), 0.8);
}

TEST(Session, Figure1Plays) {
    const Session s = loadSession(test::sourceDir() / "configs/sessions/figure1.json");
    Canvas canvas(s.canvas);
    SessionRunner runner(s, canvas);
    for (uint64_t f = 0; !runner.finished(f); ++f) {
        runner.applyFrame(f);
        canvas.step();
    }
    std::set<std::string> names;
    size_t kinds[kPrimitiveKindCount] = {};
    for (const auto& layer : canvas.layers()) {
        names.insert(layer->name);
        EXPECT_GT(layer->primitives.liveCount(), 100u) << layer->name;
        for (const Primitive& p : layer->primitives.liveRecords())
            ++kinds[int(p.kind)];
    }
    EXPECT_EQ(names, (std::set<std::string>{"background", "middle-unified", "middle-radial",
                                            "mosaic", "pointillism", "foreground"}));
    EXPECT_GT(kinds[int(PrimitiveKind::Stroke)], 4000u);
    EXPECT_GT(kinds[int(PrimitiveKind::Dot)], 1000u);
    EXPECT_GT(kinds[int(PrimitiveKind::Mosaic)], 100u);
    // Background strokes are large, foreground strokes fine.
    auto meanSize = [](const Layer& l) {
        double s = 0;
        for (const Primitive& p : l.primitives.liveRecords())
            s += p.size;
        return s / double(l.primitives.liveRecords().size());
    };
    EXPECT_GT(meanSize(*canvas.findLayer(std::string("background"))),
              3 * meanSize(*canvas.findLayer(std::string("foreground"))));
    // Radial orientation around the muzzle at (1655, 1650): strokes point away from it.
    int aligned = 0, total = 0;
    for (const Primitive& p :
         canvas.findLayer(std::string("middle-radial"))->primitives.liveRecords()) {
        const glm::vec2 d(p.x - 1655, p.y - 1650);
        if (glm::length(d) < 100 || glm::length(d) > 800)
            continue;
        const glm::vec2 dir = glm::normalize(d);
        ++total;
        aligned += std::abs(dir.x * std::cos(p.angle) + dir.y * std::sin(p.angle)) > 0.9f;
    }
    EXPECT_GT(total, 200);
    EXPECT_GT(aligned, total * 8 / 10);
}

} // namespace
} // namespace npr
