// Real digitizers' descriptors (the kernel's HID selftests) against our parser, and the
// replay of each synthetic recording against the values hid-tools decoded into its comments.
#include "core/error.h"
#include "input/hid_source.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace {

using namespace npr::input;
namespace fs = std::filesystem;

const fs::path kDir = fs::path(NPR_SOURCE_DIR) / "tests/data/fixtures/hid";
const char* const kDevices[] = {"3m_0596_0506", "egalax_0eef_790a", "elo_04e7_0080",
                                "ilitek_222a_001c"};

std::vector<std::string> lines(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);)
        out.push_back(l);
    return out;
}

const HidField* firstField(const HidDescriptor& d, ReportType type, uint8_t id,
                           const std::string& name) {
    for (const HidField& f : d.fields)
        if (f.type == type && f.reportId == id && usageName(f.usage) == name)
            return &f;
    return nullptr;
}

class Fixture : public ::testing::TestWithParam<const char*> {};

// The header's summary was computed by an independent walker: every report size and every
// field it lists (offset, size, logical and physical range, unit, exponent) must match.
TEST_P(Fixture, DescriptorMatchesTheIndependentSummary) {
    const fs::path file = kDir / (std::string(GetParam()) + ".txt");
    const HidDescriptor d = parseHidDescriptor(readDescriptorFile(file.string()), file.string());
    // Parsed with sscanf: std::regex trips GCC 12's maybe-uninitialized warning under the
    // sanitizers' -O1.
    ReportType type = ReportType::Input;
    int id = -1;
    int reports = 0, fields = 0;
    for (const std::string& l : lines(file)) {
        char kind[16] = {};
        int reportId = 0;
        unsigned bytes = 0;
        const size_t colon = l.find("): ");
        if (std::sscanf(l.c_str(), "#   %15s report id %d (app", kind, &reportId) == 2 &&
            colon != std::string::npos &&
            std::sscanf(l.c_str() + colon + 3, "%u bytes", &bytes) == 1) {
            const std::string k = kind;
            type = k == "Input"    ? ReportType::Input
                   : k == "Output" ? ReportType::Output
                                   : ReportType::Feature;
            id = reportId;
            const HidReport* r = d.report(type, uint8_t(id));
            ASSERT_NE(r, nullptr) << l;
            EXPECT_EQ(r->bytes(d.usesReportIds), bytes) << l;
            ++reports;
            continue;
        }
        const size_t at = l.find(": bit offset ");
        if (l.rfind("#      ", 0) != 0 || at == std::string::npos)
            continue;
        const std::string name = l.substr(7, at - 7);
        unsigned offset = 0, size = 0, unit = 0;
        long long lmin = 0, lmax = 0, pmin = 0, pmax = 0;
        int exponent = 0;
        const int n = std::sscanf(
            l.c_str() + at + 2,
            "bit offset %u size %u logical %lld..%lld physical %lld..%lld unit 0x%x exp %d",
            &offset, &size, &lmin, &lmax, &pmin, &pmax, &unit, &exponent);
        ASSERT_GE(n, 4) << l;
        ASSERT_GE(id, 0);
        const HidField* f = firstField(d, type, uint8_t(id), name);
        ASSERT_NE(f, nullptr) << l;
        EXPECT_EQ(f->bitOffset, offset) << l;
        EXPECT_EQ(f->bitSize, size) << l;
        EXPECT_EQ(f->logicalMin, lmin) << l;
        EXPECT_EQ(f->logicalMax, lmax) << l;
        if (n == 8) {
            EXPECT_EQ(f->physicalMin, pmin) << l;
            EXPECT_EQ(f->physicalMax, pmax) << l;
            EXPECT_EQ(f->unit, unit) << l;
            EXPECT_EQ(f->unitExponent, exponent) << l;
        }
        ++fields;
    }
    EXPECT_GE(reports, 1);
    EXPECT_GE(fields, 4);
}

// One report's values as hid-tools printed them: report-level fields, then the slots (a slot
// ends where a field name comes round again).
struct Decoded {
    std::map<std::string, int64_t> report;
    std::vector<std::map<std::string, int64_t>> slots;
};

Decoded parseDecoded(const std::string& line) {
    Decoded d;
    std::string text = line.substr(line.find("hid-tools:") + 10);
    if (auto slash = text.find(" / ");
        slash != std::string::npos && text.find("ReportID") != std::string::npos)
        text = text.substr(slash + 3);
    std::stringstream in(text);
    std::map<std::string, int64_t> slot;
    for (std::string token; std::getline(in, token, '|');) {
        const auto colon = token.find(':');
        if (colon == std::string::npos)
            continue;
        std::string name = token.substr(0, colon);
        name.erase(0, name.find_first_not_of(' '));
        name.erase(name.find_last_not_of(' ') + 1);
        const int64_t value = std::stoll(token.substr(colon + 1)); // "1 , 1": the first
        if (name == "Contact Count" || name == "Scan Time") {
            d.report[name] = value;
            continue;
        }
        if (slot.count(name))
            d.slots.push_back(slot), slot.clear();
        slot[name] = value;
    }
    if (!slot.empty())
        d.slots.push_back(slot);
    return d;
}

struct Expected {
    uint32_t deviceId;
    int64_t x, y;
    std::string state;
};

TEST_P(Fixture, ReplayYieldsTheDecodedContacts) {
    const fs::path file = kDir / (std::string(GetParam()) + ".synthetic.hid");
    const HidRecording rec = readHidRecording(file.string());
    const HidDescriptor d = parseHidDescriptor(rec.descriptor, file.string());
    const TouchLayout layout = findTouchLayout(d, file.string());
    // Field by field: every value hid-tools decoded.
    std::vector<Decoded> decoded;
    for (const std::string& l : lines(file))
        if (l.find("decoded by hid-tools:") != std::string::npos)
            decoded.push_back(parseDecoded(l));
    ASSERT_EQ(decoded.size(), rec.events.size());
    RawReport r;
    std::string error;
    for (size_t e = 0; e < rec.events.size(); ++e) {
        ASSERT_TRUE(decodeTouchReport(d, layout, rec.report(rec.events[e]), r, error)) << error;
        const Decoded& want = decoded[e];
        if (want.report.count("Contact Count")) {
            EXPECT_EQ(r.contactCount, want.report.at("Contact Count")) << "report " << e;
        }
        if (want.report.count("Scan Time")) {
            EXPECT_EQ(r.scanTime, want.report.at("Scan Time")) << "report " << e;
        }
        ASSERT_EQ(r.slots.size(), want.slots.size()) << "report " << e;
        for (size_t s = 0; s < r.slots.size(); ++s) {
            const auto& w = want.slots[s];
            const RawContact& c = r.slots[s];
            const auto check = [&](const char* name, int64_t got) {
                if (w.count(name)) {
                    EXPECT_EQ(got, w.at(name)) << name << " of slot " << s << " of report " << e;
                }
            };
            check("Tip Switch", c.tip), check("Contact Id", c.id), check("X", c.x), check("Y", c.y);
            if (c.hasInRange)
                check("In Range", c.inRange);
            if (c.hasConfidence)
                check("Confidence", c.confidence);
            if (c.width >= 0)
                check("Width", c.width);
            if (c.height >= 0)
                check("Height", c.height);
        }
    }
    // Frame by frame: the first Contact Count slots of a frame (across its reports) are its
    // contacts; a tip down is a down or a move, a tip up an up.
    std::vector<std::vector<Expected>> frames;
    std::map<uint32_t, bool> down;
    int64_t remaining = 0;
    for (const Decoded& want : decoded) {
        const int64_t count = want.report.at("Contact Count");
        if (remaining == 0)
            frames.emplace_back(), remaining = count;
        for (const auto& s : want.slots) {
            if (remaining == 0)
                break;
            --remaining;
            const uint32_t id = uint32_t(s.at("Contact Id"));
            const bool tip = s.at("Tip Switch") != 0;
            if (tip)
                frames.back().push_back({id, s.at("X"), s.at("Y"), down[id] ? "move" : "down"}),
                    down[id] = true;
            else if (down[id])
                frames.back().push_back({id, s.at("X"), s.at("Y"), "up"}), down[id] = false;
        }
    }
    ASSERT_GE(frames.size(), 8u);
    HidTouchReader reader(openReplay(rec, ReplayPace::Fast), {});
    std::vector<TouchFrame> got;
    while (reader.poll(10, [&](const TouchFrame& f) { got.push_back(f); })) {
    }
    ASSERT_EQ(got.size(), frames.size());
    std::map<uint32_t, uint32_t> stable; // device id -> our id while down
    std::set<uint32_t> used;
    for (size_t f = 0; f < frames.size(); ++f) {
        ASSERT_EQ(got[f].contacts.size(), frames[f].size()) << "frame " << f;
        for (size_t c = 0; c < frames[f].size(); ++c) {
            const TouchContact& g = got[f].contacts[c];
            const Expected& w = frames[f][c];
            EXPECT_EQ(g.deviceId, w.deviceId) << "frame " << f;
            EXPECT_EQ(int64_t(g.x), w.x) << "frame " << f;
            EXPECT_EQ(int64_t(g.y), w.y) << "frame " << f;
            EXPECT_STREQ(toString(g.state), w.state.c_str()) << "frame " << f;
            EXPECT_NEAR(g.nx, double(w.x - layout.xMin) / double(layout.xMax - layout.xMin), 1e-6);
            // Stable ids: the same for one touch, never reused for the next.
            if (w.state == "down") {
                EXPECT_TRUE(used.insert(g.id).second) << "id " << g.id << " reused";
                stable[w.deviceId] = g.id;
            } else {
                EXPECT_EQ(g.id, stable[w.deviceId]);
            }
        }
    }
    EXPECT_EQ(reader.rejected(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Devices, Fixture, ::testing::ValuesIn(kDevices));

TEST(HidFixtures, TheirTraps) {
    const auto layoutOf = [](const char* name) {
        const fs::path file = kDir / (std::string(name) + ".txt");
        const HidDescriptor d =
            parseHidDescriptor(readDescriptorFile(file.string()), file.string());
        return std::pair{d, findTouchLayout(d, file.string())};
    };
    { // 3M: six fingers a report; the Contact Id's logical maximum (1) is not a clamp.
        auto [d, t] = layoutOf("3m_0596_0506");
        EXPECT_EQ(t.slotsPerReport(), 6u);
        EXPECT_EQ(d.fields[size_t(t.reports[0].slots[0].contactId)].logicalMax, 1);
        EXPECT_LT(t.reports[0].scanTime, 0);
        EXPECT_GE(t.inputMode, 0);
    }
    { // eGalax: Contact Count first in the report, 32-bit Scan Time; the maximum is only a bound.
        auto [d, t] = layoutOf("egalax_0eef_790a");
        EXPECT_EQ(d.fields[size_t(t.reports[0].contactCount)].bitOffset, 0u);
        EXPECT_EQ(d.fields[size_t(t.contactCountMaximum)].logicalMax, 255);
        EXPECT_EQ(t.scanTimeModulo, 2147483648ull);
    }
    { // Elo: no report ids; a 16-bit scan time in 100 us units.
        auto [d, t] = layoutOf("elo_04e7_0080");
        EXPECT_FALSE(d.usesReportIds);
        EXPECT_EQ(t.reports[0].id, 0);
        EXPECT_EQ(t.scanTimeModulo, 65536u);
        EXPECT_DOUBLE_EQ(t.scanTimePerSecond, 10000.0);
    }
    { // ILITEK: ten fingers a report, X and Y with the Null State flag.
        auto [d, t] = layoutOf("ilitek_222a_001c");
        EXPECT_EQ(t.slotsPerReport(), 10u);
        EXPECT_TRUE(d.fields[size_t(t.reports[0].slots[0].x)].flags & kNullState);
        EXPECT_EQ(t.xMax, 7540);
        EXPECT_EQ(t.yMax, 4212);
    }
}

} // namespace
