// The snapshot codec and the replicated-state hash.
#include "protocol/snapshot.h"

#include "protocol/overlay.h"

#include "protocol/line_wire.h"
#include "protocol/message.h"
#include "protocol/wire_codec.h"

#include <xxhash.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

namespace npr {

namespace {

constexpr size_t kSnapshotHeader = 4 + 8 + 4;
constexpr size_t kSnapshotMaxBody = size_t(64) << 20;

bool failSnapshot(std::string& error, const std::string& what) {
    error = "snapshot: " + what;
    return false;
}

// The payload's header (session, frame, body size) into `s`, its zstd body into `body`.
bool readHeaderAndInflate(std::span<const uint8_t> payload, Snapshot& s, std::vector<uint8_t>& body,
                          std::string& error) {
    using namespace wire;
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    Reader h{payload.data(), payload.data() + payload.size()};
    s.session = h.u32();
    s.frame = h.u64();
    const uint32_t rawSize = h.u32();
    if (!h.ok)
        return fail("shorter than its header");
    // 64 MiB of body is some six million primitives; a larger one is refused before it can
    // make the node allocate several times that.
    if (rawSize > kSnapshotMaxBody)
        return fail("body of " + std::to_string(rawSize) + " bytes exceeds the limit");
    const unsigned long long declared = ZSTD_getFrameContentSize(h.p, h.left());
    if (declared != rawSize)
        return fail("compressed body does not declare its size of " + std::to_string(rawSize) +
                    " bytes");
    body.resize(rawSize);
    const size_t got = ZSTD_decompress(body.data(), body.size(), h.p, h.left());
    if (ZSTD_isError(got))
        return fail(std::string("zstd: ") + ZSTD_getErrorName(got));
    if (got != rawSize)
        return fail("body decompressed to " + std::to_string(got) + " bytes, not " +
                    std::to_string(rawSize));
    return true;
}

// Every layer's records, the last part of the body, in the order of s.layers.
bool readLayerRecords(wire::Reader& r, Snapshot& s, std::string& error) {
    using namespace wire;
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    s.records.resize(s.layers.size());
    for (size_t i = 0; i < s.layers.size(); ++i) {
        size_t n = r.varint();
        if (!r.ok || n > r.left() / 5)
            return fail("layer " + std::to_string(s.layers[i].id) +
                        ": record count exceeds what the body holds");
        auto& records = s.records[i];
        records.resize(n);
        RecordPredictor predictor;
        for (size_t k = 0; k < n; ++k) {
            const uint32_t before = predictor.id;
            uint32_t layer = 0;
            if (!readPredicted(r, records[k], layer, predictor) || layer != 0)
                return fail("layer " + std::to_string(s.layers[i].id) + ": unknown primitive kind");
            if (k > 0 && records[k].id <= before)
                return fail("layer " + std::to_string(s.layers[i].id) + ": ids not increasing");
        }
        if (!r.ok)
            return fail("truncated in layer " + std::to_string(s.layers[i].id));
    }
    return true;
}

// Every layer's lines, after the records, in the order of s.layers.
bool readLayerLines(wire::Reader& r, Snapshot& s, std::string& error) {
    using namespace wire;
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    s.lines.resize(s.layers.size());
    for (size_t i = 0; i < s.layers.size(); ++i) {
        const std::string where = "layer " + std::to_string(s.layers[i].id);
        size_t n = r.varint();
        if (!r.ok || n > r.left() / 14)
            return fail(where + ": line count exceeds what the body holds");
        auto& lines = s.lines[i];
        lines.resize(n);
        uint32_t previous = 0;
        for (size_t k = 0; k < n; ++k) {
            uint32_t layer = 0;
            std::string why;
            if (!readLine(r, lines[k], layer, previous, why))
                return fail(where + ": " + why);
            if (layer != 0)
                return fail(where + ": a line names a layer");
            if (k > 0 && lines[k].id <= lines[k - 1].id)
                return fail(where + ": line ids not increasing");
        }
        if (!r.ok)
            return fail("truncated in the lines of " + where);
    }
    return true;
}

void writeRegions(wire::Writer& w, const Snapshot& s) {
    w.u8(s.gridIncluded ? 1 : 0);
    w.u64(s.gridIncluded ? s.grid.digest() : s.gridDigest);
    const auto& classes = s.gridIncluded ? s.grid.classes() : std::vector<RegionClass>{};
    w.varint(uint32_t(classes.size()));
    for (const RegionClass& c : classes) {
        w.f32(c.margin);
        for (const auto* cuts : {&c.xCuts, &c.yCuts}) {
            w.varint(uint32_t(cuts->size()));
            for (float v : *cuts)
                w.f32(v);
        }
    }
    if (s.gridIncluded) {
        w.varint(uint32_t(s.grid.cellRegions().size()));
        for (uint32_t r : s.grid.cellRegions())
            w.varint(r);
    }
    w.varint(uint32_t(s.regions.size()));
    uint32_t previous = 0;
    for (uint32_t r : s.regions)
        w.idDelta(r, previous);
    for (size_t i = 0; i <= s.regions.size(); ++i) {
        w.u64(i < s.sums.size() ? s.sums[i] : 0);
        w.varint64(i < s.versions.size() ? s.versions[i] : 0);
    }
}

bool readGrid(wire::Reader& r, Snapshot& s, std::string& error) {
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    const uint8_t included = r.u8();
    s.gridDigest = r.u64();
    if (!r.ok || included > 1)
        return fail("the grid's flag is neither 0 nor 1");
    s.gridIncluded = included == 1;
    if (!s.gridIncluded) {
        if (r.varint() != 0 || !r.ok)
            return fail("a grid left out with classes");
        s.grid = RegionGrid();
        return true;
    }
    size_t n = r.varint();
    if (!r.ok || n > RegionGrid::kMaxClasses)
        return fail("region class count out of range");
    std::vector<RegionClass> classes(n);
    for (RegionClass& c : classes) {
        c.margin = r.f32();
        for (auto* cuts : {&c.xCuts, &c.yCuts}) {
            const size_t k = r.varint();
            if (!r.ok || k > r.left() / 4)
                return fail("region cuts run past the end");
            cuts->resize(k);
            for (float& v : *cuts)
                v = r.f32();
        }
    }
    const size_t cells = r.varint();
    if (!r.ok || cells > r.left() || cells > RegionGrid::kMaxCells)
        return fail("the grid's cell count is out of range");
    std::vector<uint32_t> cellRegions(cells);
    for (uint32_t& region : cellRegions)
        region = r.varint();
    if (!r.ok)
        return fail("truncated in the region grid");
    try {
        s.grid = RegionGrid::fromClasses(std::move(classes), std::move(cellRegions));
    } catch (const std::invalid_argument& e) {
        return fail(e.what());
    }
    if (s.grid.digest() != s.gridDigest)
        return fail("the grid does not match its digest");
    return true;
}

// The grid, the regions held, their sums and versions.
bool readRegions(wire::Reader& r, Snapshot& s, std::string& error) {
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    if (!readGrid(r, s, error))
        return false;
    const size_t n = r.varint();
    const size_t limit = s.gridIncluded ? s.grid.count() : RegionGrid::kMaxRegions;
    if (!r.ok || n > limit || n > r.left())
        return fail("the count of regions held is out of range");
    s.regions.resize(n);
    uint32_t previous = 0;
    for (size_t i = 0; i < n; ++i) {
        s.regions[i] = r.idDelta(previous);
        if (s.regions[i] >= limit || (i > 0 && s.regions[i] <= s.regions[i - 1]))
            return fail("the regions held are not increasing regions of the grid");
    }
    if (!r.ok || (n + 1) > r.left() / 9)
        return fail("region sums run past the end");
    s.sums.resize(n + 1);
    s.versions.resize(n + 1);
    for (size_t i = 0; i <= n; ++i) {
        s.sums[i] = r.u64();
        s.versions[i] = r.varint64();
        if (s.versions[i] > s.frame)
            return fail("a region's last part is after the snapshot's frame");
    }
    return r.ok || fail("truncated in the region sums");
}

} // namespace

std::vector<uint8_t> encodeSnapshot(const Snapshot& s, int zstdLevel) {
    using namespace wire;
    size_t records = 0, lines = 0;
    for (const auto& layer : s.records)
        records += layer.size();
    for (const auto& layer : s.lines)
        lines += layer.size();
    size_t grid = 10 + s.grid.cellRegions().size() * 5;
    for (const RegionClass& c : s.grid.classes())
        grid += 14 + (c.xCuts.size() + c.yCuts.size()) * 4;
    std::vector<uint8_t> body(8 + 5 + s.scene.size() + 5 + s.layers.size() * 10 + 12 + 5 +
                              s.overlay.size() + grid + 5 + s.regions.size() * 5 +
                              (s.regions.size() + 1) * 18 + s.layers.size() * 5 +
                              records * kMaxCreated + s.layers.size() * 5 + lines * kMaxLineRecord);
    Writer w{body.data()};
    w.u32(uint32_t(s.canvasWidth));
    w.u32(uint32_t(s.canvasHeight));
    w.varint(uint32_t(s.scene.size()));
    w.bytes(s.scene.data(), s.scene.size());
    w.varint(uint32_t(s.layers.size()));
    for (const WireLayer& l : s.layers) {
        w.varint(l.id);
        w.u8(l.visible ? 1 : 0);
        w.f32(l.opacity);
    }
    for (float c : s.background)
        w.f32(c);
    w.varint(uint32_t(s.overlay.size()));
    w.bytes(s.overlay.data(), s.overlay.size());
    writeRegions(w, s);
    for (size_t i = 0; i < s.layers.size(); ++i) {
        const std::span<const Primitive> layer = i < s.records.size()
                                                     ? std::span<const Primitive>(s.records[i])
                                                     : std::span<const Primitive>();
        w.varint(uint32_t(layer.size()));
        RecordPredictor predictor;
        for (const Primitive& p : layer)
            writePredicted(w, p, 0, predictor);
    }
    for (size_t i = 0; i < s.layers.size(); ++i) {
        const std::span<const Line> layer =
            i < s.lines.size() ? std::span<const Line>(s.lines[i]) : std::span<const Line>();
        w.varint(uint32_t(layer.size()));
        uint32_t previous = 0;
        for (const Line& l : layer)
            writeLine(w, l, 0, previous);
    }
    body.resize(size_t(w.p - body.data()));

    std::vector<uint8_t> out(kWireHeaderSize + kSnapshotHeader + ZSTD_compressBound(body.size()));
    Writer h{out.data() + kWireHeaderSize};
    h.u32(s.session);
    h.u64(s.frame);
    h.u32(uint32_t(body.size()));
    const size_t packed = ZSTD_compress(out.data() + kWireHeaderSize + kSnapshotHeader,
                                        out.size() - kWireHeaderSize - kSnapshotHeader, body.data(),
                                        body.size(), zstdLevel);
    if (ZSTD_isError(packed))
        throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(packed));
    out.resize(kWireHeaderSize + kSnapshotHeader + packed);
    sealMessage(MessageType::Snapshot, out);
    return out;
}

bool decodeSnapshot(std::span<const uint8_t> bytes, Snapshot& out, std::string& error) {
    using namespace wire;
    const auto fail = [&](const std::string& what) { return failSnapshot(error, what); };
    Message m;
    if (!decodeMessage(bytes, m, error))
        return false;
    if (m.type != MessageType::Snapshot)
        return fail(std::string("expected a snapshot message, got ") + toString(m.type));
    Snapshot s;
    std::vector<uint8_t> body;
    if (!readHeaderAndInflate(m.payload, s, body, error))
        return false;

    Reader r{body.data(), body.data() + body.size()};
    s.canvasWidth = int(r.u32());
    s.canvasHeight = int(r.u32());
    if (!r.ok || s.canvasWidth <= 0 || s.canvasHeight <= 0 || s.canvasWidth > 65536 ||
        s.canvasHeight > 65536)
        return fail("canvas size out of range");
    size_t n = r.varint();
    if (!r.ok || n > r.left())
        return fail("scene text runs past the end");
    s.scene.assign(reinterpret_cast<const char*>(r.p), n);
    r.p += n;
    n = r.varint();
    if (!r.ok || n > r.left() / 6)
        return fail("layer count exceeds what the body holds");
    s.layers.resize(n);
    for (WireLayer& l : s.layers) {
        l.id = r.varint();
        const uint8_t v = r.u8();
        l.opacity = r.f32();
        if (v > 1 || !(l.opacity >= 0.0f && l.opacity <= 1.0f))
            return fail("layer visibility or opacity out of range");
        l.visible = v == 1;
    }
    for (float& c : s.background)
        c = r.f32();
    for (float c : s.background)
        if (!(c >= 0.0f && c <= 1.0f))
            return fail("background colour out of 0..1");
    n = r.varint();
    if (!r.ok || n > r.left())
        return fail("overlay bytes run past the end");
    s.overlay.assign(r.p, r.p + n);
    r.p += n;
    if (!s.overlay.empty()) {
        Overlay check;
        std::string why;
        if (!decodeOverlay(s.overlay, check, why))
            return fail(why);
    }
    if (!readRegions(r, s, error) || !readLayerRecords(r, s, error) || !readLayerLines(r, s, error))
        return false;
    if (r.left())
        return fail(std::to_string(r.left()) + " bytes after the end");
    out = std::move(s);
    return true;
}

uint64_t headerDigest(std::span<const WireLayer> layers, const std::array<float, 3>& background,
                      std::span<const uint8_t> overlay) {
    XXH3_state_t* st = XXH3_createState();
    XXH3_64bits_reset(st);
    for (const WireLayer& l : layers) {
        const uint8_t v = l.visible;
        XXH3_64bits_update(st, &l.id, 4);
        XXH3_64bits_update(st, &v, 1);
        XXH3_64bits_update(st, &l.opacity, 4);
    }
    XXH3_64bits_update(st, background.data(), sizeof background);
    const uint64_t n = overlay.size();
    XXH3_64bits_update(st, &n, 8);
    XXH3_64bits_update(st, overlay.data(), overlay.size());
    const uint64_t digest = XXH3_64bits_digest(st);
    XXH3_freeState(st);
    return digest;
}

} // namespace npr
