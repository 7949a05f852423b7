// Line records and updates on the wire.
#include "protocol/line_wire.h"

#include "protocol/quantize.h"

#include <bit>

namespace npr {

namespace {

LinePoint quantizePoint(const LinePoint& p) {
    using namespace wire;
    return {dequantizePosition(quantizePosition(p.x)), dequantizePosition(quantizePosition(p.y)),
            dequantizeSize(quantizeSize(p.size)),      dequantizeAngle(quantizeAngle(p.angle)),
            dequantizeShape(quantizeShape(p.shape)),   p.rgba};
}

void writeFields(wire::Writer& w, const LinePoint& p, uint8_t mask) {
    using namespace wire;
    if (mask & kFieldSize)
        w.u16(quantizeSize(p.size));
    if (mask & kFieldAngle)
        w.u16(quantizeAngle(p.angle));
    if (mask & kFieldShape)
        w.u16(quantizeShape(p.shape));
    if (mask & kFieldColour)
        w.u32(p.rgba);
}

void readFields(wire::Reader& r, LinePoint& p, uint8_t mask) {
    using namespace wire;
    if (mask & kFieldSize)
        p.size = dequantizeSize(r.u16());
    if (mask & kFieldAngle)
        p.angle = dequantizeAngle(r.u16());
    if (mask & kFieldShape)
        p.shape = dequantizeShape(r.u16());
    if (mask & kFieldColour)
        p.rgba = r.u32();
}

bool failWith(std::string& why, std::string text) {
    why = std::move(text);
    return false;
}

} // namespace

Line quantizeLine(const Line& line) {
    Line q;
    q.id = line.id;
    q.texture = line.texture;
    q.count = line.count;
    q.flags = kPrimitiveAlive;
    for (int i = 0; i < line.count && i < kLineMaxPoints; ++i)
        q.points[size_t(i)] = quantizePoint(line.points[size_t(i)]);
    return q;
}

bool applyLineUpdate(Line& record, const LineUpdate& u) {
    const int count = u.state.count;
    for (int i = 0; i < count; ++i) {
        const bool sent = u.points >> i & 1;
        if (i >= record.count &&
            (!sent || (u.masks[size_t(i)] & wire::kLinePointFields) != wire::kLinePointFields))
            return false; // a new point must come whole
        if (!sent)
            continue;
        LinePoint& p = record.points[size_t(i)];
        const LinePoint& s = u.state.points[size_t(i)];
        const uint8_t mask = u.masks[size_t(i)];
        if (mask & kFieldPosition)
            p.x = s.x, p.y = s.y;
        if (mask & kFieldSize)
            p.size = s.size;
        if (mask & kFieldAngle)
            p.angle = s.angle;
        if (mask & kFieldShape)
            p.shape = s.shape;
        if (mask & kFieldColour)
            p.rgba = s.rgba;
    }
    for (int i = count; i < record.count; ++i)
        record.points[size_t(i)] = LinePoint{};
    record.count = uint8_t(count);
    return true;
}

namespace wire {

void writeLine(Writer& w, const Line& line, uint32_t layer, uint32_t& previousId) {
    w.varint(layer);
    w.idDelta(line.id, previousId);
    w.u16(line.texture);
    w.u8(line.count);
    int32_t px = 0, py = 0;
    for (int i = 0; i < line.count; ++i) {
        const LinePoint& p = line.points[size_t(i)];
        const int32_t qx = quantizePosition(p.x), qy = quantizePosition(p.y);
        if (i == 0) {
            w.u24(uint32_t(qx) & 0xffffffu), w.u24(uint32_t(qy) & 0xffffffu);
        } else {
            w.varint(zigzag(qx - px));
            w.varint(zigzag(qy - py));
        }
        px = qx, py = qy;
        writeFields(w, p, kFieldSize | kFieldAngle | kFieldShape | kFieldColour);
    }
}

bool readLine(Reader& r, Line& line, uint32_t& layer, uint32_t& previousId, std::string& why) {
    line = Line{};
    layer = r.varint();
    line.id = r.idDelta(previousId);
    line.texture = r.u16();
    line.count = r.u8();
    line.flags = kPrimitiveAlive;
    if (!r.ok)
        return true;
    if (line.count < 1 || line.count > kLineMaxPoints)
        return failWith(why, "line " + std::to_string(line.id) + " has " +
                                 std::to_string(line.count) + " points (1..64)");
    int32_t qx = 0, qy = 0;
    for (int i = 0; i < line.count && r.ok; ++i) {
        LinePoint& p = line.points[size_t(i)];
        if (i == 0) {
            qx = int32_t(r.u24() << 8) >> 8, qy = int32_t(r.u24() << 8) >> 8;
        } else {
            qx = clampPosition(int64_t(qx) + unzigzag(r.varint()));
            qy = clampPosition(int64_t(qy) + unzigzag(r.varint()));
        }
        p.x = dequantizePosition(qx), p.y = dequantizePosition(qy);
        readFields(r, p, kFieldSize | kFieldAngle | kFieldShape | kFieldColour);
    }
    return true;
}

void writeLineUpdate(Writer& w, const LineUpdate& u, uint32_t& previousId) {
    const Line& l = u.state;
    w.varint(u.layer);
    w.idDelta(l.id, previousId);
    w.u8(l.count);
    const uint64_t sent = u.points & (l.count >= 64 ? ~uint64_t(0) : (uint64_t(1) << l.count) - 1);
    w.u8(uint8_t(std::popcount(sent)));
    for (int i = 0; i < l.count; ++i) {
        if (!(sent >> i & 1))
            continue;
        const LinePoint& p = l.points[size_t(i)];
        const uint8_t mask = u.masks[size_t(i)] & kLinePointFields; // a new point's: all
        w.u8(uint8_t(i));
        w.u8(mask);
        if (mask & kFieldPosition)
            w.position(p.x, p.y);
        writeFields(w, p, mask);
    }
}

bool readLineUpdate(Reader& r, LineUpdate& u, uint32_t& previousId, std::string& why) {
    u = LineUpdate{};
    u.layer = r.varint();
    u.state.id = r.idDelta(previousId);
    u.state.count = r.u8();
    u.state.flags = kPrimitiveAlive;
    const int sent = r.u8();
    if (!r.ok)
        return true;
    if (u.state.count < 1 || u.state.count > kLineMaxPoints || sent > u.state.count)
        return failWith(why, "update of line " + std::to_string(u.state.id) + " has " +
                                 std::to_string(u.state.count) + " points, " +
                                 std::to_string(sent) + " sent");
    int last = -1;
    for (int k = 0; k < sent && r.ok; ++k) {
        const int i = r.u8();
        const uint8_t mask = r.u8();
        if (!r.ok)
            break;
        if (i <= last || i >= u.state.count)
            return failWith(why, "update of line " + std::to_string(u.state.id) +
                                     ": point indices not increasing below the count");
        if (mask & ~kLinePointFields)
            return failWith(why, "update of line " + std::to_string(u.state.id) +
                                     " has unknown field bits");
        last = i;
        u.points |= uint64_t(1) << i;
        u.masks[size_t(i)] = mask;
        LinePoint& p = u.state.points[size_t(i)];
        if (mask & kFieldPosition)
            p.x = r.coordinate(), p.y = r.coordinate();
        readFields(r, p, mask);
    }
    return true;
}

} // namespace wire
} // namespace npr
