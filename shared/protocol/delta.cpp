// The delta frame codec.
#include "protocol/delta.h"

#include "protocol/message.h"
#include "protocol/overlay.h"
#include "protocol/wire_codec.h"

#include <bit>

namespace npr {

static_assert(std::endian::native == std::endian::little,
              "the wire codecs copy little-endian words as they are");

namespace {

/// Header flags: which optional parts follow (absent lists cost nothing).
enum : uint8_t {
    kHasLayers = 1,
    kHasParameters = 2,
    kHasHash = 4,
    kHasCreated = 8,
    kHasChanges = 16,
    kHasRemoved = 32,
    kHasOverlay = 64
};
constexpr uint8_t kKnownFlags = 127;
constexpr size_t kHeader = 4 + 10 + 8 + 1;

void finish(const wire::Writer& w, std::vector<uint8_t>& out) {
    out.resize(size_t(w.p - out.data()));
    sealMessage(MessageType::Delta, out);
}

} // namespace

void encodeDelta(const DeltaView& d, std::vector<uint8_t>& out) {
    using namespace wire;
    const size_t layers = d.layers ? d.layers->size() : 0;
    const size_t worst = kWireHeaderSize + kHeader + 5 + layers * 10 + 12 + 5 +
                         d.parameters.size() + 5 + d.overlay.size() + 5 +
                         d.created.size() * kMaxCreated + 10 + d.updated.size() * kMaxUpdate + 5 +
                         d.removed.size() * 5;
    out.resize(worst);
    Writer w{out.data() + kWireHeaderSize};
    w.u32(d.session);
    w.varint64(d.frame);
    w.u8(uint8_t((d.layers ? kHasLayers : 0) | (d.parameters.empty() ? 0 : kHasParameters) |
                 (d.stateHash ? kHasHash : 0) | (d.created.empty() ? 0 : kHasCreated) |
                 (d.updated.empty() && d.removed.empty() ? 0 : kHasChanges) |
                 (d.removed.empty() ? 0 : kHasRemoved) | (d.hasOverlay ? kHasOverlay : 0)));
    if (d.stateHash)
        w.u64(d.stateHash);
    if (d.layers) {
        w.varint(uint32_t(layers));
        for (const WireLayer& l : *d.layers) {
            w.varint(l.id);
            w.u8(l.visible ? 1 : 0);
            w.f32(l.opacity);
        }
        for (float c : d.background)
            w.f32(c);
    }
    if (!d.parameters.empty()) {
        w.varint(uint32_t(d.parameters.size()));
        w.bytes(d.parameters.data(), d.parameters.size());
    }
    if (d.hasOverlay) {
        w.varint(uint32_t(d.overlay.size()));
        w.bytes(d.overlay.data(), d.overlay.size());
    }
    if (!d.created.empty())
        w.varint(uint32_t(d.created.size()));
    RecordPredictor predictor;
    for (size_t i = 0; i < d.created.size(); ++i)
        writePredicted(w, d.created[i], i < d.createdLayer.size() ? d.createdLayer[i] : d.layer,
                       predictor);
    if (d.updated.empty() && d.removed.empty())
        return finish(w, out);
    w.varint(d.layer);
    w.varint(uint32_t(d.updated.size()));
    uint32_t previous = 0;
    for (const PrimitiveUpdate& u : d.updated) {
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
    if (!d.removed.empty()) {
        w.varint(uint32_t(d.removed.size()));
        previous = 0;
        for (uint32_t id : d.removed)
            w.idDelta(id, previous);
    }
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
    uint8_t flags = 0;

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
        out.session = r.u32();
        out.frame = r.varint64();
        flags = r.u8();
        out.stateHash = flags & kHasHash ? r.u64() : 0;
        if (!r.ok)
            return fail("shorter than its header");
        if (flags & ~kKnownFlags)
            return fail("unknown flags " + std::to_string(flags));
        if ((flags & kHasRemoved) && !(flags & kHasChanges))
            return fail("removals without the changes part");
        out.hasLayers = flags & kHasLayers;
        out.hasParameters = flags & kHasParameters;
        out.hasOverlay = flags & kHasOverlay;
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
};

} // namespace

bool decodeDeltaPayload(std::span<const uint8_t> payload, DeltaFrame& out, std::string& error) {
    DeltaDecoder d{wire::Reader{payload.data(), payload.data() + payload.size()}, out, error};
    return d.header() && d.layers() &&
           d.bytes(out.hasParameters, "parameter byte", out.parameters) && d.overlay() &&
           d.created() && d.changes() && d.end();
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
