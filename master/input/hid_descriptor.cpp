// The report descriptor parser: a walk over the items with the global state (and its push/pop
// stack), the local state of the next main item, and the bit offset of every report.
#include "input/hid_descriptor.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>

namespace npr::input {

const char* toString(ReportType type) {
    switch (type) {
    case ReportType::Input:
        return "input";
    case ReportType::Output:
        return "output";
    case ReportType::Feature:
        return "feature";
    }
    return "?";
}

const HidReport* HidDescriptor::report(ReportType type, uint8_t id) const {
    for (const HidReport& r : reports)
        if (r.type == type && r.id == id)
            return &r;
    return nullptr;
}

namespace {

constexpr uint32_t kMaxReportBits = 4096 * 8; // hidraw's largest report
constexpr size_t kMaxFields = 1 << 16;
constexpr size_t kMaxStack = 32;
constexpr size_t kMaxCollections = 4096;

struct Global {
    uint16_t usagePage = 0;
    int64_t logicalMin = 0, logicalMax = 0, physicalMin = 0, physicalMax = 0;
    uint32_t unit = 0;
    int8_t unitExponent = 0;
    uint32_t reportSize = 0, reportCount = 0;
    uint8_t reportId = 0;
};

/// A usage or a usage range of the local state; `extended` ones carried their own page.
struct UsageRange {
    uint32_t min = 0, max = 0;
    bool extended = false;
    uint32_t count() const { return max - min + 1; }
};

struct Local {
    std::vector<UsageRange> usages;
    bool haveMin = false, minExtended = false;
    uint32_t pendingMin = 0;
    int delimiterDepth = 0, delimiterSets = 0;
    void clear() { usages.clear(), haveMin = false, delimiterDepth = 0, delimiterSets = 0; }
};

class Parser {
  public:
    Parser(std::span<const uint8_t> bytes, const std::string& source)
        : bytes_(bytes), source_(source) {}

    HidDescriptor run() {
        if (bytes_.empty())
            fail(0, "the descriptor is empty");
        while (pos_ < bytes_.size())
            item();
        if (!open_.empty())
            fail(bytes_.size(), std::to_string(open_.size()) +
                                    " collection(s) not closed at the end of the descriptor");
        return std::move(d_);
    }

  private:
    [[noreturn]] void fail(size_t at, const std::string& what) const {
        throw InputError(source_, "report descriptor byte " + std::to_string(at) + ": " + what);
    }

    void item() {
        const size_t at = pos_;
        const uint8_t prefix = bytes_[pos_++];
        if (prefix == 0xfe) { // a long item: size, tag, data; no long items are defined, skip it
            if (bytes_.size() - pos_ < 2)
                fail(at, "long item cut short");
            const size_t size = bytes_[pos_];
            pos_ += 2;
            if (bytes_.size() - pos_ < size)
                fail(at, "long item of " + std::to_string(size) + " bytes cut short");
            pos_ += size;
            return;
        }
        static constexpr size_t kSizes[4] = {0, 1, 2, 4};
        const size_t size = kSizes[prefix & 3];
        if (bytes_.size() - pos_ < size)
            fail(at, "item 0x" + hex(prefix) + " needs " + std::to_string(size) + " data byte(s)");
        uint32_t u = 0;
        for (size_t i = 0; i < size; ++i)
            u |= uint32_t(bytes_[pos_ + i]) << (8 * i);
        int64_t s = u;
        if (size && (u >> (8 * size - 1) & 1))
            s = int64_t(u) - (int64_t(1) << (8 * size));
        pos_ += size;
        const int type = (prefix >> 2) & 3, tag = prefix >> 4;
        switch (type) {
        case 0:
            mainItem(at, tag, u);
            break;
        case 1:
            globalItem(at, tag, u, s, size);
            break;
        case 2:
            localItem(at, tag, u, size);
            break;
        default:
            fail(at, "reserved item type in 0x" + hex(prefix));
        }
    }

    static std::string hex(uint32_t v) {
        char b[16];
        std::snprintf(b, sizeof b, "%02x", v);
        return b;
    }

    void globalItem(size_t at, int tag, uint32_t u, int64_t s, size_t size) {
        Global& g = global_;
        switch (tag) {
        case 0x0:
            g.usagePage = uint16_t(u);
            break;
        case 0x1:
            g.logicalMin = s;
            break;
        case 0x2:
            logicalMaxRaw_ = {u, s};
            break;
        case 0x3:
            g.physicalMin = s;
            break;
        case 0x4:
            physicalMaxRaw_ = {u, s};
            break;
        case 0x5: // a 4-bit two's-complement nibble, though some devices write a whole byte
            g.unitExponent = (u & ~0xfu) ? int8_t(s) : int8_t(u & 8 ? int(u) - 16 : int(u));
            break;
        case 0x6:
            g.unit = u;
            break;
        case 0x7:
            if (u > 256)
                fail(at, "Report Size " + std::to_string(u) + " is over 256 bits");
            g.reportSize = u;
            break;
        case 0x8:
            if (u == 0 || u > 255)
                fail(at, "Report ID " + std::to_string(u) + " (must be 1..255)");
            g.reportId = uint8_t(u);
            d_.usesReportIds = true;
            break;
        case 0x9:
            if (u > kMaxReportBits)
                fail(at, "Report Count " + std::to_string(u) + " is larger than any report");
            g.reportCount = u;
            break;
        case 0xa:
            if (size != 0)
                fail(at, "Push carries data");
            if (stack_.size() >= kMaxStack)
                fail(at, "Push nested deeper than " + std::to_string(kMaxStack));
            stack_.push_back({g, logicalMaxRaw_, physicalMaxRaw_});
            break;
        case 0xb:
            if (stack_.empty())
                fail(at, "Pop without a Push");
            std::tie(g, logicalMaxRaw_, physicalMaxRaw_) = stack_.back();
            stack_.pop_back();
            break;
        default:
            fail(at, "unknown global item tag 0x" + hex(uint32_t(tag)));
        }
    }

    void localItem(size_t at, int tag, uint32_t u, size_t size) {
        Local& l = local_;
        const bool extended = size == 4;
        const uint32_t full = extended ? u : usage(global_.usagePage, uint16_t(u));
        // Inside a delimiter only the first set of alternative usages counts.
        const bool ignored = l.delimiterDepth > 0 && l.delimiterSets > 1;
        switch (tag) {
        case 0x0:
            if (!ignored)
                l.usages.push_back({full, full, extended});
            break;
        case 0x1:
            l.haveMin = true, l.pendingMin = full, l.minExtended = extended;
            break;
        case 0x2:
            if (!l.haveMin)
                fail(at, "Usage Maximum without a Usage Minimum");
            if (full < l.pendingMin)
                fail(at, "Usage Maximum below its Usage Minimum");
            if (!ignored)
                l.usages.push_back({l.pendingMin, full, l.minExtended || extended});
            l.haveMin = false;
            break;
        case 0xa:
            if (u == 1) {
                ++l.delimiterDepth, ++l.delimiterSets;
            } else if (u == 0) {
                if (l.delimiterDepth == 0)
                    fail(at, "a Delimiter close without an open");
                --l.delimiterDepth;
            } else {
                fail(at, "Delimiter " + std::to_string(u) + " (must be 0 or 1)");
            }
            break;
        case 0x3:
        case 0x4:
        case 0x5:
        case 0x7:
        case 0x8:
        case 0x9:
            break; // designators and strings
        default:
            fail(at, "unknown local item tag 0x" + hex(uint32_t(tag)));
        }
    }

    /// Usages of two bytes or fewer take the page in effect at the main item when a Usage Page
    /// followed them (descriptors write "Usage (X), Usage Page (Generic Desktop)"), as the
    /// Linux kernel reads them; earlier usages keep the page they were declared with.
    void settleUsagePages() {
        const uint16_t page = global_.usagePage;
        for (auto it = local_.usages.rbegin(); it != local_.usages.rend(); ++it) {
            if (it->extended)
                continue;
            if ((it->min >> 16) == page)
                break;
            it->min = usage(page, uint16_t(it->min)), it->max = usage(page, uint16_t(it->max));
        }
    }

    void settleRanges() {
        Global& g = global_;
        g.logicalMax = g.logicalMin < 0 ? logicalMaxRaw_.second : int64_t(logicalMaxRaw_.first);
        g.physicalMax = g.physicalMin < 0 ? physicalMaxRaw_.second : int64_t(physicalMaxRaw_.first);
    }

    uint32_t usageAt(uint32_t index) const {
        uint32_t left = index;
        for (const UsageRange& r : local_.usages) {
            if (left < r.count())
                return r.min + left;
            left -= r.count();
        }
        // More values than usages: the last usage stands for the rest (HID 1.11, 6.2.2.8).
        return local_.usages.empty() ? 0 : local_.usages.back().max;
    }

    void mainItem(size_t at, int tag, uint32_t u) {
        settleUsagePages();
        settleRanges();
        switch (tag) {
        case 0x8:
            field(at, ReportType::Input, u);
            break;
        case 0x9:
            field(at, ReportType::Output, u);
            break;
        case 0xb:
            field(at, ReportType::Feature, u);
            break;
        case 0xa: {
            if (d_.collections.size() >= kMaxCollections)
                fail(at, "more than " + std::to_string(kMaxCollections) + " collections");
            HidCollection c;
            c.usage = local_.usages.empty() ? 0 : local_.usages.front().min;
            c.kind = uint8_t(u);
            c.parent = open_.empty() ? -1 : open_.back();
            const int32_t index = int32_t(d_.collections.size());
            c.application =
                c.kind == 1 ? index
                            : (c.parent >= 0 ? d_.collections[size_t(c.parent)].application : -1);
            d_.collections.push_back(c);
            open_.push_back(index);
            break;
        }
        case 0xc:
            if (open_.empty())
                fail(at, "End Collection without a Collection");
            open_.pop_back();
            break;
        default:
            fail(at, "unknown main item tag 0x" + hex(uint32_t(tag)));
        }
        local_.clear();
    }

    void field(size_t at, ReportType type, uint32_t flags) {
        const Global& g = global_;
        auto [it, fresh] = bits_.try_emplace({int(type), g.reportId}, 0u);
        if (fresh)
            d_.reports.push_back({type, g.reportId, 0});
        const uint64_t total = uint64_t(g.reportSize) * g.reportCount;
        if (it->second + total > kMaxReportBits)
            fail(at, std::string(toString(type)) + " report " + std::to_string(g.reportId) +
                         " grows past " + std::to_string(kMaxReportBits / 8) + " bytes");
        const bool constant = flags & kConstant;
        if (!constant && g.reportSize > 0) {
            if (d_.fields.size() + g.reportCount > kMaxFields)
                fail(at, "more than " + std::to_string(kMaxFields) + " fields");
            for (uint32_t i = 0; i < g.reportCount; ++i) {
                HidField f;
                f.type = type;
                f.reportId = g.reportId;
                f.flags = uint16_t(flags & 0x1ff);
                f.usage = (flags & kVariable) ? usageAt(i) : usageAt(0);
                f.bitOffset = it->second + i * g.reportSize;
                f.bitSize = uint16_t(g.reportSize);
                f.logicalMin = g.logicalMin, f.logicalMax = g.logicalMax;
                f.physicalMin = g.physicalMin, f.physicalMax = g.physicalMax;
                f.unit = g.unit, f.unitExponent = g.unitExponent;
                f.collection = open_.empty() ? -1 : open_.back();
                d_.fields.push_back(f);
            }
        }
        it->second += uint32_t(total);
        for (HidReport& r : d_.reports)
            if (r.type == type && r.id == g.reportId)
                r.bits = it->second;
    }

    std::span<const uint8_t> bytes_;
    const std::string& source_;
    size_t pos_ = 0;
    HidDescriptor d_;
    Global global_;
    std::pair<uint32_t, int64_t> logicalMaxRaw_{0, 0}, physicalMaxRaw_{0, 0};
    std::vector<std::tuple<Global, std::pair<uint32_t, int64_t>, std::pair<uint32_t, int64_t>>>
        stack_;
    Local local_;
    std::vector<int32_t> open_;
    std::map<std::pair<int, uint8_t>, uint32_t> bits_;
};

} // namespace

HidDescriptor parseHidDescriptor(std::span<const uint8_t> bytes, const std::string& source) {
    return Parser(bytes, source).run();
}

std::vector<uint8_t> readDescriptorFile(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(file, "cannot be read");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Text: only comments, hex digit pairs and white space. Anything else: raw bytes.
    bool isText = !text.empty();
    bool inComment = false;
    for (char c : text) {
        if (c == '#')
            inComment = true;
        else if (c == '\n')
            inComment = false;
        else if (!inComment && !std::isxdigit(static_cast<unsigned char>(c)) &&
                 !std::isspace(static_cast<unsigned char>(c))) {
            isText = false;
            break;
        }
    }
    if (!isText)
        return {text.begin(), text.end()};
    std::vector<uint8_t> out;
    size_t line = 1;
    inComment = false;
    std::string digits;
    const auto flush = [&] {
        if (digits.empty())
            return;
        if (digits.size() != 2)
            throw InputError(file, "line " + std::to_string(line) + ": \"" + digits +
                                       "\" is not a hex byte");
        out.push_back(uint8_t(std::stoul(digits, nullptr, 16)));
        digits.clear();
    };
    for (char c : text) {
        if (c == '\n')
            flush(), ++line, inComment = false;
        else if (inComment)
            continue;
        else if (c == '#')
            flush(), inComment = true;
        else if (std::isspace(static_cast<unsigned char>(c)))
            flush();
        else
            digits += c;
    }
    flush();
    if (out.empty())
        throw InputError(file, "holds no descriptor bytes");
    return out;
}

std::string usageName(uint32_t u) {
    static const std::map<uint32_t, const char*> names = {
        {usages::kPointer, "Pointer"},
        {usage(0x01, 0x02), "Mouse"},
        {usages::kX, "X"},
        {usages::kY, "Y"},
        {usage(0x01, 0x38), "Wheel"},
        {usage(0x09, 0x01), "Button 1"},
        {usage(0x09, 0x02), "Button 2"},
        {usage(0x09, 0x03), "Button 3"},
        {usage(0x0d, 0x01), "Digitizer"},
        {usage(0x0d, 0x02), "Pen"},
        {usages::kTouchScreen, "Touch Screen"},
        {usages::kTouchPad, "Touch Pad"},
        {usages::kDeviceConfiguration, "Device Configuration"},
        {usage(0x0d, 0x20), "Stylus"},
        {usages::kFinger, "Finger"},
        {usage(0x0d, 0x23), "Device Settings"},
        {usages::kTipPressure, "Tip Pressure"},
        {usages::kInRange, "In Range"},
        {usages::kTipSwitch, "Tip Switch"},
        {usage(0x0d, 0x44), "Barrel Switch"},
        {usage(0x0d, 0x45), "Eraser"},
        {usages::kConfidence, "Confidence"},
        {usages::kWidth, "Width"},
        {usages::kHeight, "Height"},
        {usages::kContactId, "Contact Id"},
        {usages::kInputMode, "Input Mode"},
        {usage(0x0d, 0x53), "Device Index"},
        {usages::kContactCount, "Contact Count"},
        {usages::kContactCountMaximum, "Contact Count Maximum"},
        {usages::kScanTime, "Scan Time"},
        {usage(0x0d, 0x57), "Surface Switch"},
        {usage(0x0d, 0x58), "Button Switch"},
        {usages::kAzimuth, "Azimuth"},
        {usage(0x0d, 0xc5), "Certification Status"},
    };
    if (auto it = names.find(u); it != names.end())
        return it->second;
    char b[24];
    std::snprintf(b, sizeof b, "%04x:%04x", u >> 16, u & 0xffff);
    return b;
}

} // namespace npr::input
