// MPCDI and PFM against real files from other tools and against our own writes.
#include "calibration/mpcdi.h"
#include "calibration/pfm.h"
#include "calibration/response.h"
#include "calibration/zip_archive.h"
#include "core/error.h"
#include "image/image_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <functional>

using namespace npr;
using namespace npr::calib;

namespace {

const std::filesystem::path kFixtures =
    std::filesystem::path(NPR_SOURCE_DIR) / "tests/data/fixtures/calibration";
std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(NPR_TEST_OUT) / "calibration";
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Pfm, ReadsSgctWarpInBothRowOrders) {
    const auto bytes = readFileBytes(kFixtures / "sgct_correction_mesh__surface1_32x32.pfm");
    // The sidecar: first file row starts (-0.1046, 0.1261, NaN), last (-0.0383, -0.2733, NaN).
    const FloatMap top = readPfm(bytes, "sgct.pfm", RowOrder::TopToBottom);
    ASSERT_EQ(top.width, 32);
    ASSERT_EQ(top.height, 32);
    ASSERT_EQ(top.channels, 3);
    EXPECT_NEAR(top.at(0, 0, 0), -0.1046, 1e-4);
    EXPECT_NEAR(top.at(0, 0, 1), 0.1261, 1e-4);
    EXPECT_TRUE(std::isnan(top.at(0, 0, 2)));
    EXPECT_NEAR(top.at(0, 31, 1), -0.2733, 1e-4);
    const FloatMap bottom = readPfm(bytes, "sgct.pfm", RowOrder::BottomToTop);
    EXPECT_EQ(bottom.at(5, 31, 0), top.at(5, 0, 0)); // the same file row, shown at the other end
}

TEST(Pfm, ByteOrderFromTheScaleAndClearErrors) {
    FloatMap m;
    m.width = 3, m.height = 2, m.channels = 1;
    m.values = {1, 2, 3, 4, 5, 6.5f};
    const auto little = writePfm(m);
    const FloatMap back = readPfm(little, "x.pfm");
    EXPECT_EQ(back.values, m.values);
    // The same numbers big endian, scale positive.
    std::string header = "Pf\n3 2\n1.0\n";
    std::vector<uint8_t> big(header.begin(), header.end());
    for (int row : {1, 0})
        for (int x = 0; x < 3; ++x) {
            uint32_t u;
            std::memcpy(&u, &m.values[size_t(row * 3 + x)], 4);
            for (int b = 3; b >= 0; --b)
                big.push_back(uint8_t(u >> (8 * b)));
        }
    EXPECT_EQ(readPfm(big, "big.pfm").values, m.values);
    auto truncated = little;
    truncated.resize(truncated.size() - 5);
    EXPECT_NE(errorOf([&] { readPfm(truncated, "short.pfm"); }).find("short.pfm: PFM truncated"),
              std::string::npos);
    const std::string text = "P6\n3 2\n255\n";
    EXPECT_NE(errorOf([&] {
                  readPfm(std::vector<uint8_t>(text.begin(), text.end()), "p6.pfm");
              }).find("not a PFM"),
              std::string::npos);
    const std::string zero = "PF\n0 2\n-1\n";
    EXPECT_NE(errorOf([&] {
                  readPfm(std::vector<uint8_t>(zero.begin(), zero.end()), "z.pfm");
              }).find("width"),
              std::string::npos);
}

TEST(Mpcdi, SyntheticTableReadsStrictWithTheDocumentedValues) {
    const MpcdiDocument d = readMpcdi(kFixtures / "synthetic_2x2_tabletop.mpcdi");
    EXPECT_TRUE(d.violations.empty());
    EXPECT_EQ(d.profile, "2d");
    EXPECT_EQ(d.geometryLevel, 1);
    EXPECT_EQ(d.colorLevel, 2);
    ASSERT_EQ(d.buffers.size(), 1u);
    EXPECT_EQ(d.buffers[0].xResolution, 2800);
    ASSERT_EQ(d.buffers[0].regions.size(), 4u);
    const MpcdiRegion* r = d.region("proj_r1c1");
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->x, 0.4285714, 1e-7);
    EXPECT_NEAR(r->ySize, 0.5714286, 1e-7);
    EXPECT_EQ(r->xResolution, 1600);
    EXPECT_EQ(r->encodeGamma.value_or(0), 2.2);
    const MpcdiFileset* fs = d.fileset("proj_r0c0");
    ASSERT_TRUE(fs && fs->warp && fs->alpha && fs->beta);
    EXPECT_EQ(fs->warp->map.width, 17);
    EXPECT_EQ(fs->warp->map.height, 13);
    // Identity: file row k holds v = k / 12 bottom to top, so the top row (read first here) is v
    // = 1.
    EXPECT_NEAR(fs->warp->map.at(4, 0, 0), 4.0 / 16, 1e-6);
    EXPECT_NEAR(fs->warp->map.at(4, 0, 1), 1.0, 1e-6);
    EXPECT_NEAR(fs->warp->map.at(4, 12, 1), 0.0, 1e-6);
    EXPECT_EQ(fs->alpha->width, 160);
    EXPECT_EQ(fs->alpha->bitDepth, 8);
    EXPECT_EQ(fs->beta->bitDepth, 16);
    // alpha values are linear weights after the embedded gamma: 253 -> (253/255)^2.2.
    EXPECT_NEAR(fs->alpha->values[123], std::pow(253 / 255.0, 2.2), 1e-6);
    EXPECT_NEAR(fs->beta->values[0] * 65535, 197, 0.01);
    const auto summary = nlohmann::json::parse(inspectJson(d));
    EXPECT_EQ(summary["regions"].size(), 4u);
    EXPECT_EQ(summary["regions"][0]["warp"]["grid"], nlohmann::json::array({17, 13}));
    EXPECT_EQ(summary["regions"][0]["alpha"]["bitDepth"], 8);
    EXPECT_EQ(summary["conformant"], true);
}

TEST(Mpcdi, SgctFileIsRefusedStrictAndReadLenient) {
    const auto file = kFixtures / "sgct_correction_mesh.mpcdi";
    const std::string strict = errorOf([&] { readMpcdi(file); });
    EXPECT_NE(strict.find("sgct_correction_mesh.mpcdi"), std::string::npos) << strict;
    EXPECT_NE(strict.find("mpcdi.xml"), std::string::npos) << strict;

    MpcdiReadOptions lenient;
    lenient.strict = false;
    lenient.pfmRowOrder = RowOrder::TopToBottom;
    const MpcdiDocument d = readMpcdi(file, lenient);
    EXPECT_EQ(d.xmlMember, "mpcdi1_.xml");
    EXPECT_EQ(d.profile, "3d");
    const auto has = [&](const std::string& what) {
        return std::any_of(d.violations.begin(), d.violations.end(),
                           [&](const std::string& v) { return v.find(what) != std::string::npos; });
    };
    EXPECT_TRUE(has("mpcdi.xml"));
    EXPECT_TRUE(has("color level \"TBD\""));
    EXPECT_TRUE(has("alphaMap has no <path>"));
    EXPECT_TRUE(has("yaw"));
    EXPECT_TRUE(has("offsets"));
    const MpcdiRegion* r = d.region("surface1_region");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->xResolution, 512);
    EXPECT_NEAR(r->frustum[0].second, 326.675157 - 360, 1e-6); // yaw normalised
    const MpcdiFileset* fs = d.fileset("surface1_region");
    ASSERT_TRUE(fs && fs->warp);
    EXPECT_FALSE(fs->alpha);
    EXPECT_EQ(fs->warp->map.width, 32);
    EXPECT_EQ(fs->warp->values, WarpValues::Offset);
    const auto summary = nlohmann::json::parse(inspectJson(d));
    EXPECT_EQ(summary["conformant"], false);
    EXPECT_GE(summary["violations"].size(), 5u);
}

TEST(Mpcdi, OurWritesRoundTripUnchanged) {
    MpcdiDocument d = readMpcdi(kFixtures / "synthetic_2x2_tabletop.mpcdi");
    d.filesets[1].alpha->bitDepth = 16; // both depths go through
    const auto file = scratch("roundtrip.mpcdi");
    writeMpcdi(file, d);
    const MpcdiDocument e = readMpcdi(file);
    EXPECT_TRUE(e.violations.empty());
    ASSERT_EQ(e.buffers.size(), 1u);
    ASSERT_EQ(e.filesets.size(), 4u);
    EXPECT_EQ(e.date, d.date);
    for (size_t i = 0; i < 4; ++i) {
        const MpcdiRegion &a = d.buffers[0].regions[i], &b = e.buffers[0].regions[i];
        EXPECT_EQ(a.id, b.id);
        EXPECT_NEAR(a.x, b.x, 1e-7);
        EXPECT_NEAR(a.xSize, b.xSize, 1e-7);
        EXPECT_EQ(a.yResolution, b.yResolution);
        EXPECT_EQ(a.decodeGamma, b.decodeGamma);
        const MpcdiFileset &fa = d.filesets[i], &fb = e.filesets[i];
        EXPECT_EQ(fa.warp->map.values.size(), fb.warp->map.values.size());
        for (size_t k = 0; k < fa.warp->map.values.size(); ++k) {
            if (!std::isnan(fa.warp->map.values[k])) {
                ASSERT_EQ(fa.warp->map.values[k], fb.warp->map.values[k]);
            }
        }
        ASSERT_EQ(fa.alpha->values.size(), fb.alpha->values.size());
        for (size_t k = 0; k < fa.alpha->values.size(); ++k)
            ASSERT_NEAR(fa.alpha->values[k], fb.alpha->values[k], 1e-5) << k;
        for (size_t k = 0; k < fa.beta->values.size(); ++k)
            ASSERT_NEAR(fa.beta->values[k], fb.beta->values[k], 1e-7);
        EXPECT_EQ(fa.alpha->bitDepth, fb.alpha->bitDepth);
    }
}

TEST(Mpcdi, ThreeDimensionalProfilesRoundTrip) {
    // SGCT's 3d file, repaired where it breaks the standard, then an a3 and an sl variant
    // with a coordinate frame and a distortion map: all write conformant and read back.
    MpcdiReadOptions lenient;
    lenient.strict = false;
    lenient.pfmRowOrder = RowOrder::TopToBottom;
    MpcdiDocument d = readMpcdi(kFixtures / "sgct_correction_mesh.mpcdi", lenient);
    d.colorLevel = 1;
    MpcdiMap alpha;
    alpha.path = "surface1_alpha.png";
    alpha.bitDepth = 8, alpha.gammaEmbedded = 2.2, alpha.width = 64, alpha.height = 67;
    alpha.values.assign(size_t(64 * 67), 1.0f);
    d.filesets[0].alpha = alpha;
    for (const char* profile : {"3d", "a3", "sl"}) {
        MpcdiDocument p = d;
        p.profile = profile;
        if (std::string(profile) != "3d") {
            p.buffers[0].regions[0].coordinateFrame = {{"posx", 1},   {"posy", 2},   {"posz", 3},
                                                       {"yawx", 0.5}, {"yawy", 0},   {"yawz", 0},
                                                       {"pitchx", 0}, {"pitchy", 1}, {"pitchz", 0},
                                                       {"rollx", 0},  {"rolly", 0},  {"rollz", 1}};
            MpcdiWarp distortion;
            distortion.path = "surface1_distortion.pfm";
            distortion.map.width = 3, distortion.map.height = 2, distortion.map.channels = 3;
            distortion.map.values = {0, 0, 0, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0.5f, 1, 0, 1, 1, 0};
            p.filesets[0].distortion = distortion;
        }
        const auto file = scratch(std::string("profile-") + profile + ".mpcdi");
        writeMpcdi(file, p);
        MpcdiReadOptions strict;
        strict.pfmRowOrder = RowOrder::BottomToTop; // ours: netpbm's order
        const MpcdiDocument back = readMpcdi(file, strict);
        EXPECT_EQ(back.profile, profile);
        const MpcdiRegion& r = back.buffers[0].regions[0];
        ASSERT_EQ(r.frustum.size(), 7u);
        EXPECT_EQ(r.frustum[1].first, "pitch");
        EXPECT_NEAR(r.frustum[1].second, 27.327616, 1e-6);
        EXPECT_EQ(r.coordinateFrame.size(), std::string(profile) == "3d" ? 0u : 12u);
        const MpcdiFileset& fs = back.filesets[0];
        ASSERT_TRUE(fs.warp);
        for (size_t k = 0; k < fs.warp->map.values.size(); ++k) {
            const float a = d.filesets[0].warp->map.values[k], b = fs.warp->map.values[k];
            if (!std::isnan(a)) {
                ASSERT_EQ(a, b) << k;
            }
        }
        if (std::string(profile) != "3d") {
            ASSERT_TRUE(fs.distortion);
            EXPECT_EQ(fs.distortion->map.values, p.filesets[0].distortion->map.values);
        }
    }
}

TEST(Mpcdi, BadFilesGiveClearErrors) {
    const std::string notZip =
        errorOf([&] { readMpcdi(kFixtures / "tide_configuration_2x2.json"); });
    EXPECT_NE(notZip.find("tide_configuration_2x2.json: not a zip archive"), std::string::npos)
        << notZip;

    ZipWriter noXml;
    noXml.add("readme.txt", {'h', 'i'});
    noXml.write(scratch("no-xml.mpcdi"));
    EXPECT_NE(errorOf([&] {
                  readMpcdi(scratch("no-xml.mpcdi"));
              }).find("without mpcdi.xml: not an MPCDI file"),
              std::string::npos);

    // A good document whose warp is cut short, and one whose alpha map is the wrong shape.
    const MpcdiDocument good = readMpcdi(kFixtures / "synthetic_2x2_tabletop.mpcdi");
    {
        ZipReader zip(readFileBytes(kFixtures / "synthetic_2x2_tabletop.mpcdi"), "fixture");
        ZipWriter w;
        for (const auto& name : zip.names()) {
            auto bytes = zip.read(name);
            if (name == "proj_r0c1_warp.pfm")
                bytes.resize(bytes.size() / 2);
            w.add(name, std::move(bytes));
        }
        w.write(scratch("truncated.mpcdi"));
    }
    const std::string truncated = errorOf([&] { readMpcdi(scratch("truncated.mpcdi")); });
    EXPECT_NE(truncated.find("truncated.mpcdi:proj_r0c1_warp.pfm: PFM truncated"),
              std::string::npos)
        << truncated;
    MpcdiDocument wrong = good;
    wrong.filesets[2].alpha->width = 100, wrong.filesets[2].alpha->height = 20;
    wrong.filesets[2].alpha->values.assign(2000, 1.0f);
    writeMpcdi(scratch("wrong-size.mpcdi"), wrong);
    const std::string size = errorOf([&] { readMpcdi(scratch("wrong-size.mpcdi")); });
    EXPECT_NE(size.find("alpha map \"proj_r1c0_alpha.png\" is 100x20, which does not fit region "
                        "\"proj_r1c0\" of 1600x1200"),
              std::string::npos)
        << size;

    MpcdiDocument flat = good;
    flat.filesets[3].warp->map.channels = 1;
    flat.filesets[3].warp->map.values.resize(size_t(17 * 13));
    writeMpcdi(scratch("one-channel-warp.mpcdi"), flat);
    MpcdiReadOptions lenient;
    lenient.strict = false;
    const std::string channels =
        errorOf([&] { readMpcdi(scratch("one-channel-warp.mpcdi"), lenient); });
    EXPECT_NE(channels.find("one-channel-warp.mpcdi:proj_r1c1_warp.pfm: a warp has three channels "
                            "(PF); this one has one (Pf)"),
              std::string::npos)
        << channels;

    const std::string xml = "<MPCDI profile='4d' geometry='9' version='3'><display/></MPCDI>";
    const std::string many = errorOf([&] {
        MpcdiDocument x = parseMpcdiXml(
            std::span(reinterpret_cast<const uint8_t*>(xml.data()), xml.size()), "x.xml", true);
        throwIfProblems("x.xml", x.violations);
    });
    EXPECT_NE(many.find("profile \"4d\""), std::string::npos) << many;
    EXPECT_NE(many.find("geometry level \"9\""), std::string::npos);
    EXPECT_NE(many.find("no <files>"), std::string::npos);
    EXPECT_NE(many.find("has no <buffer>"), std::string::npos);
}

TEST(Response, GammaAndTablesInvert) {
    const Response g = Response::gamma(2.2);
    for (double s = 0; s <= 1; s += 0.1)
        EXPECT_NEAR(g.encode(g.decode(s, 0), 0), s, 1e-12);
    const Response t = Response::table({std::vector<double>{0.01, 0.1, 0.3, 0.6, 1.0},
                                        {0, 0.2, 0.4, 0.7, 1.0},
                                        {0, 0.25, 0.5, 0.75, 1}},
                                       "lut");
    EXPECT_DOUBLE_EQ(t.decode(0, 0), 0); // black is beta's job: the table starts at 0
    EXPECT_NEAR(t.decode(0.5, 2), 0.5, 1e-12);
    for (double l = 0; l <= 1; l += 0.05)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(t.decode(t.encode(l, c), c), l, 1e-9);
    const std::string bad = errorOf([] {
        Response::table({std::vector<double>{0, 0.5, 0.4}, {0}, {0, 1}}, "bad.json");
    });
    EXPECT_NE(bad.find("bad.json: 2 problem"), std::string::npos) << bad;
    EXPECT_NE(bad.find("red: light must increase"), std::string::npos);
}
