// Source images into the colour buffer: colours arrive in RYB, bad files leave the buffer alone.
#include "color/ryb.h"
#include "core/error.h"
#include "test_util.h"
#include "tools/source_image.h"

#include <fstream>
#include <glm/glm.hpp>

namespace npr {
namespace {

const std::filesystem::path kChelsea = test::sourceDir() / "assets/images/chelsea.png";

TEST(SourceImage, FillsTheColourBufferInRyb) {
    auto c = test::smallCanvas(400, 300, 0.5f);
    BufferStack& s = c->activeStack();
    loadSourceImage(kChelsea, s);
    // Chelsea is a tabby cat: warm browns and greys, nowhere near white paper or pure paint.
    glm::dvec3 mean(0);
    for (const glm::vec3& ryb : s.colour.cells())
        mean += glm::dvec3(rybToRgb(ryb));
    mean /= double(s.colour.cells().size());
    EXPECT_GT(mean.x, mean.z); // more red than blue
    EXPECT_GT(mean.x, 0.3);
    EXPECT_LT(mean.x, 0.9);
    // Every tile is dirty, so every primitive takes the picture's colour on the next step.
    for (int t = 0; t < s.geometry().tileCount(); ++t)
        ASSERT_TRUE(s.colour.tileDirty(t));
}

TEST(SourceImage, BlurSmoothsNeighbours) {
    auto sharp = test::smallCanvas(450, 300, 1.0f);
    auto soft = test::smallCanvas(450, 300, 1.0f);
    loadSourceImage(kChelsea, sharp->activeStack());
    loadSourceImage(kChelsea, soft->activeStack(), {8.0f});
    auto roughness = [](const BufferStack& s) {
        double sum = 0;
        for (int y = 0; y < s.geometry().height; ++y)
            for (int x = 1; x < s.geometry().width; ++x)
                sum += glm::length(s.colour.at(x, y) - s.colour.at(x - 1, y));
        return sum;
    };
    EXPECT_LT(roughness(soft->activeStack()), 0.5 * roughness(sharp->activeStack()));
}

TEST(SourceImage, BadFilesNameThemselvesAndLeaveTheBufferAlone) {
    test::TempDir dir;
    auto c = test::smallCanvas(64, 48, 1.0f);
    const uint64_t before = c->activeStack().contentHash();
    std::ofstream(dir / "not-an-image.png") << "this is text, not a PNG";
    for (const auto& file : {dir / "missing.png", dir / "not-an-image.png"}) {
        try {
            loadSourceImage(file, c->activeStack());
            ADD_FAILURE() << "loaded " << file;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos)
                << e.what();
        }
        EXPECT_EQ(c->activeStack().contentHash(), before);
    }
}

} // namespace
} // namespace npr
