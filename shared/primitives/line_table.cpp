// Encoder and bounds-checked decoder of the binary line table.
#include "primitives/line_table.h"

#include "core/bytes.h"
#include "core/hash.h"
#include "primitives/primitive.h"

#include <cmath>
#include <cstring>

namespace npr {
namespace {
constexpr char kMagic[8] = {'N', 'P', 'R', 'L', 'I', 'N', 'E', 'S'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kPointSize = 24;
constexpr size_t kHeaderSize = 8 + 4 + 4 + 8;
constexpr size_t kLineHeader = 8;

bool finite(const LinePoint& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.size) &&
           std::isfinite(p.angle) && std::isfinite(p.shape);
}
} // namespace

std::vector<uint8_t> encodeLineTable(std::span<const Line> lines) {
    std::vector<uint8_t> out;
    out.reserve(kHeaderSize + lines.size() * (kLineHeader + kLineMaxPoints * kPointSize) + 8);
    ByteWriter w(out);
    w.raw(kMagic, sizeof kMagic);
    w.u32(kVersion);
    w.u32(kPointSize);
    w.u64(lines.size());
    for (const Line& l : lines) {
        w.u32(l.id);
        w.u16(l.texture);
        w.u8(l.count);
        w.u8(0);
        for (int i = 0; i < l.count; ++i) {
            const LinePoint& p = l.points[size_t(i)];
            w.f32(p.x), w.f32(p.y), w.f32(p.size), w.f32(p.angle), w.f32(p.shape);
            w.u32(p.rgba);
        }
    }
    w.u64(hashBytes(out.data(), out.size()));
    return out;
}

bool decodeLineTable(std::span<const uint8_t> bytes, std::vector<Line>& out, std::string& error) {
    out.clear();
    auto fail = [&](std::string why) {
        out.clear();
        error = std::move(why);
        return false;
    };
    if (bytes.size() < kHeaderSize + 8)
        return fail("truncated: " + std::to_string(bytes.size()) +
                    " bytes is shorter than the header");
    if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        return fail("not a line table (bad magic)");
    const size_t body = bytes.size() - 8;
    ByteReader tail(bytes.subspan(body));
    if (tail.u64() != hashBytes(bytes.data(), body))
        return fail("checksum mismatch (corrupt file)");
    ByteReader r(bytes.subspan(8, body - 8));
    const uint32_t version = r.u32(), pointSize = r.u32();
    const uint64_t count = r.u64();
    if (version != kVersion)
        return fail("unsupported line table version " + std::to_string(version));
    if (pointSize != kPointSize)
        return fail("unexpected point size " + std::to_string(pointSize));
    if (count > (body - kHeaderSize) / (kLineHeader + kPointSize))
        return fail("header says " + std::to_string(count) + " lines but the file holds " +
                    std::to_string(bytes.size()) + " bytes");
    // Grown line by line: a crafted count cannot make it allocate more than the file holds.
    for (uint64_t i = 0; i < count; ++i) {
        Line& l = out.emplace_back();
        const std::string where = "line " + std::to_string(i);
        l.id = r.u32();
        l.texture = r.u16();
        l.count = r.u8();
        r.u8();
        l.flags = kPrimitiveAlive;
        if (!r.ok())
            return fail("truncated at " + where);
        if (l.count < 1 || l.count > kLineMaxPoints)
            return fail(where + " has " + std::to_string(l.count) + " points (1..64)");
        if (i > 0 && l.id <= out[size_t(i - 1)].id)
            return fail(where + " breaks the increasing id order");
        for (int k = 0; k < l.count; ++k) {
            LinePoint& p = l.points[size_t(k)];
            p.x = r.f32(), p.y = r.f32(), p.size = r.f32(), p.angle = r.f32(), p.shape = r.f32();
            p.rgba = r.u32();
            if (r.ok() && !finite(p))
                return fail(where + " point " + std::to_string(k) + " has a non-finite value");
        }
        if (!r.ok())
            return fail("truncated at " + where);
    }
    if (r.remaining() != 0)
        return fail(std::to_string(r.remaining()) + " bytes after the last line");
    return true;
}

} // namespace npr
