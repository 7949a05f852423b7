// A photograph into orientation, size and shape: synthetic pictures whose structure is known,
// loaded through loadSourceImage, strokes created over them by the create tool, and what the
// strokes became read back from the saved document's primitive table.
#include "canvas/document.h"
#include "image/image_io.h"
#include "primitives/primitive_table.h"
#include "test_util.h"
#include "tools/contact_tools.h"
#include "tools/image_guides.h"
#include "tools/source_image.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace npr {
namespace {

constexpr float kPi = 3.14159265f;

/// Straight stripes running along `angle` (radians), `period` pixels apart.
Image stripes(int w, int h, float angle, float period) {
    Image im;
    im.width = w, im.height = h, im.channels = 3;
    const glm::vec2 across(-std::sin(angle), std::cos(angle));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v =
                0.5f + 0.5f * std::sin(2 * kPi * glm::dot(glm::vec2(x, y), across) / period);
            im.pixels.insert(im.pixels.end(), {v, v * 0.8f, v * 0.6f});
        }
    return im;
}

/// Strokes over the whole canvas: rows of a create contact, no angle jitter.
void paintStrokes(Canvas& canvas) {
    ToolSettings create;
    create.tool = ToolKind::Create;
    create.createKind = PrimitiveKind::Stroke;
    create.radius = 50;
    create.density = 6;
    canvas.parameters().users[0] = create;
    ContactTools contacts(canvas);
    const float w = float(canvas.config().width), h = float(canvas.config().height);
    contacts.down(1, {0, 0});
    for (float y = 0; y <= h; y += 60) {
        contacts.move(1, {w, y});
        contacts.move(1, {w, y + 30});
        contacts.move(1, {0, y + 30});
        contacts.move(1, {0, y + 60});
    }
    contacts.up(1);
    canvas.step();
}

/// The live strokes as the saved document holds them.
std::vector<Primitive> savedStrokes(const Canvas& canvas, const test::TempDir& dir) {
    saveDocument(canvas, dir / "doc");
    const auto file = dir / ("doc/layer-" + std::to_string(canvas.activeLayer().id) + ".prims");
    std::ifstream in(file, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    std::vector<Primitive> out;
    std::string error;
    EXPECT_TRUE(decodePrimitiveTable(bytes, out, error)) << error;
    return out;
}

/// The smallest turn between two axes (angles modulo half a turn), degrees.
float axisDegrees(float a, float b) {
    float d = std::fmod(std::fabs(a - b), kPi);
    return std::min(d, kPi - d) * 180.0f / kPi;
}

std::unique_ptr<Canvas> canvasWithPicture(const test::TempDir& dir, const Image& picture,
                                          const SourceImageOptions& o) {
    auto canvas = test::smallCanvas(800, 600, 0.5f, 7);
    writeImage(dir / "picture.png", picture);
    loadSourceImage(dir / "picture.png", canvas->activeStack(), o);
    return canvas;
}

/// Strokes created over stripes loaded into orientation: their dominant axis and how many lie
/// within 10 degrees of the stripes.
void expectStrokesAlongStripes(int pictureWidth, int pictureHeight, float period) {
    test::TempDir dir;
    const float angle = 0.52f; // about 30 degrees, y down
    SourceImageOptions o;
    o.into = ImageTarget::Orientation;
    o.tensorScale = 6;
    auto canvas = canvasWithPicture(dir, stripes(pictureWidth, pictureHeight, angle, period), o);
    paintStrokes(*canvas);
    const std::vector<Primitive> strokes = savedStrokes(*canvas, dir);
    ASSERT_GT(strokes.size(), 150u);
    // The dominant axis: the mean of the doubled angles, halved.
    double c = 0, s = 0;
    size_t within10 = 0;
    for (const Primitive& p : strokes) {
        c += std::cos(2.0 * p.angle), s += std::sin(2.0 * p.angle);
        within10 += axisDegrees(p.angle, angle) <= 10.0f;
    }
    const float dominant = float(0.5 * std::atan2(s, c));
    EXPECT_LE(axisDegrees(dominant, angle), 5.0f);
    EXPECT_GE(double(within10), 0.6 * double(strokes.size()))
        << within10 << " of " << strokes.size() << " within 10 degrees";
}

TEST(ImageGuides, StrokesOverStripesLoadedIntoOrientationLieAlongThem) {
    expectStrokesAlongStripes(800, 600, 24); // reduced to the 400x300 cells
}

TEST(ImageGuides, StripesSmallerThanTheBufferAreSampledNotEnlarged) {
    expectStrokesAlongStripes(200, 150, 6); // a quarter of the canvas's resolution
}

TEST(ImageGuides, StrengthMixesAndFlatCellsKeepTheirDirection) {
    test::TempDir dir;
    Image flat;
    flat.width = 80, flat.height = 60, flat.channels = 1;
    flat.pixels.assign(80 * 60, 0.5f);
    SourceImageOptions o;
    o.into = ImageTarget::Orientation;
    auto canvas = test::smallCanvas(800, 600, 0.5f, 7);
    const uint64_t before = canvas->activeStack().contentHash();
    writeImage(dir / "flat.png", flat);
    loadSourceImage(dir / "flat.png", canvas->activeStack(), o);
    EXPECT_EQ(canvas->activeStack().contentHash(), before) << "a flat picture has no edges";
    // Vertical stripes at half strength into a buffer pointing right: halfway to vertical, and
    // never shorter for an opposite sign (the axis is taken the way the cell points).
    o.strength = 0.5f;
    writeImage(dir / "v.png", stripes(800, 600, kPi / 2, 20));
    loadSourceImage(dir / "v.png", canvas->activeStack(), o);
    const glm::vec2 v = canvas->activeStack().orientation.cells()[150 * 400 + 200]; // 400x300 cells
    EXPECT_NEAR(v.x, 0.5f, 0.05f);
    EXPECT_NEAR(std::fabs(v.y), 0.5f, 0.05f);
}

TEST(ImageGuides, SizeIsSmallWhereThePictureIsDetailedAndLargeWhereFlat) {
    test::TempDir dir;
    Image half = stripes(800, 600, 0.3f, 10);
    for (int y = 0; y < 600; ++y) // the right half flat
        for (int x = 400; x < 800; ++x)
            for (int ch = 0; ch < 3; ++ch)
                half.pixels[(size_t(y) * 800 + size_t(x)) * 3 + size_t(ch)] = 0.6f;
    SourceImageOptions o;
    o.into = ImageTarget::Size;
    o.tensorScale = 8;
    o.sizeRange = {10, 40};
    auto canvas = canvasWithPicture(dir, half, o);
    paintStrokes(*canvas);
    double left = 0, right = 0;
    size_t nl = 0, nr = 0;
    for (const Primitive& p : savedStrokes(*canvas, dir)) {
        if (p.x < 350)
            left += p.size, ++nl;
        else if (p.x > 450)
            right += p.size, ++nr;
    }
    ASSERT_GT(nl, 40u);
    ASSERT_GT(nr, 40u);
    EXPECT_NEAR(left / double(nl), 10.0, 3.0) << "the detailed half: the range's smallest";
    EXPECT_NEAR(right / double(nr), 40.0, 1.0) << "the flat half: the range's largest";
}

TEST(ImageGuides, ShapeFollowsCoherenceDirectionalAgainstIsotropic) {
    test::TempDir dir;
    Image dots; // a grid of round spots: edges in every direction
    dots.width = 800, dots.height = 600, dots.channels = 1;
    for (int y = 0; y < 600; ++y)
        for (int x = 0; x < 800; ++x)
            dots.pixels.push_back(0.5f + 0.25f * (std::cos(2 * kPi * float(x) / 24) +
                                                  std::cos(2 * kPi * float(y) / 24)));
    SourceImageOptions o;
    o.into = ImageTarget::Shape;
    o.tensorScale = 12;
    const auto mean = [](Canvas& c) {
        double sum = 0;
        for (float v : c.activeStack().shape.cells())
            sum += v;
        return sum / double(c.activeStack().shape.cells().size());
    };
    const auto directional = canvasWithPicture(dir, stripes(800, 600, 1.0f, 24), o);
    const auto isotropic = canvasWithPicture(dir, dots, o);
    EXPECT_GT(mean(*directional), 0.9);
    EXPECT_LT(mean(*isotropic), 0.3);
}

TEST(ImageGuides, ImageTargetsByName) {
    ImageTarget t = ImageTarget::Colour;
    for (const char* name : {"orientation", "size", "shape", "colour"}) {
        ASSERT_TRUE(imageTargetFrom(name, t)) << name;
        EXPECT_STREQ(toString(t), name);
    }
    EXPECT_TRUE(imageTargetFrom("color", t));
    EXPECT_EQ(t, ImageTarget::Colour);
    EXPECT_FALSE(imageTargetFrom("motion", t));
}

} // namespace
} // namespace npr
