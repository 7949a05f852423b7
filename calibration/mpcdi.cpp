// MPCDI reading (strict and lenient) and writing.
#include "calibration/mpcdi.h"

#include "calibration/zip_archive.h"
#include "core/error.h"
#include "image/image_io.h"

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>

namespace npr::calib {

const MpcdiRegion* MpcdiDocument::region(const std::string& id) const {
    for (const auto& b : buffers)
        for (const auto& r : b.regions)
            if (r.id == id)
                return &r;
    return nullptr;
}

const MpcdiFileset* MpcdiDocument::fileset(const std::string& id) const {
    for (const auto& f : filesets)
        if (f.region == id)
            return &f;
    return nullptr;
}

namespace {

bool equalNoCase(const char* a, const char* b) {
    for (; *a && *b; ++a, ++b)
        if (std::tolower(static_cast<unsigned char>(*a)) !=
            std::tolower(static_cast<unsigned char>(*b)))
            return false;
    return *a == *b;
}

// The standard's names are case-insensitive (files in the wild write Xresolution, xsize).
pugi::xml_attribute attribute(const pugi::xml_node& n, const char* name) {
    for (auto a : n.attributes())
        if (equalNoCase(a.name(), name))
            return a;
    return {};
}
pugi::xml_node child(const pugi::xml_node& n, const char* name) {
    for (auto c : n.children())
        if (c.type() == pugi::node_element && equalNoCase(c.name(), name))
            return c;
    return {};
}
std::string trimmed(const char* s) {
    std::string t(s);
    const auto b = t.find_first_not_of(" \t\r\n"), e = t.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
}
std::optional<double> number(const std::string& s) {
    if (s.empty())
        return {};
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v))
        return {};
    return v;
}
/// A number from a file, as a message shows it (never cast: it may be any size).
std::string shown(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}
std::optional<int> integer(const std::string& s) {
    const auto v = number(s);
    if (!v || *v != std::floor(*v) || std::abs(*v) > 1e9)
        return {};
    return int(*v);
}

class Parser {
  public:
    Parser(std::string source, bool) : source_(std::move(source)) {}
    std::vector<std::string> violations;

    MpcdiDocument parse(std::span<const uint8_t> xml) {
        MpcdiDocument d;
        pugi::xml_document doc;
        const pugi::xml_parse_result parsed =
            doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_auto);
        if (!parsed)
            throw InputError(source_, std::string("mpcdi.xml is not XML: ") + parsed.description() +
                                          " at byte " + std::to_string(parsed.offset));
        pugi::xml_node root = doc.document_element();
        if (!equalNoCase(root.name(), "MPCDI"))
            throw InputError(source_,
                             std::string("the XML's root is <") + root.name() + ">, not <MPCDI>");
        header(root, d);
        display(child(root, "display"), d);
        const std::vector<std::string> ids = regionIds(d);
        files(child(root, "files"), ids, d);
        for (const auto& id : ids)
            if (!d.fileset(id))
                violation("region \"" + id + "\" has no fileset");
        return d;
    }

    void violation(std::string v) { violations.push_back(std::move(v)); }

  private:
    /// The root's attributes: profile, geometry and color levels, version and date.
    void header(const pugi::xml_node& root, MpcdiDocument& d) {
        d.profile = trimmed(attribute(root, "profile").value());
        if (d.profile != "2d" && d.profile != "3d" && d.profile != "a3" && d.profile != "sl")
            violation("profile \"" + d.profile + "\" is not one of 2d, 3d, a3, sl");
        level(root, "geometry", 1, 3, d.geometryLevel);
        d.colorLevel = 0;
        level(root, "color", 1, 5, d.colorLevel);
        d.version = trimmed(attribute(root, "version").value());
        if (d.version != "2.0" && d.version != "1.0")
            violation("version \"" + d.version + "\" is not 1.0 or 2.0");
        d.date = trimmed(attribute(root, "date").value());
        std::tm tm{};
        std::istringstream dateIn(d.date);
        dateIn >> std::get_time(&tm, "%Y-%m-%d %H:%M:%S");
        if (d.date.empty() || dateIn.fail())
            violation("date \"" + d.date + "\" is not YYYY-MM-DD HH:MM:SS");
    }

    void level(const pugi::xml_node& root, const char* name, int lo, int hi, int& out) {
        const std::string text = trimmed(attribute(root, name).value());
        const auto v = integer(text);
        if (!v || *v < lo || *v > hi)
            violation(std::string(name) + " level \"" + text + "\" is not an integer in " +
                      std::to_string(lo) + ".." + std::to_string(hi));
        else
            out = *v;
    }

    /// <display>: its buffers and their regions.
    void display(const pugi::xml_node& node, MpcdiDocument& d) {
        if (!node)
            violation("no <display>");
        for (auto b : node.children()) {
            if (b.type() != pugi::node_element)
                continue;
            if (!equalNoCase(b.name(), "buffer")) {
                violation(std::string("<display> holds <") + b.name() +
                          ">, only <buffer> belongs there");
                continue;
            }
            d.buffers.push_back(buffer(b, d.profile));
        }
        if (d.buffers.empty())
            violation("<display> has no <buffer>");
    }

    /// Every region's id in document order (each once), a violation for each used again.
    std::vector<std::string> regionIds(const MpcdiDocument& d) {
        std::vector<std::string> ids;
        for (const auto& b : d.buffers)
            for (const auto& r : b.regions) {
                if (std::find(ids.begin(), ids.end(), r.id) != ids.end())
                    violation("region id \"" + r.id + "\" is used twice");
                ids.push_back(r.id);
            }
        return ids;
    }

    /// <files>: a fileset per region.
    void files(const pugi::xml_node& node, const std::vector<std::string>& ids, MpcdiDocument& d) {
        if (!node)
            violation("no <files>");
        for (auto f : node.children()) {
            if (f.type() != pugi::node_element)
                continue;
            if (!equalNoCase(f.name(), "fileset")) {
                violation(std::string("<files> holds <") + f.name() +
                          ">, only <fileset> belongs there");
                continue;
            }
            d.filesets.push_back(fileset(f, ids, d));
        }
    }

    MpcdiFileset fileset(const pugi::xml_node& f, const std::vector<std::string>& ids,
                         const MpcdiDocument& d) {
        MpcdiFileset fs;
        fs.region = trimmed(attribute(f, "region").value());
        const std::string where = "fileset \"" + fs.region + "\": ";
        if (std::find(ids.begin(), ids.end(), fs.region) == ids.end())
            violation(where + "names no region of the display");
        if (d.fileset(fs.region))
            violation(where + "a second fileset for the same region");
        if (auto w = child(f, "geometryWarpFile"))
            fs.warp = warp(w, where + "geometryWarpFile");
        else
            violation(where + "no <geometryWarpFile>");
        if (auto a = child(f, "alphaMap"))
            fs.alpha = map(a, where + "alphaMap", true);
        else
            violation(where + "no <alphaMap>");
        if (auto b = child(f, "betaMap"))
            fs.beta = map(b, where + "betaMap", false);
        if (auto dm = child(f, "distortionMap")) {
            fs.distortion = MpcdiWarp{};
            fs.distortion->path = trimmed(child(dm, "path").child_value());
            if (fs.distortion->path.empty())
                violation(where + "distortionMap has no <path>"), fs.distortion.reset();
        }
        return fs;
    }

    MpcdiBuffer buffer(const pugi::xml_node& b, const std::string& profile) {
        MpcdiBuffer out;
        out.id = trimmed(attribute(b, "id").value());
        const std::string where = "buffer \"" + out.id + "\": ";
        if (out.id.empty())
            violation("a buffer has no id");
        resolution(b, where, out.xResolution, out.yResolution);
        for (auto r : b.children()) {
            if (r.type() != pugi::node_element)
                continue;
            if (!equalNoCase(r.name(), "region")) {
                violation(where + "holds <" + r.name() + ">, only <region> belongs there");
                continue;
            }
            out.regions.push_back(region(r, profile));
        }
        if (out.regions.empty())
            violation(where + "has no region");
        return out;
    }

    MpcdiRegion region(const pugi::xml_node& r, const std::string& profile) {
        MpcdiRegion out;
        out.id = trimmed(attribute(r, "id").value());
        const std::string where = "region \"" + out.id + "\": ";
        if (out.id.empty())
            violation("a region has no id");
        const auto fraction = [&](const char* name, double& v) {
            const std::string text = trimmed(attribute(r, name).value());
            const auto n = number(text);
            if (!n || *n < 0 || *n > 1)
                violation(where + name + " \"" + text + "\" is not a number in 0..1");
            else
                v = *n;
        };
        fraction("x", out.x), fraction("y", out.y), fraction("xSize", out.xSize),
            fraction("ySize", out.ySize);
        if (out.xSize <= 0 || out.ySize <= 0)
            violation(where + "xSize and ySize must be positive");
        if (out.x + out.xSize > 1 + 1e-6 || out.y + out.ySize > 1 + 1e-6)
            violation(where + "reaches past its buffer");
        resolution(r, where, out.xResolution, out.yResolution);
        const bool needsFrustum = profile == "3d" || profile == "a3" || profile == "sl";
        if (auto f = child(r, "frustum")) {
            out.frustum = values(f, where + "frustum");
            for (auto& [name, v] : out.frustum)
                if ((name == "yaw" || name == "pitch" || name == "roll") && std::abs(v) > 180) {
                    violation(where + "frustum " + name + " " + std::to_string(v) +
                              " is outside -180..180");
                    v = std::remainder(v, 360.0);
                }
        } else if (needsFrustum) {
            violation(where + "profile " + profile + " needs a <frustum>");
        }
        if (auto c = child(r, "coordinateFrame"))
            out.coordinateFrame = values(c, where + "coordinateFrame");
        else if (profile == "a3" || profile == "sl")
            violation(where + "profile " + profile + " needs a <coordinateFrame>");
        if (auto c = child(r, "color")) {
            const auto gamma = [&](const char* name, std::optional<double>& out) {
                auto n = child(c, name);
                if (!n)
                    return;
                const auto g = number(trimmed(attribute(n, "gamma").value()));
                if (!g || *g <= 0)
                    violation(where + "color " + name + " has no positive gamma");
                else
                    out = *g;
            };
            gamma("decode", out.decodeGamma), gamma("encode", out.encodeGamma);
        }
        return out;
    }

    void resolution(const pugi::xml_node& n, const std::string& where, int& x, int& y) {
        for (auto [name, out] : {std::pair{"xResolution", &x}, std::pair{"yResolution", &y}}) {
            const std::string text = trimmed(attribute(n, name).value());
            const auto v = integer(text);
            if (!v || *v <= 0 || *v > 65536)
                violation(where + name + " \"" + text + "\" is not a positive integer");
            else
                *out = *v;
        }
    }

    Values values(const pugi::xml_node& n, const std::string& where) {
        Values out;
        for (auto c : n.children()) {
            if (c.type() != pugi::node_element)
                continue;
            const auto v = number(trimmed(c.child_value()));
            if (!v)
                violation(where + " <" + c.name() + "> is not a number");
            else
                out.emplace_back(c.name(), *v);
        }
        return out;
    }

    MpcdiWarp warp(const pugi::xml_node& w, const std::string& where) {
        MpcdiWarp out;
        out.path = trimmed(child(w, "path").child_value());
        if (out.path.empty())
            violation(where + " has no <path>");
        out.interpolation = trimmed(child(w, "interpolation").child_value());
        if (out.interpolation.empty())
            violation(where + " has no <interpolation>"), out.interpolation = "linear";
        else if (out.interpolation != "linear" && out.interpolation != "cubic")
            violation(where + " interpolation \"" + out.interpolation +
                      "\" is not linear or cubic"),
                out.interpolation = "linear";
        return out;
    }

    std::optional<MpcdiMap> map(const pugi::xml_node& m, const std::string& where, bool alpha) {
        MpcdiMap out;
        out.path = trimmed(child(m, "path").child_value());
        if (out.path.empty()) {
            violation(where + " has no <path>" +
                      (alpha ? " (the standard requires an alpha map; none used)" : ""));
            return {};
        }
        const auto field = [&](const char* name, bool required) -> std::optional<double> {
            auto n = child(m, name);
            if (!n) {
                if (required)
                    violation(where + " has no <" + name + ">");
                return {};
            }
            const auto v = number(trimmed(n.child_value()));
            if (!v)
                violation(where + " <" + name + "> is not a number");
            return v;
        };
        if (auto b = field("bitDepth", true)) {
            if (*b != 8 && *b != 16)
                violation(where + " bitDepth " + shown(*b) + " is not 8 or 16");
            else
                out.bitDepth = int(*b);
        }
        if (auto c = field("componentDepth", true)) {
            if (*c != 1 && *c != 3)
                violation(where + " componentDepth " + shown(*c) + " is not 1 or 3");
            else
                out.componentDepth = int(*c);
        }
        if (auto g = field("gammaEmbedded", alpha)) {
            if (*g <= 0)
                violation(where + " gammaEmbedded must be positive");
            else
                out.gammaEmbedded = *g;
        }
        return out;
    }

    std::string source_;
};

std::string lower(std::string s) {
    for (char& c : s)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// A member by the fileset's path; lenient reads also find it by its base name (some tools
/// write folders into the archive, others refer to folders that are not there). Empty: none.
std::string memberName(const ZipReader& zip, const std::string& path, bool strict,
                       MpcdiDocument& d) {
    if (zip.contains(path))
        return path;
    if (!strict) {
        const std::string base = std::filesystem::path(path).filename().string();
        for (const auto& n : zip.names())
            if (std::filesystem::path(n).filename().string() == base) {
                d.violations.push_back("\"" + path + "\" is stored as \"" + n + "\"");
                return n;
            }
    }
    return {};
}

void readMap(const ZipReader& zip, const std::string& source, MpcdiMap& m, bool alpha, bool strict,
             MpcdiDocument& d, const MpcdiRegion* r) {
    const std::string name = memberName(zip, m.path, strict, d);
    if (name.empty())
        throw InputError(source, std::string(alpha ? "alpha" : "beta") + " map \"" + m.path +
                                     "\" is not in the archive");
    int bits = 0;
    // A map is never larger than its projector: refuse a header that says otherwise before
    // anything is allocated for it.
    const size_t limit = r && r->xResolution > 0 && r->yResolution > 0
                             ? size_t(r->xResolution) * size_t(r->yResolution)
                             : size_t(1) << 24;
    const Image image = decodeImage(zip.read(name), source + ":" + name, &bits, limit);
    if (bits != m.bitDepth)
        d.violations.push_back("\"" + m.path + "\" has " + std::to_string(bits) +
                               "-bit samples, bitDepth says " + std::to_string(m.bitDepth));
    const int channels = image.channels >= 3 ? 3 : 1;
    if (channels != m.componentDepth)
        d.violations.push_back("\"" + m.path + "\" has " + std::to_string(image.channels) +
                               " channel(s), componentDepth says " +
                               std::to_string(m.componentDepth));
    if (r && r->xResolution > 0 && r->yResolution > 0) {
        // Maps may be smaller than the projector (they are stretched), but not of another shape.
        const double aspect = double(image.width) / image.height,
                     want = double(r->xResolution) / r->yResolution;
        if (std::abs(aspect / want - 1) > 0.02 || image.width > r->xResolution ||
            image.height > r->yResolution)
            throw InputError(
                source, std::string(alpha ? "alpha" : "beta") + " map \"" + m.path + "\" is " +
                            std::to_string(image.width) + "x" + std::to_string(image.height) +
                            ", which does not fit region \"" + r->id + "\" of " +
                            std::to_string(r->xResolution) + "x" + std::to_string(r->yResolution));
    }
    m.width = image.width, m.height = image.height;
    m.componentDepth = channels;
    m.values.resize(size_t(m.width) * size_t(m.height) * size_t(channels));
    for (size_t p = 0; p < size_t(m.width) * size_t(m.height); ++p)
        for (int c = 0; c < channels; ++c) {
            const float stored = image.pixels[p * size_t(image.channels) + size_t(c)];
            m.values[p * size_t(channels) + size_t(c)] =
                alpha ? float(std::pow(double(stored), m.gammaEmbedded)) : stored;
        }
}

WarpValues detectWarpValues(const FloatMap& map, const MpcdiRegion* r, MpcdiDocument& d,
                            const std::string& path) {
    float lo = 1e30f, hi = -1e30f, loX = 1e30f, hiX = -1e30f;
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x)
            for (int c = 0; c < 2; ++c) {
                const float v = map.at(x, y, c);
                if (!std::isfinite(v))
                    continue;
                lo = std::min(lo, v), hi = std::max(hi, v);
                if (c == 0)
                    loX = std::min(loX, v), hiX = std::max(hiX, v);
            }
    if (lo > hi)
        return WarpValues::Region;
    if (lo < -0.01f || hi > 1.01f) {
        d.violations.push_back("warp \"" + path + "\" holds values outside 0..1 (" +
                               std::to_string(lo) + ".." + std::to_string(hi) +
                               "): read as offsets from the identity");
        return WarpValues::Offset;
    }
    if (r && (r->xSize < 0.99 || r->ySize < 0.99) && loX >= float(r->x) - 0.02f &&
        hiX <= float(r->x + r->xSize) + 0.02f && (hiX - loX) < 0.8f * 1.0f &&
        std::abs((hiX - loX) - float(r->xSize)) < 0.1f * float(r->xSize)) {
        d.notes.push_back("warp \"" + path +
                          "\" spans the region's part of the buffer: read as buffer coordinates");
        return WarpValues::Buffer;
    }
    return WarpValues::Region;
}

} // namespace

MpcdiDocument parseMpcdiXml(std::span<const uint8_t> xml, const std::string& source, bool strict) {
    Parser p(source, strict);
    MpcdiDocument d = p.parse(xml);
    d.violations = std::move(p.violations);
    return d;
}

MpcdiDocument readMpcdi(std::vector<uint8_t> bytes, const std::string& source,
                        const MpcdiReadOptions& o) {
    ZipReader zip(std::move(bytes), source);
    std::string xmlName = "mpcdi.xml";
    std::vector<std::string> early;
    if (!zip.contains(xmlName)) {
        std::vector<std::string> xmls;
        for (const auto& n : zip.names())
            if (lower(std::filesystem::path(n).extension().string()) == ".xml")
                xmls.push_back(n);
        if (xmls.size() != 1 || o.strict)
            throw InputError(
                source,
                xmls.empty()
                    ? "a zip archive without mpcdi.xml: not an MPCDI file"
                    : "has no member named mpcdi.xml (the standard requires that name; found " +
                          xmls.front() + ")");
        xmlName = xmls.front();
        early.push_back("the XML member is named \"" + xmlName +
                        "\", the standard requires \"mpcdi.xml\"");
    }
    const std::vector<uint8_t> xml = zip.read(xmlName, size_t(16) << 20);
    MpcdiDocument d = parseMpcdiXml(xml, source, o.strict);
    d.xmlMember = xmlName;
    d.violations.insert(d.violations.begin(), early.begin(), early.end());
    if (xml.size() >= 3 && xml[0] == 0xEF && xml[1] == 0xBB && xml[2] == 0xBF)
        d.notes.push_back("mpcdi.xml starts with a UTF-8 byte order mark");
    for (MpcdiFileset& fs : d.filesets) {
        const MpcdiRegion* r = d.region(fs.region);
        for (auto* w : {fs.warp ? &*fs.warp : nullptr, fs.distortion ? &*fs.distortion : nullptr}) {
            if (!w || w->path.empty())
                continue;
            const std::string name = memberName(zip, w->path, o.strict, d);
            if (name.empty())
                throw InputError(source, "warp \"" + w->path + "\" of region \"" + fs.region +
                                             "\" is not in the archive");
            // A warp has at most a point per projector pixel (and one more per axis).
            const size_t limit = r && r->xResolution > 0 && r->yResolution > 0
                                     ? size_t(r->xResolution + 1) * size_t(r->yResolution + 1) * 3
                                     : size_t(1) << 24;
            w->map = readPfm(zip.read(name), source + ":" + name, o.pfmRowOrder, limit);
            // Coordinates need two channels at least: a one-channel map cannot be a warp.
            if (w->map.channels != 3)
                throw InputError(source + ":" + name,
                                 "a warp has three channels (PF); this one has one (Pf)");
            if (w->map.width < 2 || w->map.height < 2)
                throw InputError(source + ":" + name, "a warp needs at least 2x2 points");
            bool flat = d.profile == "2d";
            if (!flat &&
                w->map.channels ==
                    3) { // a 3d profile warp whose z is NaN everywhere holds 2D coordinates
                flat = true;
                for (int y = 0; y < w->map.height && flat; ++y)
                    for (int x = 0; x < w->map.width && flat; ++x)
                        flat = std::isnan(w->map.at(x, y, 2));
                if (flat)
                    d.notes.push_back("warp \"" + w->path + "\" of a " + d.profile +
                                      " profile has no z (NaN): read as a 2D warp");
            }
            if (w == &*fs.warp && flat)
                w->values = o.warpValues != WarpValues::Auto ? o.warpValues
                            : o.strict                       ? WarpValues::Region
                                       : detectWarpValues(w->map, r, d, w->path);
        }
        if (fs.alpha)
            readMap(zip, source, *fs.alpha, true, o.strict, d, r);
        if (fs.beta)
            readMap(zip, source, *fs.beta, false, o.strict, d, r);
    }
    if (o.strict && !d.violations.empty())
        throwIfProblems(source, d.violations);
    return d;
}

MpcdiDocument readMpcdi(const std::filesystem::path& file, const MpcdiReadOptions& o) {
    return readMpcdi(readFileBytes(file), file.string(), o);
}

namespace {

void appendValues(pugi::xml_node n, const Values& values) {
    for (const auto& [name, v] : values) {
        std::ostringstream s;
        s.precision(9);
        s << v;
        n.append_child(name.c_str()).text().set(s.str().c_str());
    }
}

std::string fixed(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.7f", v);
    return text;
}

std::vector<uint8_t> mapPng(const MpcdiMap& m, bool alpha) {
    Image image;
    image.width = m.width, image.height = m.height, image.channels = m.componentDepth;
    image.pixels.resize(m.values.size());
    for (size_t i = 0; i < m.values.size(); ++i) {
        const double v = std::clamp(double(m.values[i]), 0.0, 1.0);
        image.pixels[i] = float(alpha ? std::pow(v, 1.0 / m.gammaEmbedded) : v);
    }
    return encodeImage(image, m.path, m.bitDepth);
}

} // namespace

void writeMpcdi(const std::filesystem::path& file, const MpcdiDocument& d) {
    pugi::xml_document doc;
    auto decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "utf-8";
    auto root = doc.append_child("MPCDI");
    root.append_attribute("profile") = d.profile.c_str();
    root.append_attribute("geometry") = d.geometryLevel;
    root.append_attribute("color") = std::max(1, d.colorLevel);
    std::string date = d.date;
    if (date.empty()) {
        const std::time_t now = std::time(nullptr);
        char text[32];
        std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", std::gmtime(&now));
        date = text;
    }
    root.append_attribute("date") = date.c_str();
    root.append_attribute("version") = "2.0";
    auto display = root.append_child("display");
    ZipWriter zip;
    for (const MpcdiBuffer& b : d.buffers) {
        auto bn = display.append_child("buffer");
        bn.append_attribute("id") = b.id.c_str();
        bn.append_attribute("xResolution") = b.xResolution;
        bn.append_attribute("yResolution") = b.yResolution;
        for (const MpcdiRegion& r : b.regions) {
            auto rn = bn.append_child("region");
            rn.append_attribute("id") = r.id.c_str();
            rn.append_attribute("x") = fixed(r.x).c_str();
            rn.append_attribute("y") = fixed(r.y).c_str();
            rn.append_attribute("xSize") = fixed(r.xSize).c_str();
            rn.append_attribute("ySize") = fixed(r.ySize).c_str();
            rn.append_attribute("xResolution") = r.xResolution;
            rn.append_attribute("yResolution") = r.yResolution;
            if (!r.frustum.empty())
                appendValues(rn.append_child("frustum"), r.frustum);
            if (!r.coordinateFrame.empty())
                appendValues(rn.append_child("coordinateFrame"), r.coordinateFrame);
            if (r.decodeGamma || r.encodeGamma) {
                auto c = rn.append_child("color");
                if (r.decodeGamma) {
                    auto n = c.append_child("decode");
                    n.append_attribute("type") = "gamma";
                    n.append_attribute("gamma") = *r.decodeGamma;
                }
                if (r.encodeGamma) {
                    auto n = c.append_child("encode");
                    n.append_attribute("type") = "gamma";
                    n.append_attribute("gamma") = *r.encodeGamma;
                }
            }
        }
    }
    auto files = root.append_child("files");
    for (const MpcdiFileset& fs : d.filesets) {
        auto f = files.append_child("fileset");
        f.append_attribute("region") = fs.region.c_str();
        if (fs.warp) {
            auto w = f.append_child("geometryWarpFile");
            w.append_child("path").text().set(fs.warp->path.c_str());
            w.append_child("interpolation").text().set(fs.warp->interpolation.c_str());
            zip.add(fs.warp->path, writePfm(fs.warp->map, RowOrder::BottomToTop));
        }
        for (auto [m, alpha] : {std::pair{&fs.alpha, true}, std::pair{&fs.beta, false}}) {
            if (!*m)
                continue;
            const MpcdiMap& map = **m;
            auto n = f.append_child(alpha ? "alphaMap" : "betaMap");
            n.append_child("bitDepth").text().set(map.bitDepth);
            n.append_child("componentDepth").text().set(map.componentDepth);
            if (alpha)
                n.append_child("gammaEmbedded").text().set(map.gammaEmbedded);
            n.append_child("path").text().set(map.path.c_str());
            zip.add(map.path, mapPng(map, alpha));
        }
        if (fs.distortion) {
            f.append_child("distortionMap")
                .append_child("path")
                .text()
                .set(fs.distortion->path.c_str());
            zip.add(fs.distortion->path, writePfm(fs.distortion->map, RowOrder::BottomToTop));
        }
    }
    std::ostringstream xml;
    doc.save(xml, "  ", pugi::format_default, pugi::encoding_utf8);
    const std::string text = xml.str();
    zip.add("mpcdi.xml", std::vector<uint8_t>(text.begin(), text.end()));
    zip.write(file);
}

std::string inspectJson(const MpcdiDocument& d) {
    using nlohmann::ordered_json;
    ordered_json j;
    j["profile"] = d.profile;
    j["geometryLevel"] = d.geometryLevel;
    j["colorLevel"] = d.colorLevel;
    j["version"] = d.version;
    j["date"] = d.date;
    j["xmlMember"] = d.xmlMember;
    ordered_json buffers = ordered_json::array(), regions = ordered_json::array();
    for (const auto& b : d.buffers) {
        buffers.push_back({{"id", b.id},
                           {"xResolution", b.xResolution},
                           {"yResolution", b.yResolution},
                           {"regions", b.regions.size()}});
        for (const auto& r : b.regions) {
            ordered_json rj = {{"id", r.id},
                               {"buffer", b.id},
                               {"x", r.x},
                               {"y", r.y},
                               {"xSize", r.xSize},
                               {"ySize", r.ySize},
                               {"resolution", {r.xResolution, r.yResolution}}};
            if (!r.frustum.empty()) {
                ordered_json f;
                for (const auto& [k, v] : r.frustum)
                    f[k] = v;
                rj["frustum"] = f;
            }
            if (const MpcdiFileset* fs = d.fileset(r.id)) {
                if (fs->warp) {
                    static const char* meaning[] = {"auto", "region", "buffer", "offset"};
                    rj["warp"] = {{"path", fs->warp->path},
                                  {"grid", {fs->warp->map.width, fs->warp->map.height}},
                                  {"interpolation", fs->warp->interpolation},
                                  {"values", meaning[int(fs->warp->values)]}};
                }
                for (auto [m, key] :
                     {std::pair{&fs->alpha, "alpha"}, std::pair{&fs->beta, "beta"}}) {
                    if (!*m) {
                        rj[key] = nullptr;
                        continue;
                    }
                    const MpcdiMap& map = **m;
                    rj[key] = {{"path", map.path},
                               {"size", {map.width, map.height}},
                               {"bitDepth", map.bitDepth},
                               {"componentDepth", map.componentDepth}};
                    if (std::string(key) == "alpha")
                        rj[key]["gammaEmbedded"] = map.gammaEmbedded;
                }
            }
            regions.push_back(rj);
        }
    }
    j["buffers"] = buffers;
    j["regions"] = regions;
    j["conformant"] = d.violations.empty();
    j["violations"] = d.violations;
    j["notes"] = d.notes;
    // Strings come from the file: bytes that are not UTF-8 are replaced, not thrown over.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

} // namespace npr::calib
