// Documents: a round trip gives the same state hash; broken files name themselves and leave
// the open canvas alone.
#include "canvas/document.h"
#include "core/error.h"
#include "test_util.h"
#include "tools/contact_tools.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace npr {
namespace {

std::unique_ptr<Canvas> painted() {
    auto c = test::smallCanvas(400, 300, 0.5f, 42);
    ContactTools contacts(*c);
    ToolSettings t;
    t.tool = ToolKind::Create;
    t.radius = 40;
    t.density = 40;
    c->parameters().users[0] = t;
    contacts.down(1, {30, 30});
    for (int i = 0; i < 20; ++i) {
        contacts.move(1, {30 + 15.0f * float(i), 30 + 10.0f * float(i)});
        c->step();
    }
    contacts.up(1);
    const uint32_t top =
        c->addLayer("top", LayerDefaults{{0.2f, 0.5f, 0.1f}, 9, {0, 1}, 0.8f, 0.7f, 0.1f, 0.2f});
    c->activateLayer(top);
    t.createKind = PrimitiveKind::Mosaic;
    c->parameters().users[0] = t;
    contacts.down(2, {300, 50});
    for (int i = 0; i < 10; ++i) {
        contacts.move(2, {300 - 12.0f * float(i), 50 + 20.0f * float(i)});
        c->step();
    }
    c->setLayerVisible(c->layers()[0]->id, false);
    c->parameters().dimInactiveLayers = true;
    c->step();
    return c;
}

TEST(Document, RoundTripKeepsTheStateHash) {
    test::TempDir dir;
    auto c = painted();
    saveDocument(*c, dir / "doc");
    auto back = loadDocument(dir / "doc");
    EXPECT_EQ(back->stateHash(), c->stateHash());
    EXPECT_EQ(back->layers().size(), 2u);
    EXPECT_EQ(back->activeLayer().name, "top");
    // And it keeps painting the same way: one more identical step on both.
    c->activateLayer(c->layers()[0]->id);
    back->activateLayer(back->layers()[0]->id);
    c->step();
    back->step();
    EXPECT_EQ(back->stateHash(), c->stateHash());
}

TEST(Document, SavingOverAnExistingDocumentReplacesIt) {
    test::TempDir dir;
    auto c = painted();
    saveDocument(*c, dir / "doc");
    c->addLayer("third");
    saveDocument(*c, dir / "doc");
    EXPECT_EQ(loadDocument(dir / "doc")->layers().size(), 3u);
    EXPECT_FALSE(std::filesystem::exists(dir / "doc.saving"));
    EXPECT_FALSE(std::filesystem::exists(dir / "doc.old"));
}

struct BrokenDocument : ::testing::Test {
    test::TempDir dir;
    std::unique_ptr<Canvas> open = painted();
    std::filesystem::path doc = dir / "doc";
    uint64_t openHash = 0;
    void SetUp() override {
        saveDocument(*painted(), doc);
        openHash = open->stateHash();
    }
    /// Loading fails with an InputError whose message names `file` and contains `problem`.
    void expectFailure(const std::filesystem::path& file, const std::string& problem) {
        try {
            auto loaded = loadDocument(doc);
            ADD_FAILURE() << "loaded a broken document";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos)
                << e.what();
            EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
        }
        EXPECT_EQ(open->stateHash(), openHash); // the open canvas is untouched
    }
    void writeText(const std::filesystem::path& file, const std::string& text) {
        std::ofstream(file, std::ios::trunc) << text;
    }
};

TEST_F(BrokenDocument, MissingFolder) {
    doc = dir / "nowhere";
    expectFailure(doc / "document.json", "missing");
}

TEST_F(BrokenDocument, TruncatedPrimitiveTable) {
    std::filesystem::resize_file(doc / "layer-1.prims", 100);
    expectFailure(doc / "layer-1.prims", "truncated");
}

TEST_F(BrokenDocument, CorruptPrimitiveTable) {
    std::fstream f(doc / "layer-2.prims", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(60);
    f.put('\x7f');
    f.close();
    expectFailure(doc / "layer-2.prims", "checksum");
}

TEST_F(BrokenDocument, TruncatedBuffers) {
    std::filesystem::resize_file(doc / "layer-1.exr", 4000);
    expectFailure(doc / "layer-1.exr", "layer-1.exr");
}

TEST_F(BrokenDocument, ForeignBuffers) {
    std::filesystem::copy_file(test::sourceDir() / "assets/images/chelsea.png", doc / "layer-1.exr",
                               std::filesystem::copy_options::overwrite_existing);
    expectFailure(doc / "layer-1.exr", "layer-1.exr");
}

TEST_F(BrokenDocument, NotJson) {
    writeText(doc / "document.json", "{ \"format\": \"npr-document\", ");
    expectFailure(doc / "document.json", "not valid JSON");
}

TEST_F(BrokenDocument, ForeignJson) {
    writeText(doc / "document.json", R"({"type": "FeatureCollection"})");
    expectFailure(doc / "document.json", "not an npr document");
}

TEST_F(BrokenDocument, FutureVersion) {
    auto j = nlohmann::json::parse(std::ifstream(doc / "document.json"));
    j["version"] = 99;
    writeText(doc / "document.json", j.dump());
    expectFailure(doc / "document.json", "version 99");
}

TEST_F(BrokenDocument, EveryProblemIsReportedAtOnce) {
    auto j = nlohmann::json::parse(std::ifstream(doc / "document.json"));
    j["canvas"]["width"] = "wide";
    j["layers"][0]["name"] = 5;
    j["layers"][1]["primitives"] = "../../etc/passwd";
    j["activeLayer"] = 77;
    writeText(doc / "document.json", j.dump());
    expectFailure(doc / "document.json", "\"width\"");
    expectFailure(doc / "document.json", "layers[0]: \"name\"");
    expectFailure(doc / "document.json", "layers[1]: \"primitives\"");
    expectFailure(doc / "document.json", "names no layer");
}

TEST_F(BrokenDocument, UnknownKeysAreReportedWithTheOtherProblems) {
    auto j = nlohmann::json::parse(std::ifstream(doc / "document.json"));
    j["thumbnail"] = "a.png";
    j["layers"][0]["opacty"] = 0.5;
    j["canvas"]["width"] = "wide";
    writeText(doc / "document.json", j.dump());
    expectFailure(doc / "document.json", "3 problem(s)");
    expectFailure(doc / "document.json", "thumbnail is not a setting");
    expectFailure(doc / "document.json", "layers[0]: opacty is not a setting");
}

TEST_F(BrokenDocument, CountMismatch) {
    auto j = nlohmann::json::parse(std::ifstream(doc / "document.json"));
    j["layers"][0]["primitiveCount"] = 3;
    writeText(doc / "document.json", j.dump());
    expectFailure(doc / "layer-1.prims", "document.json says 3");
}

} // namespace
} // namespace npr
