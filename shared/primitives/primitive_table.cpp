// Encoder and bounds-checked decoder of the binary primitive table.
#include "primitives/primitive_table.h"

#include "core/bytes.h"
#include "core/hash.h"

#include <cmath>
#include <cstring>

namespace npr {
namespace {
constexpr char kMagic[8] = {'N', 'P', 'R', 'P', 'R', 'I', 'M', 'S'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kRecordSize = 32;
constexpr size_t kHeaderSize = 8 + 4 + 4 + 8;
} // namespace

std::vector<uint8_t> encodePrimitiveTable(std::span<const Primitive> primitives) {
    std::vector<uint8_t> out;
    out.reserve(kHeaderSize + primitives.size() * kRecordSize + 8);
    ByteWriter w(out);
    w.raw(kMagic, sizeof kMagic);
    w.u32(kVersion);
    w.u32(kRecordSize);
    w.u64(primitives.size());
    for (const Primitive& p : primitives) {
        w.f32(p.x);
        w.f32(p.y);
        w.f32(p.size);
        w.f32(p.angle);
        w.f32(p.shape);
        w.u32(p.rgba);
        w.u32(p.id);
        w.u8(uint8_t(p.kind));
        w.u8(p.flags);
        w.u16(p.texture);
    }
    w.u64(hashBytes(out.data(), out.size()));
    return out;
}

bool decodePrimitiveTable(std::span<const uint8_t> bytes, std::vector<Primitive>& out,
                          std::string& error) {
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
        return fail("not a primitive table (bad magic)");
    ByteReader r(bytes.subspan(8));
    const uint32_t version = r.u32();
    const uint32_t recordSize = r.u32();
    const uint64_t count = r.u64();
    if (version != kVersion)
        return fail("unsupported primitive table version " + std::to_string(version));
    if (recordSize != kRecordSize)
        return fail("unexpected record size " + std::to_string(recordSize));
    const uint64_t maxCount = (bytes.size() - kHeaderSize - 8) / kRecordSize;
    if (count > maxCount || kHeaderSize + count * kRecordSize + 8 != bytes.size())
        return fail("truncated or padded: header says " + std::to_string(count) +
                    " primitives but the file holds " + std::to_string(bytes.size()) + " bytes");
    const size_t body = bytes.size() - 8;
    ByteReader tail(bytes.subspan(body));
    if (tail.u64() != hashBytes(bytes.data(), body))
        return fail("checksum mismatch (corrupt file)");

    out.resize(size_t(count));
    uint32_t lastId = 0;
    for (uint64_t i = 0; i < count; ++i) {
        Primitive& p = out[size_t(i)];
        p.x = r.f32();
        p.y = r.f32();
        p.size = r.f32();
        p.angle = r.f32();
        p.shape = r.f32();
        p.rgba = r.u32();
        p.id = r.u32();
        const uint8_t kind = r.u8();
        p.flags = r.u8();
        p.texture = r.u16();
        const std::string where = "primitive " + std::to_string(i);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.size) ||
            !std::isfinite(p.angle) || !std::isfinite(p.shape))
            return fail(where + " has a non-finite value");
        if (kind >= kPrimitiveKindCount)
            return fail(where + " has unknown kind " + std::to_string(kind));
        if (!(p.flags & kPrimitiveAlive))
            return fail(where + " is not alive");
        if (i > 0 && p.id <= lastId)
            return fail(where + " breaks the increasing id order");
        p.kind = PrimitiveKind(kind);
        lastId = p.id;
    }
    if (!r.ok())
        return fail("truncated records");
    return true;
}

} // namespace npr
