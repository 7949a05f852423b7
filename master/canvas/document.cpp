// Document save (write beside, then swap in) and load (validate everything, then build).
#include "canvas/document.h"

#include "canvas/layer_spill.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/json_keys.h"
#include "primitives/line_table.h"
#include "primitives/primitive_table.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace npr {

namespace fs = std::filesystem;
using nlohmann::json;

json toJson(const LayerDefaults& d) {
    return {{"ryb", {d.colour.x, d.colour.y, d.colour.z}},
            {"size", d.size},
            {"orientation", {d.orientation.x, d.orientation.y}},
            {"shape", d.shape},
            {"opacity", d.opacity},
            {"angleJitter", d.angleJitter},
            {"sizeJitter", d.sizeJitter}};
}

void fromJson(const json& j, LayerDefaults& d, std::vector<std::string>& errors,
              const std::string& where) {
    if (!j.is_object()) {
        errors.push_back(where + ": layer defaults must be an object");
        return;
    }
    auto number = [&](const char* key, float& out, float lo, float hi) {
        if (!j.contains(key))
            return;
        if (!j[key].is_number() || !(j[key].get<double>() >= lo && j[key].get<double>() <= hi))
            errors.push_back(where + ": \"" + key + "\" must be a number in [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                             j[key].dump());
        else
            out = j[key].get<float>();
    };
    reportUnknownKeys(
        j, where + ".",
        {"ryb", "size", "orientation", "shape", "opacity", "angleJitter", "sizeJitter"}, errors);
    number("size", d.size, 0.5f, 2048.0f);
    number("shape", d.shape, 0.0f, 1.0f);
    number("opacity", d.opacity, 0.0f, 1.0f);
    number("angleJitter", d.angleJitter, 0.0f, 3.2f);
    number("sizeJitter", d.sizeJitter, 0.0f, 0.99f);
    if (j.contains("ryb")) {
        const auto& c = j["ryb"];
        if (c.is_array() && c.size() == 3 && c[0].is_number() && c[1].is_number() &&
            c[2].is_number())
            d.colour = {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
        else
            errors.push_back(where + ": \"ryb\" must be three numbers");
    }
    if (j.contains("orientation")) {
        const auto& o = j["orientation"];
        if (o.is_array() && o.size() == 2 && o[0].is_number() && o[1].is_number())
            d.orientation = {o[0].get<float>(), o[1].get<float>()};
        else if (o.is_number()) // an angle in radians
            d.orientation = {std::cos(o.get<float>()), std::sin(o.get<float>())};
        else
            errors.push_back(where + ": \"orientation\" must be an angle or two numbers");
    }
}

namespace {

void writeFile(const fs::path& file, const std::vector<uint8_t>& bytes) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out)
        throw InputError(file, "cannot write");
}

std::vector<uint8_t> readFile(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw InputError(file, "missing");
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(file, "cannot open");
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::string layerStem(uint32_t id) {
    return "layer-" + std::to_string(id);
}

/// document.json parsed, once it is known to be a document of the version this build reads.
json readDocumentJson(const fs::path& docFile) {
    const std::vector<uint8_t> bytes = readFile(docFile);
    json doc = json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (doc.is_discarded())
        throw InputError(docFile, "not valid JSON");
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != "npr-document")
        throw InputError(docFile, "not an npr document (missing \"format\": \"npr-document\")");
    if (!doc.contains("version") || !doc["version"].is_number_integer())
        throw InputError(docFile, "missing \"version\"");
    const int version = doc["version"].get<int>();
    if (version < 1 || version > kDocumentVersion)
        throw InputError(docFile, "document version " + doc["version"].dump() +
                                      " is not supported (this build reads 1 to " +
                                      std::to_string(kDocumentVersion) + ")");
    return doc;
}

/// Looks up the fields a document must have: j[key] when it is there and passes `check`, else
/// nullptr with the problem noted.
class RequiredFields {
  public:
    explicit RequiredFields(std::vector<std::string>& errors) : errors_(errors) {}

    template <class Check>
    const json* operator()(const json& j, const char* key, Check check, const char* what) const {
        if (!j.is_object() || !j.contains(key)) {
            errors_.push_back(std::string("missing \"") + key + "\"");
            return nullptr;
        }
        if (!check(j[key])) {
            errors_.push_back(std::string("\"") + key + "\" must be " + what + ", got " +
                              j[key].dump());
            return nullptr;
        }
        return &j[key];
    }

  private:
    std::vector<std::string>& errors_;
};

bool isUnsigned(const json& v) {
    return v.is_number_unsigned();
}
bool isObject(const json& v) {
    return v.is_object();
}

/// One entry of "layers": what to build the layer from.
struct LayerEntry {
    uint32_t id = 0;
    std::string name;
    bool visible = true;
    LayerDefaults defaults;
    fs::path primitives, buffers;
    uint64_t count = 0;
    fs::path lines; ///< version 2 on; empty: no lines
    uint64_t lineCount = 0;
};

/// Everything document.json says, every problem of it collected before anything is built.
struct DocumentFields {
    CanvasConfig config;
    uint64_t frame = 0;
    uint32_t nextPrimitiveId = 1, nextLayerId = 1, activeLayer = 0;
    ParameterBuffer parameters;
    std::vector<LayerEntry> entries;
};

/// "canvas": the config the canvas is made with.
void readDocumentCanvas(const json& doc, CanvasConfig& config, std::vector<std::string>& errors) {
    const RequiredFields need(errors);
    if (const json* c = need(doc, "canvas", isObject, "an object")) {
        reportUnknownKeys(*c, "canvas.", {"width", "height", "bufferScale", "seed", "lineSpacing"},
                          errors);
        if (auto* w = need(*c, "width", isUnsigned, "a positive integer"))
            config.width = w->get<int>();
        if (auto* h = need(*c, "height", isUnsigned, "a positive integer"))
            config.height = h->get<int>();
        if (auto* s = need(
                *c, "bufferScale", [](const json& v) { return v.is_number(); }, "1, 0.5 or 0.25"))
            config.bufferScale = s->get<float>();
        if (auto* s = need(*c, "seed", isUnsigned, "an unsigned integer"))
            config.seed = s->get<uint64_t>();
        if (c->contains("lineSpacing")) { // version 3 on
            if ((*c)["lineSpacing"].is_number())
                config.lineSpacing = (*c)["lineSpacing"].get<float>();
            else
                errors.push_back("canvas.lineSpacing must be a number");
        }
    }
}

/// One entry of "layers"; its problems are prefixed with where it is.
LayerEntry readLayerEntry(const json& l, const std::string& where,
                          std::vector<std::string>& errors) {
    const RequiredFields need(errors);
    const size_t before = errors.size();
    LayerEntry e;
    auto isName = [](const json& v) { return v.is_string(); };
    auto isFile = [](const json& v) {
        if (!v.is_string())
            return false;
        const fs::path p(v.get<std::string>());
        return !p.empty() && p.is_relative() && p.filename() == p; // no escaping the folder
    };
    reportUnknownKeys(l, "",
                      {"id", "name", "visible", "defaults", "primitives", "buffers",
                       "primitiveCount", "lines", "lineCount"},
                      errors);
    if (auto* v = need(l, "id", isUnsigned, "a layer id"))
        e.id = v->get<uint32_t>();
    if (auto* v = need(l, "name", isName, "a string"))
        e.name = v->get<std::string>();
    if (auto* v = need(
            l, "visible", [](const json& x) { return x.is_boolean(); }, "true or false"))
        e.visible = v->get<bool>();
    if (auto* v = need(l, "defaults", isObject, "an object"))
        fromJson(*v, e.defaults, errors, where + ".defaults");
    if (auto* v = need(l, "primitives", isFile, "a file name in the document folder"))
        e.primitives = v->get<std::string>();
    if (auto* v = need(l, "buffers", isFile, "a file name in the document folder"))
        e.buffers = v->get<std::string>();
    if (auto* v = need(l, "primitiveCount", isUnsigned, "an unsigned integer"))
        e.count = v->get<uint64_t>();
    if (l.contains("lines") || l.contains("lineCount")) {
        if (auto* v = need(l, "lines", isFile, "a file name in the document folder"))
            e.lines = v->get<std::string>();
        if (auto* v = need(l, "lineCount", isUnsigned, "an unsigned integer"))
            e.lineCount = v->get<uint64_t>();
    }
    for (size_t k = before; k < errors.size(); ++k)
        errors[k] = where + ": " + errors[k];
    return e;
}

/// "layers": every entry, then what they must agree on (unique ids, below nextLayerId, the
/// active one among them).
void readLayerEntries(const json& layers, DocumentFields& f, std::vector<std::string>& errors) {
    for (size_t i = 0; i < layers.size(); ++i) {
        const std::string where = "layers[" + std::to_string(i) + "]";
        LayerEntry e = readLayerEntry(layers[i], where, errors);
        for (const auto& other : f.entries)
            if (other.id == e.id)
                errors.push_back(where + ": duplicate layer id " + std::to_string(e.id));
        if (e.id >= f.nextLayerId)
            errors.push_back(where + ": layer id is not below nextLayerId");
        f.entries.push_back(std::move(e));
    }
    bool activeFound = false;
    for (const auto& e : f.entries)
        activeFound |= e.id == f.activeLayer;
    if (!activeFound)
        errors.push_back("\"activeLayer\" " + std::to_string(f.activeLayer) + " names no layer");
}

/// Every field of document.json, or one InputError listing each problem.
DocumentFields readDocumentFields(const json& doc, const fs::path& spillDir,
                                  const fs::path& docFile) {
    std::vector<std::string> errors;
    const RequiredFields need(errors);
    DocumentFields f;
    f.config.spillDir = spillDir;
    reportUnknownKeys(doc, "",
                      {"format", "version", "canvas", "frame", "nextPrimitiveId", "nextLayerId",
                       "activeLayer", "parameters", "layers", "textures"},
                      errors);
    readDocumentCanvas(doc, f.config, errors);
    if (auto* v = need(doc, "frame", isUnsigned, "an unsigned integer"))
        f.frame = v->get<uint64_t>();
    if (auto* v = need(doc, "nextPrimitiveId", isUnsigned, "an unsigned integer"))
        f.nextPrimitiveId = v->get<uint32_t>();
    if (auto* v = need(doc, "nextLayerId", isUnsigned, "an unsigned integer"))
        f.nextLayerId = v->get<uint32_t>();
    if (auto* v = need(doc, "activeLayer", isUnsigned, "a layer id"))
        f.activeLayer = v->get<uint32_t>();
    if (auto* v = need(doc, "parameters", isObject, "an object"))
        fromJson(*v, f.parameters, errors, "parameters");
    const json* layers = need(
        doc, "layers", [](const json& v) { return v.is_array() && !v.empty(); },
        "a non-empty array");
    if (layers)
        readLayerEntries(*layers, f, errors);
    if (!errors.empty()) {
        std::string all;
        for (const auto& e : errors)
            all += (all.empty() ? "" : "; ") + e;
        throw InputError(docFile, std::to_string(errors.size()) + " problem(s): " + all);
    }
    return f;
}

/// A layer's primitive table, checked against document.json and the canvas.
void loadLayerPrimitives(const fs::path& primFile, const LayerEntry& e, const DocumentFields& f,
                         Layer& layer) {
    std::vector<Primitive> records;
    std::string why;
    if (!decodePrimitiveTable(readFile(primFile), records, why))
        throw InputError(primFile, why);
    if (records.size() != e.count)
        throw InputError(primFile, "holds " + std::to_string(records.size()) +
                                       " primitives, document.json says " +
                                       std::to_string(e.count));
    for (const Primitive& p : records) {
        if (p.id >= f.nextPrimitiveId)
            throw InputError(primFile, "primitive id " + std::to_string(p.id) +
                                           " is not below nextPrimitiveId");
        if (p.x < 0 || p.y < 0 || p.x > float(f.config.width) || p.y > float(f.config.height))
            throw InputError(primFile,
                             "primitive " + std::to_string(p.id) + " lies outside the canvas");
        Primitive q = p;
        q.flags = uint8_t(kPrimitiveAlive | (p.flags & kPrimitiveDirect)); // what direct mode set
        layer.primitives.add(q);
    }
}

/// A layer's line table, checked against document.json and the canvas.
void loadLayerLines(const fs::path& file, const LayerEntry& e, const DocumentFields& f,
                    Layer& layer) {
    std::vector<Line> lines;
    std::string why;
    if (!decodeLineTable(readFile(file), lines, why))
        throw InputError(file, why);
    if (lines.size() != e.lineCount)
        throw InputError(file, "holds " + std::to_string(lines.size()) +
                                   " lines, document.json says " + std::to_string(e.lineCount));
    for (const Line& l : lines) {
        if (l.id >= f.nextPrimitiveId)
            throw InputError(file,
                             "line id " + std::to_string(l.id) + " is not below nextPrimitiveId");
        for (int i = 0; i < l.count; ++i) {
            const LinePoint& p = l.points[size_t(i)];
            if (p.x < 0 || p.y < 0 || p.x > float(f.config.width) || p.y > float(f.config.height))
                throw InputError(file, "line " + std::to_string(l.id) + " point " +
                                           std::to_string(i) + " lies outside the canvas");
        }
    }
    layer.lines.replace(lines);
}

/// A layer's buffers: in memory for the active layer; for any other the file, once read and
/// checked, becomes its spill.
void loadLayerBuffers(const fs::path& bufFile, const LayerEntry& e, bool active,
                      const Canvas& canvas, Layer& layer) {
    auto stack = readBufferStack(bufFile, canvas.geometry());
    stack->finishStep();
    if (active) {
        layer.stack = std::move(stack);
        layer.readyDirectBuffers();
    } else {
        // Read and checked above; the file itself becomes the spill.
        layer.spillFile = canvas.spillDir() / (layerStem(e.id) + ".exr");
        std::error_code ec;
        fs::copy_file(bufFile, layer.spillFile, fs::copy_options::overwrite_existing, ec);
        if (ec)
            throw InputError(layer.spillFile, "cannot copy layer buffers: " + ec.message());
        layer.stackHash = stack->contentHash();
    }
}

/// One layer of the document, built from its files and handed to the canvas.
void loadDocumentLayer(const fs::path& dir, const LayerEntry& e, const DocumentFields& f,
                       Canvas& canvas) {
    auto layer = std::make_unique<Layer>(e.id, e.name, canvas.geometry(), e.defaults);
    layer->visible = e.visible;
    loadLayerPrimitives(dir / e.primitives, e, f, *layer);
    if (!e.lines.empty())
        loadLayerLines(dir / e.lines, e, f, *layer);
    const bool active = e.id == f.activeLayer;
    loadLayerBuffers(dir / e.buffers, e, active, canvas, *layer);
    canvas.adoptLayer(std::move(layer), active);
}

fs::path textureFile(uint64_t hash) {
    return fs::path("textures") / (hexDigest(hash) + ".tex");
}

/// The artists' textures (not the built-in ones: every build has those) into `dir/textures`,
/// named by their hash; their list, in index order, for document.json.
json saveTextures(const TextureLibrary& library, const fs::path& dir) {
    json list = json::array();
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        const auto& all = library.list(kind);
        for (size_t i = size_t(TextureLibrary::builtinCount(kind)); i < all.size(); ++i) {
            const Texture& t = all[i];
            fs::create_directories(dir / "textures");
            writeFile(dir / textureFile(t.hash), encodeTexture(t));
            list.push_back(
                {{"kind", toString(kind)}, {"name", t.name}, {"hash", hexDigest(t.hash)}});
        }
    }
    return list;
}

/// The document's textures, each checked against its hash, added after the built-in ones in
/// their order (so the primitives' indices mean what they meant when it was saved).
void loadTextures(const json& list, const fs::path& dir, TextureLibrary& library) {
    const fs::path docFile = dir / "document.json";
    if (!list.is_array())
        throw InputError(docFile, "\"textures\" must be a list");
    for (size_t i = 0; i < list.size(); ++i) {
        const json& e = list[i];
        const std::string where = "textures[" + std::to_string(i) + "]";
        if (!e.is_object() || !e.contains("kind") || !e.contains("hash") ||
            !e["hash"].is_string() || !e["kind"].is_string())
            throw InputError(docFile, where + " needs \"kind\" and \"hash\"");
        const std::string hash = e["hash"].get<std::string>();
        const fs::path file = dir / "textures" / (hash + ".tex");
        if (hash.size() != 16 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
            throw InputError(docFile, where + ": \"" + hash + "\" is not a texture hash");
        Texture t;
        std::string why;
        if (!decodeTexture(readFile(file), t, why))
            throw InputError(file, why);
        if (hexDigest(t.hash) != hash || toString(t.kind) != e["kind"].get<std::string>())
            throw InputError(file,
                             "is not the " + e["kind"].get<std::string>() + " texture " + hash);
        const int before = int(library.list(t.kind).size());
        if (library.add(std::move(t)) != before)
            throw InputError(file, "is a texture the document lists twice");
    }
}

} // namespace

static std::unique_ptr<Canvas> loadDocumentChecked(const fs::path& dir, const fs::path& spillDir);

void saveDocument(const Canvas& canvas, const fs::path& dir) {
    const fs::path target = fs::absolute(dir).lexically_normal();
    const fs::path temp = target.parent_path() / (target.filename().string() + ".saving");
    std::error_code ec;
    fs::remove_all(temp, ec);
    fs::create_directories(temp, ec);
    if (ec)
        throw InputError(temp, "cannot create folder: " + ec.message());

    json layers = json::array();
    for (const auto& layer : canvas.layers()) {
        const std::string stem = layerStem(layer->id);
        const auto live = layer->primitives.liveRecords();
        writeFile(temp / (stem + ".prims"), encodePrimitiveTable(live));
        writeFile(temp / (stem + ".lines"), encodeLineTable(layer->lines.lines()));
        if (layer->stack)
            writeBufferStack(temp / (stem + ".exr"), *layer->stack);
        else if (!fs::copy_file(layer->spillFile, temp / (stem + ".exr"), ec) || ec)
            throw InputError(layer->spillFile, "cannot copy spilled layer: " + ec.message());
        layers.push_back({{"id", layer->id},
                          {"name", layer->name},
                          {"visible", layer->visible},
                          {"defaults", toJson(layer->defaults)},
                          {"primitives", stem + ".prims"},
                          {"primitiveCount", live.size()},
                          {"lines", stem + ".lines"},
                          {"lineCount", layer->lines.size()},
                          {"buffers", stem + ".exr"}});
    }
    const CanvasConfig& c = canvas.config();
    json doc = {{"format", "npr-document"},
                {"version", kDocumentVersion},
                {"canvas",
                 {{"width", c.width},
                  {"height", c.height},
                  {"bufferScale", c.bufferScale},
                  {"seed", c.seed},
                  {"lineSpacing", c.lineSpacing}}},
                {"frame", canvas.frame()},
                {"nextPrimitiveId", canvas.nextPrimitiveId()},
                {"nextLayerId", canvas.nextLayerId()},
                {"activeLayer", canvas.hasActiveLayer() ? canvas.activeLayer().id : 0},
                {"parameters", toJson(canvas.parameters())},
                {"layers", layers},
                {"textures", saveTextures(canvas.textures(), temp)}};
    {
        std::ofstream out(temp / "document.json", std::ios::trunc);
        out << doc.dump(2) << "\n";
        if (!out)
            throw InputError(temp / "document.json", "cannot write");
    }
    // Swap in: the old document survives until the new one is complete.
    const fs::path old = target.parent_path() / (target.filename().string() + ".old");
    fs::remove_all(old, ec);
    if (fs::exists(target)) {
        fs::rename(target, old, ec);
        if (ec)
            throw InputError(target, "cannot replace existing document: " + ec.message());
    }
    fs::rename(temp, target, ec);
    if (ec) {
        fs::rename(old, target);
        throw InputError(target, "cannot move the saved document into place: " + ec.message());
    }
    fs::remove_all(old, ec);
    spdlog::info("saved document {} ({} layers)", target.string(), canvas.layers().size());
}

std::unique_ptr<Canvas> loadDocument(const fs::path& dir, const fs::path& spillDir) {
    try {
        return loadDocumentChecked(dir, spillDir);
    } catch (const json::exception& e) {
        // Every access is type-checked; this is the net under that promise.
        throw InputError(dir / "document.json", std::string("malformed document: ") + e.what());
    }
}

static std::unique_ptr<Canvas> loadDocumentChecked(const fs::path& dir, const fs::path& spillDir) {
    const fs::path docFile = dir / "document.json";
    const json doc = readDocumentJson(docFile);
    DocumentFields f = readDocumentFields(doc, spillDir, docFile);

    std::unique_ptr<Canvas> canvas;
    try {
        canvas = std::make_unique<Canvas>(f.config);
    } catch (const CanvasError& e) {
        throw InputError(docFile, e.what());
    }
    f.parameters.activeLayer = f.activeLayer;
    canvas->parameters() = f.parameters;
    if (doc.contains("textures"))
        loadTextures(doc["textures"], dir, canvas->textures());
    for (const LayerEntry& e : f.entries)
        loadDocumentLayer(dir, e, f, *canvas);
    canvas->restoreCounters(f.frame, f.nextPrimitiveId, f.nextLayerId);
    for (const auto& layer : canvas->layers()) {
        std::vector<Primitive> loaded;
        layer->primitives.takeNew(loaded); // loaded, not created: nothing to report
    }
    canvas->discardPendingChanges();
    spdlog::info("loaded document {} ({} layers)", dir.string(), f.entries.size());
    return canvas;
}

} // namespace npr
