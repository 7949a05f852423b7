// Byte-level helpers of the delta and snapshot codecs: unchecked writes into a buffer sized
// for the worst case, bounds-checked reads. Internal to shared/protocol.
#pragma once

#include "primitives/primitive.h"
#include "protocol/quantize.h"

#include <cstdint>
#include <cstring>

namespace npr::wire {

/// Largest encoding of one created (predicted) record and of one update.
inline constexpr size_t kMaxCreated = 1 + 5 + 5 + 3 + 4 + 4 + 3 + 3 + 2 + 3 + 1;
inline constexpr size_t kMaxUpdate = 5 + 1 + 6 + 2 + 2 + 2 + 4 + 3;

struct Writer {
    uint8_t* p;
    void u8(uint8_t v) { *p++ = v; }
    void u16(uint16_t v) { p[0] = uint8_t(v), p[1] = uint8_t(v >> 8), p += 2; }
    void u24(uint32_t v) {
        p[0] = uint8_t(v), p[1] = uint8_t(v >> 8), p[2] = uint8_t(v >> 16), p += 3;
    }
    void u32(uint32_t v) {
        std::memcpy(p, &v, 4), p += 4;
    } // little-endian hosts only (checked in the .cpp)
    void u64(uint64_t v) { std::memcpy(p, &v, 8), p += 8; }
    void f32(float v) { std::memcpy(p, &v, 4), p += 4; }
    void bytes(const void* data, size_t n) {
        if (n)
            std::memcpy(p, data, n), p += n; // memcpy from an empty vector's null is undefined
    }
    void varint(uint32_t v) {
        while (v >= 0x80)
            *p++ = uint8_t(v | 0x80), v >>= 7;
        *p++ = uint8_t(v);
    }
    void varint64(uint64_t v) {
        while (v >= 0x80)
            *p++ = uint8_t(v | 0x80), v >>= 7;
        *p++ = uint8_t(v);
    }
    void idDelta(uint32_t id, uint32_t& previous) {
        const int32_t d = int32_t(id - previous);
        previous = id;
        varint((uint32_t(d) << 1) ^ uint32_t(d >> 31));
    }
    void position(float x, float y) {
        u24(uint32_t(quantizePosition(x)) & 0xffffffu),
            u24(uint32_t(quantizePosition(y)) & 0xffffffu);
    }
};

inline int32_t clampPosition(int64_t q) {
    return int32_t(q < -(1 << 23) ? -(1 << 23) : q > (1 << 23) - 1 ? (1 << 23) - 1 : q);
}

struct Reader {
    const uint8_t* p;
    const uint8_t* end;
    bool ok = true;
    size_t left() const { return size_t(end - p); }
    bool need(size_t n) {
        if (ok && left() >= n)
            return true;
        ok = false;
        return false;
    }
    uint8_t u8() { return need(1) ? *p++ : 0; }
    uint16_t u16() {
        if (!need(2))
            return 0;
        const uint16_t v = uint16_t(p[0] | (p[1] << 8));
        p += 2;
        return v;
    }
    uint32_t u24() {
        if (!need(3))
            return 0;
        const uint32_t v = uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16);
        p += 3;
        return v;
    }
    uint32_t u32() {
        uint32_t v = 0;
        if (need(4))
            std::memcpy(&v, p, 4), p += 4;
        return v;
    }
    uint64_t u64() {
        uint64_t v = 0;
        if (need(8))
            std::memcpy(&v, p, 8), p += 8;
        return v;
    }
    float f32() {
        float v = 0;
        if (need(4))
            std::memcpy(&v, p, 4), p += 4;
        return v;
    }
    uint32_t varint() {
        uint32_t v = 0;
        for (int shift = 0; shift < 35; shift += 7) {
            if (!need(1))
                return 0;
            const uint8_t b = *p++;
            v |= uint32_t(b & 0x7f) << shift;
            if (!(b & 0x80))
                return v;
        }
        ok = false; // more than five bytes: not a 32-bit varint
        return 0;
    }
    uint64_t varint64() {
        uint64_t v = 0;
        for (int shift = 0; shift < 70; shift += 7) {
            if (!need(1))
                return 0;
            const uint8_t b = *p++;
            v |= uint64_t(b & 0x7f) << shift;
            if (!(b & 0x80))
                return v;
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

/// Created records and snapshot records are coded against the record before them (neighbours
/// in a create dab share layer, style, shape and opacity, and are near in place, size, angle
/// and colour): a byte of "same as before" bits, then only differences.
struct RecordPredictor {
    uint32_t layer = 0, id = 0;
    int32_t x = 0, y = 0;
    uint16_t size = 0, angle = 0, shape = 0, texture = 0;
    uint32_t rgba = 0;
    uint8_t kind = 0;
};
enum : uint8_t {
    kSameLayer = 1,
    kSameStyle = 2,
    kSameShape = 4,
    kSameAlpha = 8,
    kSmallColour = 16, ///< RGB differences each in -16..15, packed in two bytes
    kSameSize = 32,
    kSameAngle = 64,
    kNextId = 128, ///< the id after the previous record's
};
inline uint32_t zigzag(int32_t v) {
    return (uint32_t(v) << 1) ^ uint32_t(v >> 31);
}
inline int32_t unzigzag(uint32_t z) {
    return int32_t(z >> 1) ^ -int32_t(z & 1);
}

inline void writePredicted(Writer& w, const Primitive& p, uint32_t layer, RecordPredictor& prev) {
    const int32_t x = quantizePosition(p.x), y = quantizePosition(p.y);
    const uint16_t size = quantizeSize(p.size), angle = quantizeAngle(p.angle),
                   shape = quantizeShape(p.shape);
    const uint8_t kind = uint8_t(p.kind);
    const int dr = int(p.rgba & 0xff) - int(prev.rgba & 0xff),
              dg = int((p.rgba >> 8) & 0xff) - int((prev.rgba >> 8) & 0xff),
              db = int((p.rgba >> 16) & 0xff) - int((prev.rgba >> 16) & 0xff);
    const bool small = dr >= -16 && dr < 16 && dg >= -16 && dg < 16 && db >= -16 && db < 16;
    uint8_t flags = 0;
    if (layer == prev.layer)
        flags |= kSameLayer;
    if (kind == prev.kind && p.texture == prev.texture)
        flags |= kSameStyle;
    if (shape == prev.shape)
        flags |= kSameShape;
    if ((p.rgba >> 24) == (prev.rgba >> 24))
        flags |= kSameAlpha;
    if (small)
        flags |= kSmallColour;
    if (size == prev.size)
        flags |= kSameSize;
    if (angle == prev.angle)
        flags |= kSameAngle;
    if (p.id == prev.id + 1)
        flags |= kNextId;
    w.u8(flags);
    if (!(flags & kSameLayer))
        w.varint(layer);
    if (flags & kNextId)
        prev.id = p.id;
    else
        w.idDelta(p.id, prev.id);
    if (!(flags & kSameStyle))
        w.u8(kind), w.u16(p.texture);
    w.varint(zigzag(x - prev.x));
    w.varint(zigzag(y - prev.y));
    if (!(flags & kSameSize))
        w.varint(zigzag(int32_t(size) - int32_t(prev.size)));
    if (!(flags & kSameAngle))
        w.varint(zigzag(int32_t(int16_t(uint16_t(angle - prev.angle)))));
    if (!(flags & kSameShape))
        w.u16(shape);
    if (small)
        w.u16(uint16_t((dr + 16) | ((dg + 16) << 5) | ((db + 16) << 10)));
    else
        w.u8(uint8_t(dr)), w.u8(uint8_t(dg)), w.u8(uint8_t(db));
    if (!(flags & kSameAlpha))
        w.u8(uint8_t(p.rgba >> 24));
    prev = {layer, p.id, x, y, size, angle, shape, p.texture, p.rgba, kind};
}

/// False for an unknown kind (the reader's `ok` covers running out of bytes).
inline bool readPredicted(Reader& r, Primitive& p, uint32_t& layer, RecordPredictor& prev) {
    const uint8_t flags = r.u8();
    layer = flags & kSameLayer ? prev.layer : r.varint();
    p.id = flags & kNextId ? prev.id + 1 : r.idDelta(prev.id);
    uint8_t kind = prev.kind;
    uint16_t texture = prev.texture;
    if (!(flags & kSameStyle))
        kind = r.u8(), texture = r.u16();
    const int32_t x = clampPosition(int64_t(prev.x) + unzigzag(r.varint()));
    const int32_t y = clampPosition(int64_t(prev.y) + unzigzag(r.varint()));
    const uint16_t size =
        flags & kSameSize ? prev.size : uint16_t(int64_t(prev.size) + unzigzag(r.varint()));
    const uint16_t angle =
        flags & kSameAngle ? prev.angle : uint16_t(int64_t(prev.angle) + unzigzag(r.varint()));
    const uint16_t shape = flags & kSameShape ? prev.shape : r.u16();
    uint32_t red, green, blue;
    if (flags & kSmallColour) {
        const uint16_t c = r.u16();
        red = (prev.rgba + (c & 31) - 16) & 0xff;
        green = ((prev.rgba >> 8) + ((c >> 5) & 31) - 16) & 0xff;
        blue = ((prev.rgba >> 16) + ((c >> 10) & 31) - 16) & 0xff;
    } else {
        red = (prev.rgba + r.u8()) & 0xff;
        green = ((prev.rgba >> 8) + r.u8()) & 0xff;
        blue = ((prev.rgba >> 16) + r.u8()) & 0xff;
    }
    const uint32_t alpha = flags & kSameAlpha ? prev.rgba >> 24 : r.u8();
    p.kind = PrimitiveKind(kind);
    p.texture = texture;
    p.x = dequantizePosition(x);
    p.y = dequantizePosition(y);
    p.size = dequantizeSize(size);
    p.angle = dequantizeAngle(angle);
    p.shape = dequantizeShape(shape);
    p.rgba = red | (green << 8) | (blue << 16) | (alpha << 24);
    p.flags = kPrimitiveAlive;
    prev = {layer, p.id, x, y, size, angle, shape, texture, p.rgba, kind};
    return kind < kPrimitiveKindCount;
}

} // namespace npr::wire
