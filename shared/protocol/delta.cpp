// The delta frame codec.
#include "protocol/delta.h"

#include "protocol/line_wire.h"
#include "protocol/message.h"
#include "protocol/overlay.h"
#include "protocol/wire_codec.h"

#include <bit>

namespace npr {

static_assert(std::endian::native == std::endian::little,
              "the wire codecs copy little-endian words as they are");

namespace {

/// Header flags (a varint: one byte unless the overlay or lines follow): which optional parts
/// follow (absent lists cost nothing).
enum : uint16_t {
    kGlobal = 1,
    kHasCreated = 2,
    kHasChanges = 4,
    kHasRemoved = 8,
    kHasSum = 16,
    kHasCommit = 32,
    kHasLayers = 64,
    kHasOverlay = 128,
    kHasLines = 256,
    kKnownFlags = 511,
};
constexpr uint16_t kGlobalOnly = kHasLayers | kHasOverlay;
constexpr size_t kHeader = 2 + 10 + 10 + 16 + 2 + 5;

void finish(const wire::Writer& w, std::vector<uint8_t>& out) {
    out.resize(size_t(w.p - out.data()));
    sealMessage(MessageType::Delta, out);
}

bool hasLines(const DeltaView& d) {
    return !d.createdLines.empty() || !d.updatedLines.empty() || !d.removedLines.empty();
}

uint16_t flagsOf(const DeltaView& d) {
    uint16_t f = uint16_t((d.created.empty() ? 0 : kHasCreated) |
                          (d.updated.empty() && d.removed.empty() ? 0 : kHasChanges) |
                          (d.removed.empty() ? 0 : kHasRemoved) | (d.hasSum ? kHasSum : 0) |
                          (d.commitAll || !d.commits.empty() ? kHasCommit : 0) |
                          (hasLines(d) ? kHasLines : 0));
    if (d.global)
        f |= uint16_t(kGlobal | (d.layers ? kHasLayers : 0) | (d.hasOverlay ? kHasOverlay : 0));
    return f;
}

/// The lines: created ones whole, updates, then removals (in the part's layer).
void writeLines(wire::Writer& w, const DeltaView& d) {
    if (!hasLines(d))
        return;
    w.varint(uint32_t(d.createdLines.size()));
    uint32_t previous = 0;
    for (size_t i = 0; i < d.createdLines.size(); ++i)
        wire::writeLine(w, d.createdLines[i],
                        i < d.createdLineLayer.size() ? d.createdLineLayer[i] : d.layer, previous);
    w.varint(uint32_t(d.updatedLines.size()));
    previous = 0;
    for (const LineUpdate& u : d.updatedLines)
        wire::writeLineUpdate(w, u, previous);
    w.varint(uint32_t(d.removedLines.size()));
    if (!d.removedLines.empty())
        w.varint(d.layer);
    previous = 0;
    for (uint32_t id : d.removedLines)
        w.idDelta(id, previous);
}

/// The check, the commit, and the global part's layers and overlay.
void writeHead(wire::Writer& w, const DeltaView& d) {
    if (d.hasSum) {
        w.u64(d.sum);
        if (d.global)
            w.u64(d.headerDigest);
    }
    if (d.commitAll || !d.commits.empty()) {
        w.u16(uint16_t(d.session)); // the run's tag; snapshots carry all of it
        w.varint(d.commitAll ? 0 : uint32_t(d.commits.size()));
        if (!d.commitAll)
            for (uint32_t node : d.commits)
                w.varint(node);
    }
    if (d.global && d.layers) {
        w.varint(uint32_t(d.layers->size()));
        for (const WireLayer& l : *d.layers) {
            w.varint(l.id);
            w.u8(l.visible ? 1 : 0);
            w.f32(l.opacity);
        }
        for (float c : d.background)
            w.f32(c);
    }
    if (d.global && d.hasOverlay) {
        w.varint(uint32_t(d.overlay.size()));
        w.bytes(d.overlay.data(), d.overlay.size());
    }
}

void writeUpdate(wire::Writer& w, const PrimitiveUpdate& u, uint32_t& previous) {
    using namespace wire;
    const Primitive& p = u.state;
    const uint8_t mask = u.mask & kFieldAll;
    w.idDelta(p.id, previous);
    w.u8(mask);
    if (mask & kFieldPosition)
        w.position(p.x, p.y);
    if (mask & kFieldSize)
        w.u16(quantizeSize(p.size));
    if (mask & kFieldAngle)
        w.u16(quantizeAngle(p.angle));
    if (mask & kFieldShape)
        w.u16(quantizeShape(p.shape));
    if (mask & kFieldColour)
        w.u32(p.rgba);
    if (mask & kFieldStyle)
        w.u8(uint8_t(p.kind)), w.u16(p.texture);
}

/// Bytes written since `mark`, as an entry size (and the mark moved on).
uint16_t advance(const wire::Writer& w, const uint8_t*& mark) {
    const auto n = uint16_t(w.p - mark);
    mark = w.p;
    return n;
}

/// Created records, then the updates and removals of one layer.
void writeRecords(wire::Writer& w, const DeltaView& d, DeltaEntrySizes* sizes) {
    const uint8_t* mark = w.p;
    if (!d.created.empty())
        w.varint(uint32_t(d.created.size()));
    wire::RecordPredictor predictor;
    for (size_t i = 0; i < d.created.size(); ++i) {
        mark = w.p;
        writePredicted(w, d.created[i], i < d.createdLayer.size() ? d.createdLayer[i] : d.layer,
                       predictor);
        if (sizes)
            sizes->created.push_back(advance(w, mark));
    }
    if (d.updated.empty() && d.removed.empty())
        return;
    w.varint(d.layer);
    w.varint(uint32_t(d.updated.size()));
    uint32_t previous = 0;
    for (const PrimitiveUpdate& u : d.updated) {
        mark = w.p;
        writeUpdate(w, u, previous);
        if (sizes)
            sizes->updated.push_back(advance(w, mark));
    }
    if (d.removed.empty())
        return;
    w.varint(uint32_t(d.removed.size()));
    previous = 0;
    for (uint32_t id : d.removed) {
        mark = w.p;
        w.idDelta(id, previous);
        if (sizes)
            sizes->removed.push_back(advance(w, mark));
    }
}

} // namespace

void encodeDelta(const DeltaView& d, std::vector<uint8_t>& out, DeltaEntrySizes* sizes) {
    using namespace wire;
    if (sizes)
        sizes->created.clear(), sizes->updated.clear(), sizes->removed.clear();
    const size_t layers = d.global && d.layers ? d.layers->size() : 0;
    const size_t worst = kWireHeaderSize + kHeader + d.commits.size() * 5 + 5 + layers * 10 + 12 +
                         5 + d.overlay.size() + 5 + d.created.size() * kMaxCreated + 10 +
                         d.updated.size() * kMaxUpdate + 5 + d.removed.size() * 5 + 20 +
                         d.createdLines.size() * kMaxLineRecord +
                         d.updatedLines.size() * kMaxLineUpdate + d.removedLines.size() * 5;
    out.resize(worst);
    Writer w{out.data() + kWireHeaderSize};
    w.varint(flagsOf(d));
    w.varint64(d.frame);
    w.varint64(d.previous <= d.frame ? d.frame - d.previous : d.frame);
    writeHead(w, d);
    writeRecords(w, d, sizes);
    writeLines(w, d);
    finish(w, out);
}

bool decodeDelta(std::span<const uint8_t> bytes, DeltaFrame& out, std::string& error) {
    Message m;
    if (!decodeMessage(bytes, m, error))
        return false;
    if (m.type != MessageType::Delta)
        return error = std::string("expected a delta message, got ") + toString(m.type), false;
    return decodeDeltaPayload(m.payload, out, error);
}

namespace {

/// The parts of a delta payload in their order, each checked against the bytes left: a count
/// can be no larger than the bytes left could hold, so a lying count cannot make the decoder
/// allocate more than the message's own size.
struct DeltaDecoder {
    wire::Reader r;
    DeltaFrame& out;
    std::string& error;
    uint16_t flags = 0;

    bool fail(const std::string& what) {
        error = "delta frame: " + what;
        return false;
    }
    bool count(size_t minBytes, const char* what, size_t& n) {
        n = r.varint();
        if (!r.ok)
            return fail(std::string("truncated before the ") + what + " count");
        if (n > r.left() / minBytes)
            return fail(std::string(what) + " count " + std::to_string(n) +
                        " exceeds what the message holds");
        return true;
    }
    bool end() { return r.left() ? fail(std::to_string(r.left()) + " bytes after the end") : true; }

    bool header() {
        const uint32_t f = r.varint();
        flags = uint16_t(f);
        out.frame = r.varint64();
        const uint64_t back = r.varint64();
        if (!r.ok)
            return fail("shorter than its header");
        if (back > out.frame)
            return fail("a previous part before frame 0");
        if (f & ~uint32_t(kKnownFlags))
            return fail("unknown header flags");
        out.previous = out.frame - back;
        out.global = flags & kGlobal;
        if ((flags & kHasRemoved) && !(flags & kHasChanges))
            return fail("removals without the changes part");
        if (!out.global && (flags & kGlobalOnly))
            return fail("a region's part carries what only the global part may");
        out.hasLayers = flags & kHasLayers;
        out.hasOverlay = flags & kHasOverlay;
        out.hasSum = flags & kHasSum;
        out.commit = flags & kHasCommit;
        return true;
    }

    /// The check and the commit.
    bool checkAndCommit() {
        out.sum = out.hasSum ? r.u64() : 0;
        out.headerDigest = out.hasSum && out.global ? r.u64() : 0;
        out.session = 0;
        out.commitAll = false;
        out.commits.clear();
        if (!r.ok)
            return fail("truncated in the sums");
        if (!out.commit)
            return true;
        out.session = r.u16();
        size_t n = 0;
        if (!count(1, "commit", n))
            return false;
        out.commitAll = n == 0;
        out.commits.resize(n);
        for (uint32_t& node : out.commits)
            node = r.varint();
        if (!r.ok)
            return fail("truncated in the commit");
        return true;
    }

    bool layers() {
        out.layers.clear();
        if (!out.hasLayers)
            return true;
        size_t n = 0;
        if (!count(6, "layer", n))
            return false;
        out.layers.resize(n);
        for (WireLayer& l : out.layers) {
            l.id = r.varint();
            const uint8_t v = r.u8();
            l.opacity = r.f32();
            if (v > 1)
                return fail("layer visibility " + std::to_string(v) + " is not 0 or 1");
            if (!(l.opacity >= 0.0f && l.opacity <= 1.0f))
                return fail("layer opacity out of 0..1");
            l.visible = v == 1;
        }
        for (float& c : out.background)
            c = r.f32();
        if (!r.ok)
            return fail("truncated in the layer list");
        for (float c : out.background)
            if (!(c >= 0.0f && c <= 1.0f))
                return fail("background colour out of 0..1");
        return true;
    }

    /// A length-prefixed run of bytes (the parameter buffer, the overlay).
    bool bytes(bool present, const char* what, std::vector<uint8_t>& into) {
        into.clear();
        if (!present)
            return true;
        size_t n = 0;
        if (!count(1, what, n))
            return false;
        into.assign(r.p, r.p + n);
        r.p += n;
        return true;
    }

    bool overlay() {
        if (!bytes(out.hasOverlay, "overlay byte", out.overlay))
            return false;
        Overlay check;
        std::string why;
        if (!out.overlay.empty() && !decodeOverlay(out.overlay, check, why))
            return fail(why);
        return true;
    }

    bool created() {
        size_t n = 0;
        if ((flags & kHasCreated) && !count(5, "created primitive", n))
            return false; // the smallest record: flags, dx, dy, colour
        out.created.resize(n);
        out.createdLayer.resize(n);
        wire::RecordPredictor predictor;
        for (size_t i = 0; i < n; ++i)
            if (!wire::readPredicted(r, out.created[i], out.createdLayer[i], predictor))
                return fail("created primitive " + std::to_string(i) + " has an unknown kind");
        if (!r.ok)
            return fail("truncated in the created primitives");
        return true;
    }

    bool update(size_t i, uint32_t& previous) {
        using namespace wire;
        PrimitiveUpdate& u = out.updated[i];
        Primitive& p = u.state;
        p.id = r.idDelta(previous);
        const uint8_t mask = r.u8();
        if (mask & ~kFieldAll)
            return fail("update " + std::to_string(i) + " has unknown field bits");
        u.mask = mask;
        if (mask & kFieldPosition)
            p.x = r.coordinate(), p.y = r.coordinate();
        if (mask & kFieldSize)
            p.size = dequantizeSize(r.u16());
        if (mask & kFieldAngle)
            p.angle = dequantizeAngle(r.u16());
        if (mask & kFieldShape)
            p.shape = dequantizeShape(r.u16());
        if (mask & kFieldColour)
            p.rgba = r.u32();
        if (mask & kFieldStyle) {
            const uint8_t kind = r.u8();
            if (kind >= kPrimitiveKindCount)
                return fail("update " + std::to_string(i) + " has an unknown kind");
            p.kind = PrimitiveKind(kind);
            p.texture = r.u16();
        }
        return true;
    }

    /// The changes of one layer: updates with their field masks, then removals.
    bool changes() {
        out.layer = 0;
        out.updated.clear();
        out.removed.clear();
        if (!(flags & kHasChanges))
            return true;
        out.layer = r.varint();
        size_t n = 0;
        if (!count(2, "update", n))
            return false;
        out.updated.resize(n);
        uint32_t previous = 0;
        for (size_t i = 0; i < n; ++i)
            if (!update(i, previous))
                return false;
        if (!r.ok)
            return fail("truncated in the updates");
        n = 0;
        if ((flags & kHasRemoved) && !count(1, "removal", n))
            return false;
        out.removed.resize(n);
        previous = 0;
        for (uint32_t& id : out.removed)
            id = r.idDelta(previous);
        if (!r.ok)
            return fail("truncated in the removals");
        return true;
    }

    bool lines() {
        out.createdLines.clear();
        out.createdLineLayer.clear();
        out.updatedLines.clear();
        out.removedLines.clear();
        if (!(flags & kHasLines))
            return true;
        std::string why;
        size_t n = 0;
        if (!count(14, "created line", n))
            return false;
        out.createdLines.resize(n);
        out.createdLineLayer.resize(n);
        uint32_t previous = 0;
        for (size_t i = 0; i < n; ++i)
            if (!wire::readLine(r, out.createdLines[i], out.createdLineLayer[i], previous, why))
                return fail(why);
        if (!r.ok || !count(4, "line update", n))
            return r.ok ? false : fail("truncated in the created lines");
        out.updatedLines.resize(n);
        previous = 0;
        for (size_t i = 0; i < n; ++i)
            if (!wire::readLineUpdate(r, out.updatedLines[i], previous, why))
                return fail(why);
        if (!r.ok || !count(1, "line removal", n))
            return r.ok ? false : fail("truncated in the line updates");
        if (n) {
            const uint32_t layer = r.varint();
            if ((flags & kHasChanges) && layer != out.layer)
                return fail("line removals in another layer than the changes'");
            out.layer = layer;
        }
        out.removedLines.resize(n);
        previous = 0;
        for (uint32_t& id : out.removedLines)
            id = r.idDelta(previous);
        if (!r.ok)
            return fail("truncated in the line removals");
        if (n == 0 && out.createdLines.empty() && out.updatedLines.empty())
            return fail("a lines part with no lines");
        return true;
    }
};

} // namespace

bool decodeDeltaPayload(std::span<const uint8_t> payload, DeltaFrame& out, std::string& error) {
    DeltaDecoder d{wire::Reader{payload.data(), payload.data() + payload.size()}, out, error};
    return d.header() && d.checkAndCommit() && d.layers() && d.overlay() && d.created() &&
           d.changes() && d.lines() && d.end();
}

void applyUpdate(Primitive& record, const PrimitiveUpdate& u) {
    const Primitive& p = u.state;
    if (u.mask & kFieldPosition)
        record.x = p.x, record.y = p.y;
    if (u.mask & kFieldSize)
        record.size = p.size;
    if (u.mask & kFieldAngle)
        record.angle = p.angle;
    if (u.mask & kFieldShape)
        record.shape = p.shape;
    if (u.mask & kFieldColour)
        record.rgba = p.rgba;
    if (u.mask & kFieldStyle)
        record.kind = p.kind, record.texture = p.texture;
}

} // namespace npr
