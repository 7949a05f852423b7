// Wall calibrations: from the layout, from and to MPCDI.
#include "calibration/wall_calibration.h"

#include "core/error.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <optional>

namespace npr::calib {

const TileCalibration* WallCalibration::tile(int id) const {
    for (const auto& t : tiles)
        if (t.tile == id)
            return &t;
    return nullptr;
}

namespace {

Response responseOf(const CalibrationConfig& c) {
    return c.response.empty() ? Response::gamma(c.gamma) : Response::load(c.response);
}

int mapSize(int output, double scale) {
    return std::max(2, int(std::lround(output * scale)));
}

} // namespace

WallCalibration layoutCalibration(const WallConfig& wall,
                                  const std::vector<std::pair<int, TileWarp>>& warps) {
    const CalibrationConfig& c = wall.calibration;
    // The canvas tiles blend among themselves; a tile given over to a buffer shows a picture
    // of its own and blends with none (alone, its map is 1 everywhere).
    std::vector<CanvasRect> rects, canvasRects;
    std::vector<size_t> slot(wall.tiles.size(), 0); // a tile's index in its layout
    for (const TileConfig& t : wall.tiles) {
        rects.push_back({double(t.x), double(t.y), double(t.width), double(t.height)});
        if (t.showBuffer < 0)
            slot[rects.size() - 1] = canvasRects.size(), canvasRects.push_back(rects.back());
    }
    const BlendParams params{c.blendA, c.blendP, c.blackLevel};
    const BlendLayout layout(canvasRects.empty() ? rects : canvasRects, params);
    const Response response = responseOf(c);
    WallCalibration out;
    out.source = "layout";
    for (size_t i = 0; i < wall.tiles.size(); ++i) {
        const TileConfig& t = wall.tiles[i];
        TileCalibration tc;
        tc.tile = t.id;
        tc.region = t.region;
        tc.rect = rects[i];
        tc.outputWidth = t.outputWidth, tc.outputHeight = t.outputHeight;
        for (const auto& [id, w] : warps)
            if (id == t.id)
                tc.warp = w;
        const int mw = mapSize(t.outputWidth, c.mapScale), mh = mapSize(t.outputHeight, c.mapScale);
        const std::optional<BlendLayout> alone =
            t.showBuffer >= 0 ? std::optional<BlendLayout>(BlendLayout({rects[i]}, params))
                              : std::nullopt;
        const BlendLayout& blend = alone ? *alone : layout;
        const size_t k = alone ? 0 : slot[i];
        tc.alpha = blend.alphaMap(k, tc.warp, mw, mh);
        if (c.blackLevel > 0)
            tc.beta = blend.betaMap(k, tc.warp, mw, mh);
        tc.response = response;
        tc.contentGamma = c.contentGamma;
        out.tiles.push_back(std::move(tc));
    }
    return out;
}

CanvasRect regionRect(const MpcdiRegion& r, int canvasWidth, int canvasHeight) {
    return {r.x * canvasWidth, r.y * canvasHeight, r.xSize * canvasWidth, r.ySize * canvasHeight};
}

namespace {

// A 3D profile's warps hold points in space: a flat table takes them only when every z is unset.
void checkWarpsAreFlat(const MpcdiDocument& d, std::vector<std::string>& problems) {
    if (d.profile == "2d")
        return;
    bool flat = true;
    for (const auto& fs : d.filesets)
        flat &= fs.warp.has_value() && fs.warp->values != WarpValues::Auto &&
                !fs.warp->map.values.empty() && std::isnan(fs.warp->map.values[2]);
    if (!flat)
        problems.push_back("profile " + d.profile +
                           " warps hold 3D points; a flat table needs the 2d profile");
}

/// The ids of every region of the document, comma separated.
std::string regionIds(const MpcdiDocument& d) {
    std::string ids;
    for (const auto& b : d.buffers)
        for (const auto& reg : b.regions)
            ids += (ids.empty() ? "" : ", ") + reg.id;
    return ids;
}

/// More than a canvas pixel apart on any side.
bool rectsDiffer(const CanvasRect& a, const CanvasRect& b) {
    return std::abs(a.x - b.x) > 1 || std::abs(a.y - b.y) > 1 || std::abs(a.width - b.width) > 1 ||
           std::abs(a.height - b.height) > 1;
}

std::string rectMismatch(const CanvasRect& region, const TileConfig& t) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the region covers %.0f,%.0f %.0fx%.0f of the canvas, the tile's rect is %d,%d "
                  "%dx%d (import the file again)",
                  region.x, region.y, region.width, region.height, t.x, t.y, t.width, t.height);
    return text;
}

std::string resolutionMismatch(const MpcdiRegion& r, const TileConfig& t) {
    return "the region is " + std::to_string(r.xResolution) + "x" + std::to_string(r.yResolution) +
           " projector pixels, the tile's output " + std::to_string(t.outputWidth) + "x" +
           std::to_string(t.outputHeight);
}

/// The warp's nodes as a mesh in region coordinates, y down (MPCDI's coordinates have y up).
WarpMesh meshOf(const MpcdiWarp& w, const MpcdiRegion& r) {
    const FloatMap& m = w.map;
    WarpMesh mesh;
    mesh.width = m.width, mesh.height = m.height;
    mesh.interpolation = w.interpolation == "cubic" ? Interpolation::Cubic : Interpolation::Linear;
    mesh.nodes.resize(size_t(m.width) * size_t(m.height));
    for (int j = 0; j < m.height; ++j)
        for (int i = 0; i < m.width; ++i) {
            float u = m.at(i, j, 0), v = m.at(i, j, 1);
            switch (w.values) {
            case WarpValues::Offset:
                u += float(i) / float(m.width - 1);
                v += 1 - float(j) / float(m.height - 1);
                break;
            case WarpValues::Buffer:
                u = float((u - r.x) / r.xSize);
                v = float((v - (1 - r.y - r.ySize)) / r.ySize);
                break;
            default:
                break;
            }
            mesh.nodes[size_t(j) * size_t(m.width) + size_t(i)] = {u, 1 - v};
        }
    return mesh;
}

/// Every node within 1e-6 of where the identity puts it.
bool isIdentity(const WarpMesh& mesh) {
    bool identity = true;
    for (int j = 0; j < mesh.height && identity; ++j)
        for (int i = 0; i < mesh.width && identity; ++i) {
            const glm::vec2 n = mesh.nodes[size_t(j) * size_t(mesh.width) + size_t(i)];
            identity = std::abs(n.x - float(i) / float(mesh.width - 1)) < 1e-6f &&
                       std::abs(n.y - float(j) / float(mesh.height - 1)) < 1e-6f;
        }
    return identity;
}

/// One value per texel: the mean of its components.
Map meanOfComponents(const MpcdiMap& mm) {
    Map out;
    out.width = mm.width, out.height = mm.height;
    out.values.resize(size_t(mm.width) * size_t(mm.height));
    for (size_t p = 0; p < out.values.size(); ++p) {
        float s = 0;
        for (int k = 0; k < mm.componentDepth; ++k)
            s += mm.values[p * size_t(mm.componentDepth) + size_t(k)];
        out.values[p] = s / float(mm.componentDepth);
    }
    return out;
}

} // namespace

WallCalibration fromMpcdi(const MpcdiDocument& d, const WallConfig& wall, const std::string& source,
                          bool rectsFromFile) {
    std::vector<std::string> problems;
    checkWarpsAreFlat(d, problems);
    const CalibrationConfig& c = wall.calibration;
    Response response = Response::gamma(c.gamma);
    try {
        response = responseOf(c);
    } catch (const InputError& e) {
        problems.push_back(e.what());
    }
    WallCalibration out;
    out.source = source;
    for (const TileConfig& t : wall.tiles) {
        const std::string where =
            "tile " + std::to_string(t.id) + " (region \"" + t.region + "\"): ";
        const MpcdiRegion* r = d.region(t.region);
        if (!r) {
            problems.push_back(where + "no such region in the file (its regions: " + regionIds(d) +
                               ")");
            continue;
        }
        TileCalibration tc;
        tc.tile = t.id;
        tc.region = t.region;
        tc.outputWidth = t.outputWidth, tc.outputHeight = t.outputHeight;
        tc.rect = regionRect(*r, wall.canvasWidth, wall.canvasHeight);
        const CanvasRect own{double(t.x), double(t.y), double(t.width), double(t.height)};
        if (!rectsFromFile && rectsDiffer(tc.rect, own))
            problems.push_back(where + rectMismatch(tc.rect, t));
        if (!rectsFromFile)
            tc.rect = own;
        if (r->xResolution != t.outputWidth || r->yResolution != t.outputHeight)
            problems.push_back(where + resolutionMismatch(*r, t));
        const MpcdiFileset* fs = d.fileset(t.region);
        if (!fs || !fs->warp || fs->warp->map.values.empty()) {
            problems.push_back(where + "has no geometry warp");
            continue;
        }
        WarpMesh mesh = meshOf(*fs->warp, *r);
        // An identity mesh is drawn as the identity (exact, and no mesh lookups per pixel).
        tc.warp = isIdentity(mesh) ? TileWarp::identity() : TileWarp::fromMesh(std::move(mesh));
        if (fs->alpha)
            tc.alpha = meanOfComponents(*fs->alpha);
        else
            spdlog::warn("{}: {}no alpha map: drawn unblended", source, where);
        if (fs->beta)
            tc.beta = meanOfComponents(*fs->beta);
        tc.response = response;
        if (c.response.empty() && r->encodeGamma)
            tc.response = Response::gamma(*r->encodeGamma);
        tc.contentGamma = r->decodeGamma.value_or(c.contentGamma);
        out.tiles.push_back(std::move(tc));
    }
    throwIfProblems(source, problems);
    return out;
}

WallCalibration loadWallCalibration(const WallConfig& wall) {
    const CalibrationConfig& c = wall.calibration;
    if (c.mpcdi.empty())
        return layoutCalibration(wall);
    MpcdiReadOptions o;
    o.strict = !c.mpcdiLenient;
    o.pfmRowOrder = c.pfmTopFirst ? RowOrder::TopToBottom : RowOrder::BottomToTop;
    const MpcdiDocument d = readMpcdi(c.mpcdi, o);
    for (const auto& v : d.violations)
        spdlog::warn("{}: {}", c.mpcdi.string(), v);
    return fromMpcdi(d, wall, c.mpcdi.string());
}

MpcdiDocument toMpcdi(const WallCalibration& cal, const WallConfig& wall, int meshStep) {
    MpcdiDocument d;
    d.profile = "2d";
    d.geometryLevel = 1;
    d.colorLevel = 2;
    MpcdiBuffer b;
    b.id = "canvas";
    b.xResolution = wall.canvasWidth, b.yResolution = wall.canvasHeight;
    for (const TileCalibration& t : cal.tiles) {
        MpcdiRegion r;
        r.id = t.region;
        r.x = t.rect.x / wall.canvasWidth, r.y = t.rect.y / wall.canvasHeight;
        r.xSize = t.rect.width / wall.canvasWidth, r.ySize = t.rect.height / wall.canvasHeight;
        r.xResolution = t.outputWidth, r.yResolution = t.outputHeight;
        r.decodeGamma = t.contentGamma;
        if (t.response.isGamma())
            r.encodeGamma = t.response.gammaValue();
        b.regions.push_back(r);

        MpcdiFileset fs;
        fs.region = t.region;
        const int gw = t.warp.kind == TileWarp::Kind::Mesh
                           ? t.warp.mesh.width
                           : std::max(2, t.outputWidth / meshStep + 1);
        const int gh = t.warp.kind == TileWarp::Kind::Mesh
                           ? t.warp.mesh.height
                           : std::max(2, t.outputHeight / meshStep + 1);
        const WarpMesh mesh = t.warp.toMesh(gw, gh);
        MpcdiWarp w;
        w.path = t.region + "_warp.pfm";
        w.interpolation = mesh.interpolation == Interpolation::Cubic ? "cubic" : "linear";
        w.map.width = gw, w.map.height = gh, w.map.channels = 3;
        for (const glm::vec2& n : mesh.nodes)
            w.map.values.insert(w.map.values.end(), {n.x, 1 - n.y, std::nanf("")});
        fs.warp = std::move(w);
        const auto map = [&](const Map& m, const std::string& suffix, bool alpha) {
            MpcdiMap out;
            out.path = t.region + suffix;
            out.bitDepth = 16, out.componentDepth = 1;
            out.gammaEmbedded = alpha ? 2.2 : 1.0;
            out.width = m.width, out.height = m.height;
            out.values = m.values;
            return out;
        };
        if (!t.alpha.values.empty())
            fs.alpha = map(t.alpha, "_alpha.png", true);
        if (!t.beta.values.empty())
            fs.beta = map(t.beta, "_beta.png", false);
        d.filesets.push_back(std::move(fs));
    }
    d.buffers.push_back(std::move(b));
    return d;
}

} // namespace npr::calib
