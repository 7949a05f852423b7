// Byte-level helpers of the delta and snapshot codecs: unchecked writes into a buffer sized
// for the worst case, bounds-checked reads. Internal to shared/protocol.
#pragma once

#include "primitives/primitive.h"
#include "protocol/quantize.h"

#include <cstdint>
#include <cstring>

namespace npr::wire {

/// Largest encoding of one created record and of one update.
inline constexpr size_t kMaxCreated = 5 + 5 + 1 + 2 + 6 + 2 + 2 + 2 + 4;
inline constexpr size_t kMaxUpdate = 5 + 1 + 6 + 2 + 2 + 2 + 4 + 3;

struct Writer {
    uint8_t* p;
    void u8(uint8_t v) { *p++ = v; }
    void u16(uint16_t v) { p[0] = uint8_t(v), p[1] = uint8_t(v >> 8), p += 2; }
    void u24(uint32_t v) { p[0] = uint8_t(v), p[1] = uint8_t(v >> 8), p[2] = uint8_t(v >> 16), p += 3; }
    void u32(uint32_t v) { std::memcpy(p, &v, 4), p += 4; } // little-endian hosts only (checked in the .cpp)
    void u64(uint64_t v) { std::memcpy(p, &v, 8), p += 8; }
    void f32(float v) { std::memcpy(p, &v, 4), p += 4; }
    void varint(uint32_t v) {
        while (v >= 0x80) *p++ = uint8_t(v | 0x80), v >>= 7;
        *p++ = uint8_t(v);
    }
    void varint64(uint64_t v) {
        while (v >= 0x80) *p++ = uint8_t(v | 0x80), v >>= 7;
        *p++ = uint8_t(v);
    }
    void idDelta(uint32_t id, uint32_t& previous) {
        const int32_t d = int32_t(id - previous);
        previous = id;
        varint((uint32_t(d) << 1) ^ uint32_t(d >> 31));
    }
    void position(float x, float y) { u24(uint32_t(quantizePosition(x)) & 0xffffffu), u24(uint32_t(quantizePosition(y)) & 0xffffffu); }
};

struct Reader {
    const uint8_t* p;
    const uint8_t* end;
    bool ok = true;
    size_t left() const { return size_t(end - p); }
    bool need(size_t n) {
        if (ok && left() >= n) return true;
        ok = false;
        return false;
    }
    uint8_t u8() { return need(1) ? *p++ : 0; }
    uint16_t u16() {
        if (!need(2)) return 0;
        const uint16_t v = uint16_t(p[0] | (p[1] << 8));
        p += 2;
        return v;
    }
    uint32_t u24() {
        if (!need(3)) return 0;
        const uint32_t v = uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16);
        p += 3;
        return v;
    }
    uint32_t u32() {
        uint32_t v = 0;
        if (need(4)) std::memcpy(&v, p, 4), p += 4;
        return v;
    }
    uint64_t u64() {
        uint64_t v = 0;
        if (need(8)) std::memcpy(&v, p, 8), p += 8;
        return v;
    }
    float f32() {
        float v = 0;
        if (need(4)) std::memcpy(&v, p, 4), p += 4;
        return v;
    }
    uint32_t varint() {
        uint32_t v = 0;
        for (int shift = 0; shift < 35; shift += 7) {
            if (!need(1)) return 0;
            const uint8_t b = *p++;
            v |= uint32_t(b & 0x7f) << shift;
            if (!(b & 0x80)) return v;
        }
        ok = false; // more than five bytes: not a 32-bit varint
        return 0;
    }
    uint64_t varint64() {
        uint64_t v = 0;
        for (int shift = 0; shift < 70; shift += 7) {
            if (!need(1)) return 0;
            const uint8_t b = *p++;
            v |= uint64_t(b & 0x7f) << shift;
            if (!(b & 0x80)) return v;
        }
        ok = false;
        return 0;
    }
    uint32_t idDelta(uint32_t& previous) {
        const uint32_t z = varint();
        const int32_t d = int32_t(z >> 1) ^ -int32_t(z & 1);
        previous += uint32_t(d);
        return previous;
    }
    float coordinate() {
        const uint32_t v = u24();
        return dequantizePosition(int32_t(v << 8) >> 8);
    }
};

/// A whole record (created primitives, snapshots): id as a difference, then every field.
inline void writeRecord(Writer& w, const Primitive& p, uint32_t& previousId) {
    w.idDelta(p.id, previousId);
    w.u8(uint8_t(p.kind));
    w.u16(p.texture);
    w.position(p.x, p.y);
    w.u16(quantizeSize(p.size));
    w.u16(quantizeAngle(p.angle));
    w.u16(quantizeShape(p.shape));
    w.u32(p.rgba);
}
/// False for an unknown kind (the reader's `ok` covers running out of bytes).
inline bool readRecord(Reader& r, Primitive& p, uint32_t& previousId) {
    p.id = r.idDelta(previousId);
    const uint8_t kind = r.u8();
    p.kind = PrimitiveKind(kind);
    p.texture = r.u16();
    p.x = r.coordinate();
    p.y = r.coordinate();
    p.size = dequantizeSize(r.u16());
    p.angle = dequantizeAngle(r.u16());
    p.shape = dequantizeShape(r.u16());
    p.rgba = r.u32();
    p.flags = kPrimitiveAlive;
    return kind < kPrimitiveKindCount;
}

} // namespace npr::wire
