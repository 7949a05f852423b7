// The descriptor parser, report decoder, frame assembler and contact tracker on descriptors
// written here item by item, for the cases the fixtures do not have: push/pop, usages repeated
// past their list, fingers without collections, signed and null values, serial reporting,
// devices where not-seen means up, palms, lost releases, scan time wrap-around, bad bytes.
#include "core/error.h"
#include "input/hid_frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace npr::input;

/// Writes descriptor items (HID 1.11 short items).
struct Items {
    std::vector<uint8_t> b;
    Items& item(int type, int tag, int64_t v, bool isSigned = false) {
        int size = 0;
        if (v != 0 || tag == 0x8 /* report id never empty */) {
            if (isSigned ? (v >= -128 && v <= 127) : (v >= 0 && v <= 0xff))
                size = 1;
            else if (isSigned ? (v >= -32768 && v <= 32767) : (v >= 0 && v <= 0xffff))
                size = 2;
            else
                size = 4;
        }
        b.push_back(uint8_t(tag << 4 | type << 2 | (size == 4 ? 3 : size)));
        for (int i = 0; i < size; ++i)
            b.push_back(uint8_t(uint64_t(v) >> (8 * i)));
        return *this;
    }
    Items& page(int p) { return item(1, 0x0, p); }
    Items& use(int u) { return item(2, 0x0, u); }
    Items& useMin(int u) { return item(2, 0x1, u); }
    Items& useMax(int u) { return item(2, 0x2, u); }
    Items& lmin(int64_t v) { return item(1, 0x1, v, true); }
    Items& lmax(int64_t v) { return item(1, 0x2, v, v < 0); }
    Items& size(int v) { return item(1, 0x7, v); }
    Items& count(int v) { return item(1, 0x9, v); }
    Items& id(int v) { return item(1, 0x8, v); }
    Items& push() { return item(1, 0xa, 0); }
    Items& pop() { return item(1, 0xb, 0); }
    Items& input(int flags = 0x02) { return item(0, 0x8, flags); }
    Items& feature(int flags = 0x02) { return item(0, 0xb, flags); }
    Items& collection(int kind) { return item(0, 0xa, kind); }
    Items& end() { return item(0, 0xc, 0); }
};

struct TouchOptions {
    int slots = 2;
    bool fingerCollections = true, fingerUsage = true, contactCount = true, scanTime = false,
         confidence = false, nullState = false;
    int scanBits = 16;
};

/// A Windows-style touch screen: report 1 with `slots` fingers of Tip Switch, [Confidence],
/// Contact Id (8 bits), X and Y (16 bits, 0..1000), then [Scan Time], [Contact Count].
std::vector<uint8_t> touchScreen(const TouchOptions& o) {
    Items d;
    d.page(0x0d).use(0x04).collection(1).id(1);
    for (int s = 0; s < o.slots; ++s) {
        if (o.fingerCollections) {
            if (o.fingerUsage)
                d.use(0x22);
            d.collection(2);
        }
        d.page(0x0d).lmin(0).lmax(1).size(1).count(1).use(0x42).input();
        if (o.confidence)
            d.use(0x47).input();
        d.count(o.confidence ? 6 : 7).input(0x03); // padding
        d.size(8).count(1).lmax(255).use(0x51).input();
        d.page(0x01)
            .size(16)
            .lmax(1000)
            .use(0x30)
            .input(o.nullState ? 0x42 : 0x02)
            .use(0x31)
            .input(o.nullState ? 0x42 : 0x02);
        if (o.fingerCollections)
            d.end();
    }
    d.page(0x0d);
    if (o.scanTime)
        d.size(o.scanBits).lmin(0).lmax(o.scanBits == 16 ? 65535 : 255).count(1).use(0x56).input();
    if (o.contactCount)
        d.size(8).lmin(0).lmax(o.slots * 4).count(1).use(0x54).input();
    d.size(8).lmax(o.slots * 4).count(1).id(2).use(0x55).feature();
    d.end();
    return d.b;
}

struct Slot {
    bool tip;
    uint8_t id;
    uint16_t x, y;
    bool confidence = true;
};

std::vector<uint8_t> touchReport(const TouchOptions& o, const std::vector<Slot>& slots,
                                 int contactCount, int scanTime = 0) {
    std::vector<uint8_t> r{1};
    for (int s = 0; s < o.slots; ++s) {
        const Slot v = size_t(s) < slots.size() ? slots[size_t(s)] : Slot{false, 0, 0, 0};
        r.push_back(uint8_t((v.tip ? 1 : 0) | (o.confidence && v.confidence ? 2 : 0)));
        r.push_back(v.id);
        r.push_back(uint8_t(v.x)), r.push_back(uint8_t(v.x >> 8));
        r.push_back(uint8_t(v.y)), r.push_back(uint8_t(v.y >> 8));
    }
    if (o.scanTime) {
        r.push_back(uint8_t(scanTime));
        if (o.scanBits == 16)
            r.push_back(uint8_t(scanTime >> 8));
    }
    if (o.contactCount)
        r.push_back(uint8_t(contactCount));
    return r;
}

/// Feeds reports through decoder, assembler and tracker; every frame with contacts.
/// states(): a token per frame of device id and d/m/u per contact ("1d2d 2m1u 2u ").
struct Pipeline {
    HidDescriptor d;
    TouchLayout layout;
    FrameAssembler assembler;
    ContactTracker tracker;
    std::vector<TouchFrame> frames;
    Pipeline(const std::vector<uint8_t>& bytes, TrackerOptions options = {})
        : d(parseHidDescriptor(bytes, "test")), layout(findTouchLayout(d, "test")),
          assembler(layout), tracker(layout, options) {}
    void feed(const std::vector<uint8_t>& report, double t) {
        RawReport r;
        std::string error;
        ASSERT_TRUE(decodeTouchReport(d, layout, report, r, error)) << error;
        assembler.add(r, t, [&](const AssembledFrame& f) { deliver(f); });
    }
    void deliver(const AssembledFrame& f) {
        TouchFrame out;
        tracker.update(f, out);
        if (!out.contacts.empty())
            frames.push_back(out);
    }
    void flush() {
        assembler.flush([&](const AssembledFrame& f) { deliver(f); });
    }
    std::string states() const {
        std::string s;
        for (const TouchFrame& f : frames) {
            for (const TouchContact& c : f.contacts)
                s += std::to_string(c.deviceId) + toString(c.state)[0];
            s += ' ';
        }
        return s;
    }
};

TEST(HidDescriptor, PushPopRestoresTheGlobalState) {
    Items d;
    d.page(0x01).use(0x02).collection(1).id(3).lmin(0).lmax(100).size(8).count(1);
    d.push().lmin(-50).lmax(50).size(16).use(0x30).input().pop();
    d.use(0x31).input().end();
    const HidDescriptor h = parseHidDescriptor(d.b, "test");
    ASSERT_EQ(h.fields.size(), 2u);
    EXPECT_EQ(h.fields[0].logicalMin, -50);
    EXPECT_EQ(h.fields[0].bitSize, 16);
    EXPECT_TRUE(h.fields[0].isSigned());
    EXPECT_EQ(h.fields[1].logicalMin, 0);
    EXPECT_EQ(h.fields[1].logicalMax, 100);
    EXPECT_EQ(h.fields[1].bitSize, 8);
    EXPECT_EQ(h.fields[1].bitOffset, 16u);
    EXPECT_EQ(h.fields[1].reportId, 3); // the report id is global state too, kept over the pop
}

TEST(HidDescriptor, TheLastUsageStandsForTheRestOfTheCount) {
    Items d;
    d.page(0x01)
        .use(0x01)
        .collection(1)
        .use(0x30)
        .use(0x31)
        .lmin(0)
        .lmax(10)
        .size(4)
        .count(4)
        .input()
        .end();
    const HidDescriptor h = parseHidDescriptor(d.b, "test");
    ASSERT_EQ(h.fields.size(), 4u);
    EXPECT_EQ(h.fields[0].usage, usages::kX);
    EXPECT_EQ(h.fields[1].usage, usages::kY);
    EXPECT_EQ(h.fields[2].usage, usages::kY);
    EXPECT_EQ(h.fields[3].usage, usages::kY);
    EXPECT_EQ(h.fields[3].bitOffset, 12u);
    EXPECT_FALSE(h.usesReportIds);
}

TEST(HidDescriptor, UsageRangesAndAPageGivenAfterTheUsage) {
    Items d;
    d.page(0x09)
        .useMin(1)
        .useMax(3)
        .lmin(0)
        .lmax(1)
        .size(1)
        .count(3)
        .collection(1)
        .end(); // a collection eats its usages
    d.page(0x09).useMin(1).useMax(3).count(3).input();
    d.use(0x30).page(0x01).size(8).count(1).input(); // "Usage (X), Usage Page (Generic Desktop)"
    const HidDescriptor h = parseHidDescriptor(d.b, "test");
    ASSERT_EQ(h.fields.size(), 4u);
    EXPECT_EQ(h.fields[0].usage, usage(0x09, 1));
    EXPECT_EQ(h.fields[2].usage, usage(0x09, 3));
    EXPECT_EQ(h.fields[3].usage, usages::kX);
}

TEST(HidDescriptor, LogicalMaximaAreUnsignedUnlessTheMinimumIsNegative) {
    Items d;
    d.page(0x01).use(0x01).collection(1);
    d.lmin(0).item(1, 0x2, 0xff).size(8).count(1).use(0x30).input(); // 0..255
    d.lmin(-1).item(1, 0x2, 0xff).use(0x31).input();                 // -1..-1 (0xff signed)
    d.lmin(-127).lmax(127).use(0x38).input().end();
    const HidDescriptor h = parseHidDescriptor(d.b, "test");
    EXPECT_EQ(h.fields[0].logicalMax, 255);
    EXPECT_EQ(h.fields[1].logicalMax, -1);
    const std::vector<uint8_t> data{0xff, 0xff, 0x81};
    EXPECT_EQ(extractField(h.fields[0], data), 255);
    EXPECT_EQ(extractField(h.fields[2], data), -127);
}

TEST(HidDescriptor, BadBytesAreNamedWithTheirOffset) {
    const auto message = [](const std::vector<uint8_t>& b) {
        try {
            parseHidDescriptor(b, "dev.txt");
        } catch (const npr::InputError& e) {
            return std::string(e.what());
        }
        return std::string("parsed");
    };
    EXPECT_NE(message({0x05, 0x0d, 0x26, 0xff})
                  .find("dev.txt: report descriptor byte 2: item 0x26 needs 2 data byte(s)"),
              std::string::npos);
    EXPECT_NE(message({0xb4}).find("Pop without a Push"), std::string::npos);
    EXPECT_NE(message({0xc0}).find("End Collection without a Collection"), std::string::npos);
    EXPECT_NE(message({0xa1, 0x01}).find("1 collection(s) not closed"), std::string::npos);
    EXPECT_NE(message({0x85, 0x00}).find("Report ID 0"), std::string::npos);
    EXPECT_NE(message({}).find("empty"), std::string::npos);
    EXPECT_NE(message({0x75, 0x08, 0x96, 0xff, 0x7f, 0x81, 0x02})
                  .find("input report 0 grows past 4096 bytes"),
              std::string::npos);
    EXPECT_NE(
        message({0x75, 0x08, 0x95, 0x01, 0x05, 0x01, 0x09, 0x01, 0xa1, 0x01, 0x81, 0x02, 0xc0})
            .find("parsed"),
        std::string::npos);
    // Not a digitizer: a clear word, not a crash.
    const std::vector<uint8_t> mouseBytes{0x05, 0x01, 0x09, 0x02, 0xa1, 0x01, 0x09, 0x30,
                                          0x75, 0x08, 0x95, 0x01, 0x81, 0x06, 0xc0};
    const HidDescriptor mouse = parseHidDescriptor(mouseBytes, "mouse");
    EXPECT_THROW(findTouchLayout(mouse, "mouse"), npr::InputError);
}

TEST(HidTouch, FingersWithoutCollectionsOrUsages) {
    for (const bool collections : {true, false}) {
        TouchOptions o;
        o.slots = 3, o.fingerCollections = collections, o.fingerUsage = false;
        const HidDescriptor d = parseHidDescriptor(touchScreen(o), "test");
        const TouchLayout t = findTouchLayout(d, "test");
        ASSERT_EQ(t.slotsPerReport(), 3u) << collections;
        EXPECT_EQ(d.fields[size_t(t.reports[0].slots[2].x)].bitOffset, 2 * 48u + 16u);
        RawReport r;
        std::string error;
        ASSERT_TRUE(decodeTouchReport(
            d, t, touchReport(o, {{true, 4, 10, 20}, {true, 7, 300, 400}, {false, 0, 0, 0}}, 2), r,
            error));
        EXPECT_EQ(r.contactCount, 2);
        EXPECT_EQ(r.slots[1].id, 7u);
        EXPECT_EQ(r.slots[1].x, 300);
        EXPECT_EQ(r.slots[1].y, 400);
        std::vector<uint8_t> short_ = touchReport(o, {}, 0);
        short_.pop_back();
        EXPECT_FALSE(decodeTouchReport(d, t, short_, r, error));
        EXPECT_NE(error.find("descriptor says"), std::string::npos);
    }
}

TEST(HidFrames, HybridFramesAcrossReportsAndRepeatedCounts) {
    TouchOptions o;
    o.slots = 2, o.scanTime = true;
    Pipeline p(touchScreen(o));
    // Three contacts in two reports; the second repeats the count (some firmware) with the same
    // scan time.
    p.feed(touchReport(o, {{true, 1, 10, 10}, {true, 2, 20, 20}}, 3, 100), 0.0);
    EXPECT_TRUE(p.frames.empty());
    p.feed(touchReport(o, {{true, 3, 30, 30}}, 3, 100), 0.001);
    ASSERT_EQ(p.frames.size(), 1u);
    EXPECT_EQ(p.frames[0].contacts.size(), 3u);
    // A lost continuation: the next frame's first report completes the old frame as it is.
    p.feed(touchReport(o, {{true, 1, 11, 11}, {true, 2, 21, 21}}, 3, 180), 0.008);
    p.feed(touchReport(o, {{true, 1, 12, 12}, {true, 2, 22, 22}}, 2, 260), 0.016);
    EXPECT_EQ(p.states(), "1d2d3d 1m2m3u 1m2m "); // the frame that lost its continuation lifts 3
}

TEST(HidFrames, SerialReportingWithoutContactCount) {
    TouchOptions o;
    o.slots = 1, o.contactCount = false, o.scanTime = true;
    Pipeline p(touchScreen(o));
    // One contact a report; a frame is every report of one scan time.
    p.feed(touchReport(o, {{true, 1, 10, 10}}, 0, 100), 0.000);
    p.feed(touchReport(o, {{true, 2, 20, 20}}, 0, 100), 0.001);
    p.feed(touchReport(o, {{true, 1, 11, 11}}, 0, 180), 0.008);
    p.feed(touchReport(o, {{false, 2, 20, 20}}, 0, 180), 0.009);
    p.flush();
    EXPECT_EQ(p.states(), "1d2d 1m2u ");
    // Without a count, not being in a frame says nothing: 1 stays down until its timeout.
    EXPECT_EQ(p.tracker.active(), 1u);
    TouchFrame out;
    EXPECT_FALSE(p.tracker.expire(0.2, out));
    EXPECT_TRUE(p.tracker.expire(0.6, out));
    ASSERT_EQ(out.contacts.size(), 1u);
    EXPECT_EQ(out.contacts[0].state, ContactState::Up);
    EXPECT_EQ(out.contacts[0].deviceId, 1u);
}

TEST(HidFrames, SerialWithoutScanTimeEndsAFrameAtARepeatedId) {
    TouchOptions o;
    o.slots = 1, o.contactCount = false;
    Pipeline p(touchScreen(o));
    p.feed(touchReport(o, {{true, 1, 10, 10}}, 0), 0.000);
    p.feed(touchReport(o, {{true, 2, 20, 20}}, 0), 0.001);
    p.feed(touchReport(o, {{true, 1, 11, 11}}, 0), 0.008);
    p.flush();
    EXPECT_EQ(p.states(), "1d2d 1m ");
}

TEST(HidFrames, NotSeenMeansUpWithAContactCount) {
    TouchOptions o;
    Pipeline p(touchScreen(o));
    p.feed(touchReport(o, {{true, 1, 10, 10}, {true, 2, 20, 20}}, 2), 0.000);
    p.feed(touchReport(o, {{true, 2, 21, 21}}, 1), 0.008); // 1 left without a Tip Switch 0
    p.feed(touchReport(o, {}, 0), 0.016);                  // and then everyone
    EXPECT_EQ(p.states(), "1d2d 2m1u 2u ");
    // Told otherwise, the tracker waits for the timeout instead.
    TrackerOptions keep;
    keep.notSeenMeansUp = 0;
    Pipeline q(touchScreen(o), keep);
    q.feed(touchReport(o, {{true, 1, 10, 10}, {true, 2, 20, 20}}, 2), 0.000);
    q.feed(touchReport(o, {{true, 2, 21, 21}}, 1), 0.008);
    EXPECT_EQ(q.states(), "1d2d 2m ");
}

TEST(HidFrames, PalmsAreDroppedByConfidence) {
    TouchOptions o;
    o.confidence = true;
    Pipeline p(touchScreen(o));
    p.feed(touchReport(o, {{true, 1, 10, 10}, {true, 2, 500, 500, false}}, 2),
           0.000); // 2 is a palm from the start
    p.feed(touchReport(o, {{true, 1, 11, 11, false}, {true, 2, 501, 501, false}}, 2),
           0.008); // 1 becomes one
    EXPECT_EQ(p.states(), "1d 1u ");
    TrackerOptions keep;
    keep.dropPalms = false;
    Pipeline q(touchScreen(o), keep);
    q.feed(touchReport(o, {{true, 2, 500, 500, false}}, 1), 0.000);
    ASSERT_EQ(q.frames.size(), 1u);
    EXPECT_FALSE(q.frames[0].contacts[0].confidence);
}

TEST(HidFrames, NullPositionsKeepTheLastPlace) {
    TouchOptions o;
    o.nullState = true;
    Pipeline p(touchScreen(o));
    p.feed(touchReport(o, {{true, 1, 100, 200}}, 1), 0.000);
    p.feed(touchReport(o, {{true, 1, 0xffff, 0xffff}}, 1), 0.008); // out of 0..1000: null
    p.feed(touchReport(o, {{true, 2, 0xffff, 0xffff}}, 1),
           0.016); // a new touch with no place yet: not down
    ASSERT_EQ(p.frames.size(), 3u);
    EXPECT_EQ(p.frames[1].contacts[0].x, 100);
    EXPECT_FLOAT_EQ(p.frames[1].contacts[0].ny, 0.2f);
    EXPECT_EQ(p.states(), "1d 1m 1u ");
}

TEST(HidFrames, ScanTimeWrapsAround) {
    TouchOptions o;
    o.scanTime = true, o.scanBits = 8; // wraps at 256 (25.6 ms)
    const HidDescriptor d = parseHidDescriptor(touchScreen(o), "test");
    const TouchLayout t = findTouchLayout(d, "test");
    FrameAssembler a(t);
    std::vector<double> device;
    RawReport r;
    std::string error;
    int scan = 0;
    for (int i = 0; i < 10; ++i, scan = (scan + 80) % 256) {
        ASSERT_TRUE(decodeTouchReport(d, t, touchReport(o, {{true, 1, 1, 1}}, 1, scan), r, error));
        a.add(r, i * 0.008, [&](const AssembledFrame& f) { device.push_back(f.deviceSeconds); });
    }
    ASSERT_EQ(device.size(), 10u);
    for (size_t i = 0; i < device.size(); ++i)
        EXPECT_NEAR(device[i], double(i) * 0.008, 1e-9);
}

TEST(HidFrames, OneEuroFilterSmoothsJitterAndFollowsMotion) {
    OneEuroFilter f{1.0, 10.0, 1.0}; // positions 0..1, so beta is per (sensor width per second)
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 0.002);
    double rawVar = 0, filteredVar = 0;
    for (int i = 0; i < 200; ++i) {
        const double v = 0.5 + noise(rng);
        const double out = f.filter(v, i * 0.008);
        if (i > 20)
            rawVar += (v - 0.5) * (v - 0.5), filteredVar += (out - 0.5) * (out - 0.5);
    }
    EXPECT_LT(filteredVar, rawVar / 4);
    // A fast move: the filter catches up within a few frames (beta opens the cutoff).
    double out = 0;
    for (int i = 200; i < 215; ++i)
        out = f.filter(0.5 + (i - 199) * 0.02, i * 0.008);
    EXPECT_NEAR(out, 0.5 + 15 * 0.02, 0.03);
}

TEST(HidFrames, ADeviceThatClaimsTooManyContactsCannotGrowAFrameForever) {
    TouchOptions o;
    o.slots = 2;
    Pipeline p(touchScreen(o));
    // A count of 8 (the descriptor allows it) and then only continuations: 4 reports finish it.
    p.feed(touchReport(o, {{true, 1, 1, 1}, {true, 2, 2, 2}}, 8), 0.0);
    for (int i = 0; i < 3; ++i)
        p.feed(
            touchReport(o, {{true, uint8_t(3 + 2 * i), 3, 3}, {true, uint8_t(4 + 2 * i), 4, 4}}, 0),
            0.001);
    ASSERT_EQ(p.frames.size(), 1u);
    EXPECT_EQ(p.frames[0].contacts.size(), 8u);
    // Serial reports with a new id each time and no scan time: a frame stops at 256 contacts.
    TouchOptions serial;
    serial.slots = 1, serial.contactCount = false;
    Pipeline q(touchScreen(serial));
    for (int i = 0; i < 600; ++i)
        q.feed(touchReport(serial, {{true, uint8_t(1 + i % 255), uint16_t(i), 1}}, 0), 0.0001 * i);
    for (const TouchFrame& f : q.frames)
        EXPECT_LE(f.contacts.size(), 256u);
}

} // namespace
