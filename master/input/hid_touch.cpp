// The touch layout of a descriptor and the report decoder.
#include "input/hid_touch.h"

#include "core/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace npr::input {

const TouchReportLayout* TouchLayout::report(uint8_t id) const {
    for (const TouchReportLayout& r : reports)
        if (r.id == id)
            return &r;
    return nullptr;
}

namespace {

bool isTouchApplication(uint32_t u) {
    return u == usages::kTouchScreen || u == usages::kTouchPad;
}

/// The slot a field belongs to: the outermost collection below its application (a finger
/// collection, with or without a usage); the application itself when there are none.
int32_t slotCollection(const HidDescriptor& d, int32_t c) {
    while (c >= 0) {
        const HidCollection& k = d.collections[size_t(c)];
        if (k.kind == 1)
            return c;
        if (k.parent >= 0 && d.collections[size_t(k.parent)].kind == 1)
            return c;
        c = k.parent;
    }
    return -1;
}

int32_t applicationOf(const HidDescriptor& d, const HidField& f) {
    return f.collection < 0 ? -1 : d.collections[size_t(f.collection)].application;
}

int* slotMember(TouchSlotLayout& s, uint32_t u) {
    switch (u) {
    case usages::kTipSwitch:
        return &s.tip;
    case usages::kInRange:
        return &s.inRange;
    case usages::kConfidence:
        return &s.confidence;
    case usages::kContactId:
        return &s.contactId;
    case usages::kX:
        return &s.x;
    case usages::kY:
        return &s.y;
    case usages::kWidth:
        return &s.width;
    case usages::kHeight:
        return &s.height;
    case usages::kTipPressure:
        return &s.pressure;
    case usages::kAzimuth:
        return &s.azimuth;
    default:
        return nullptr;
    }
}

} // namespace

TouchLayout findTouchLayout(const HidDescriptor& d, const std::string& source) {
    TouchLayout layout;
    layout.usesReportIds = d.usesReportIds;
    for (const HidReport& r : d.reports) {
        if (r.type != ReportType::Input)
            continue;
        TouchReportLayout report;
        report.id = r.id;
        report.bytes = r.bytes(d.usesReportIds);
        int32_t current = -2;
        for (size_t i = 0; i < d.fields.size(); ++i) {
            const HidField& f = d.fields[i];
            if (f.type != ReportType::Input || f.reportId != r.id || f.constant() ||
                !(f.flags & kVariable))
                continue;
            const int32_t app = applicationOf(d, f);
            if (app < 0 || !isTouchApplication(d.collections[size_t(app)].usage))
                continue;
            if (layout.application == 0)
                layout.application = d.collections[size_t(app)].usage;
            if (f.usage == usages::kContactCount) {
                if (report.contactCount < 0)
                    report.contactCount = int(i);
                continue;
            }
            if (f.usage == usages::kScanTime) {
                if (report.scanTime < 0)
                    report.scanTime = int(i);
                continue;
            }
            TouchSlotLayout probe;
            if (!slotMember(probe, f.usage))
                continue;
            const int32_t c = slotCollection(d, f.collection);
            const bool sequential =
                c == app; // no finger collections: a repeated usage starts the next slot
            bool fresh = report.slots.empty() || (!sequential && c != current);
            if (!fresh && sequential && *slotMember(report.slots.back(), f.usage) >= 0)
                fresh = true;
            if (fresh)
                report.slots.emplace_back(), current = c;
            int& member = *slotMember(report.slots.back(), f.usage);
            if (member < 0)
                member = int(i); // a second field of the same usage in one finger: the first counts
        }
        std::erase_if(report.slots, [](const TouchSlotLayout& s) { return s.x < 0 || s.y < 0; });
        if (!report.slots.empty())
            layout.reports.push_back(std::move(report));
    }
    if (layout.reports.empty())
        throw InputError(source, "the descriptor has no touch screen or touch pad input report "
                                 "with X and Y (not a multitouch digitizer)");
    for (size_t i = 0; i < d.fields.size(); ++i) {
        const HidField& f = d.fields[i];
        if (f.type != ReportType::Feature)
            continue;
        if (f.usage == usages::kContactCountMaximum && layout.contactCountMaximum < 0)
            layout.contactCountMaximum = int(i);
        if (f.usage == usages::kInputMode && layout.inputMode < 0)
            layout.inputMode = int(i);
    }
    const TouchSlotLayout& s = layout.reports.front().slots.front();
    const HidField &fx = d.fields[size_t(s.x)], &fy = d.fields[size_t(s.y)];
    layout.xMin = fx.logicalMin,
    layout.xMax = fx.logicalMax > fx.logicalMin ? fx.logicalMax : fx.logicalMin + 1;
    layout.yMin = fy.logicalMin,
    layout.yMax = fy.logicalMax > fy.logicalMin ? fy.logicalMax : fy.logicalMin + 1;
    if (s.pressure >= 0)
        layout.pressureMax = std::max<int64_t>(d.fields[size_t(s.pressure)].logicalMax, 1);
    for (const TouchReportLayout& r : layout.reports) {
        if (r.scanTime < 0)
            continue;
        const HidField& f = d.fields[size_t(r.scanTime)];
        // The requirements specify 100 us units; a descriptor that says seconds with an
        // exponent is taken at its word.
        if (f.unit == 0x1001 && f.unitExponent < 0)
            layout.scanTimePerSecond = std::pow(10.0, -f.unitExponent);
        layout.scanTimeModulo = f.logicalMax > 0 ? uint64_t(f.logicalMax) + 1
                                                 : (uint64_t(1) << std::min<int>(f.bitSize, 63));
        break;
    }
    return layout;
}

int64_t extractField(const HidField& f, std::span<const uint8_t> data) {
    if (f.bitSize == 0 || f.bitSize > 32)
        return 0;
    const uint32_t first = f.bitOffset / 8, shift = f.bitOffset % 8;
    uint64_t v = 0;
    for (uint32_t i = 0; i < 5 && first + i < data.size() && i * 8 < shift + f.bitSize; ++i)
        v |= uint64_t(data[first + i]) << (8 * i);
    v = (v >> shift) & ((uint64_t(1) << f.bitSize) - 1);
    if (f.isSigned() && (v >> (f.bitSize - 1) & 1))
        return int64_t(v) - (int64_t(1) << f.bitSize);
    return int64_t(v);
}

bool decodeTouchReport(const HidDescriptor& d, const TouchLayout& layout,
                       std::span<const uint8_t> bytes, RawReport& out, std::string& error) {
    if (bytes.empty()) {
        error = "an empty report";
        return false;
    }
    const uint8_t id = layout.usesReportIds ? bytes[0] : 0;
    const std::span<const uint8_t> data = layout.usesReportIds ? bytes.subspan(1) : bytes;
    const TouchReportLayout* r = layout.report(id);
    if (!r) {
        error = "report " + std::to_string(id) + " is not a touch report";
        return false;
    }
    if (bytes.size() < r->bytes) {
        error = "touch report " + std::to_string(id) + " of " + std::to_string(bytes.size()) +
                " bytes, its descriptor says " + std::to_string(r->bytes);
        return false;
    }
    out.id = id;
    out.slots.resize(r->slots.size());
    out.contactCount =
        r->contactCount >= 0 ? extractField(d.fields[size_t(r->contactCount)], data) : -1;
    out.scanTime = r->scanTime >= 0 ? extractField(d.fields[size_t(r->scanTime)], data) : -1;
    const auto value = [&](int field, int64_t absent) {
        return field >= 0 ? extractField(d.fields[size_t(field)], data) : absent;
    };
    const auto isNull = [&](int field, int64_t v) {
        if (field < 0)
            return false;
        const HidField& f = d.fields[size_t(field)];
        return (f.flags & kNullState) && (v < f.logicalMin || v > f.logicalMax);
    };
    for (size_t i = 0; i < r->slots.size(); ++i) {
        const TouchSlotLayout& s = r->slots[i];
        RawContact& c = out.slots[i];
        c.id = uint32_t(value(s.contactId, int64_t(i)));
        c.x = value(s.x, 0), c.y = value(s.y, 0);
        c.positionNull = isNull(s.x, c.x) || isNull(s.y, c.y);
        c.width = value(s.width, -1), c.height = value(s.height, -1),
        c.pressure = value(s.pressure, -1);
        c.hasTip = s.tip >= 0, c.hasInRange = s.inRange >= 0, c.hasConfidence = s.confidence >= 0;
        c.tip = value(s.tip, 0) != 0;
        c.inRange = value(s.inRange, 0) != 0;
        c.confidence = value(s.confidence, 1) != 0;
    }
    return true;
}

nlohmann::json describeLayout(const HidDescriptor& d, const std::string& source) {
    using nlohmann::json;
    json j = {{"source", source},
              {"usesReportIds", d.usesReportIds},
              {"collections", json::array()},
              {"reports", json::array()}};
    static const char* const kKinds[] = {"physical",    "application",  "logical",       "report",
                                         "named array", "usage switch", "usage modifier"};
    for (size_t i = 0; i < d.collections.size(); ++i) {
        const HidCollection& c = d.collections[i];
        j["collections"].push_back({{"index", i},
                                    {"usage", c.usage ? usageName(c.usage) : ""},
                                    {"kind", c.kind < 7 ? kKinds[c.kind] : "vendor"},
                                    {"parent", c.parent}});
    }
    for (const HidReport& r : d.reports) {
        json fields = json::array();
        for (const HidField& f : d.fields) {
            if (f.type != r.type || f.reportId != r.id)
                continue;
            json flags = json::array();
            if (!(f.flags & kVariable))
                flags.push_back("array");
            if (f.flags & kRelative)
                flags.push_back("relative");
            if (f.flags & kNullState)
                flags.push_back("null");
            if (f.isSigned())
                flags.push_back("signed");
            fields.push_back({{"usage", usageName(f.usage)},
                              {"bit", f.bitOffset},
                              {"size", f.bitSize},
                              {"logical", {f.logicalMin, f.logicalMax}},
                              {"physical", {f.physicalMin, f.physicalMax}},
                              {"unit", f.unit},
                              {"exponent", f.unitExponent},
                              {"collection", f.collection},
                              {"flags", flags}});
        }
        j["reports"].push_back({{"type", toString(r.type)},
                                {"id", r.id},
                                {"bytes", r.bytes(d.usesReportIds)},
                                {"fields", fields}});
    }
    try {
        const TouchLayout t = findTouchLayout(d, source);
        json touch = {{"application", usageName(t.application)},
                      {"x", {t.xMin, t.xMax}},
                      {"y", {t.yMin, t.yMax}},
                      {"reports", json::array()}};
        for (const TouchReportLayout& r : t.reports) {
            json slot = json::array();
            const TouchSlotLayout& s = r.slots.front();
            for (auto [name, field] : {std::pair{"Tip Switch", s.tip},
                                       {"In Range", s.inRange},
                                       {"Confidence", s.confidence},
                                       {"Contact Id", s.contactId},
                                       {"X", s.x},
                                       {"Y", s.y},
                                       {"Width", s.width},
                                       {"Height", s.height},
                                       {"Tip Pressure", s.pressure},
                                       {"Azimuth", s.azimuth}})
                if (field >= 0)
                    slot.push_back(name);
            json report = {{"id", r.id},
                           {"bytes", r.bytes},
                           {"contactsPerReport", r.slots.size()},
                           {"slotFields", slot}};
            report["contactCount"] = r.contactCount >= 0
                                         ? json{{"bit", d.fields[size_t(r.contactCount)].bitOffset}}
                                         : json(nullptr);
            report["scanTime"] = r.scanTime >= 0
                                     ? json{{"bit", d.fields[size_t(r.scanTime)].bitOffset},
                                            {"size", d.fields[size_t(r.scanTime)].bitSize}}
                                     : json(nullptr);
            touch["reports"].push_back(report);
        }
        const auto feature = [&](int field) {
            if (field < 0)
                return json(nullptr);
            const HidField& f = d.fields[size_t(field)];
            return json{{"report", f.reportId},
                        {"bit", f.bitOffset},
                        {"size", f.bitSize},
                        {"logicalMax", f.logicalMax}};
        };
        touch["contactCountMaximum"] = feature(t.contactCountMaximum);
        touch["inputMode"] = feature(t.inputMode);
        touch["mode"] = t.reports.front().contactCount < 0
                            ? (t.slotsPerReport() == 1 ? "serial" : "parallel")
                            : "parallel or hybrid";
        j["touch"] = touch;
    } catch (const InputError& e) {
        j["touch"] = nullptr;
        j["touchError"] = e.problem();
    }
    return j;
}

} // namespace npr::input
