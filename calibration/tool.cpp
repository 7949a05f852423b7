// npr-calibrate's commands.
#include "calibration/tool.h"

#include "calibration/point_pairs.h"
#include "calibration/projection.h"
#include "calibration/wall_calibration.h"
#include "core/error.h"
#include "core/json_file.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace npr::calib {

namespace {

/// A path as the config should hold it: relative to the config's folder when it is inside.
std::string relativeTo(const std::filesystem::path& file, const std::filesystem::path& config) {
    std::error_code ec;
    const auto base = std::filesystem::absolute(config, ec).parent_path();
    const auto rel = std::filesystem::relative(std::filesystem::absolute(file, ec), base, ec);
    if (ec || rel.empty() || *rel.begin() == "..")
        return std::filesystem::absolute(file, ec).lexically_normal().string();
    return rel.string();
}

/// JSON as people write configs: a value that fits on a line stays on one.
void writeReadable(std::ostream& out, const nlohmann::ordered_json& j, int indent) {
    const std::string flat = j.dump();
    if (!j.is_structured() || j.empty() || flat.size() + size_t(indent) <= 110) {
        out << flat;
        return;
    }
    const std::string pad(size_t(indent) + 2, ' ');
    out << (j.is_object() ? "{\n" : "[\n");
    size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
        out << pad;
        if (j.is_object())
            out << nlohmann::ordered_json(it.key()).dump() << ": ";
        writeReadable(out, *it, indent + 2);
        out << (i + 1 < j.size() ? ",\n" : "\n");
    }
    out << std::string(size_t(indent), ' ') << (j.is_object() ? "}" : "]");
}

Image grey(int w, int h) {
    Image im;
    im.width = w, im.height = h, im.channels = 3;
    im.pixels.assign(size_t(w) * size_t(h) * 3, 0.0f);
    return im;
}

} // namespace

void updateConfigFile(const std::filesystem::path& file,
                      const std::function<void(nlohmann::ordered_json&)>& change) {
    std::ifstream in(file);
    if (!in)
        throw InputError(file, "cannot read the config");
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::ordered_json doc = nlohmann::ordered_json::parse(text.str(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object())
        throw InputError(file, "not valid JSON");
    change(doc);
    const std::filesystem::path tmp = file.string() + ".partial", backup = file.string() + ".bak";
    {
        std::ofstream out(tmp, std::ios::trunc);
        writeReadable(out, doc, 0);
        out << "\n";
        if (!out)
            throw InputError(tmp, "cannot write");
    }
    std::error_code ec;
    std::filesystem::copy_file(file, backup, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec)
        throw InputError(backup, "cannot keep the old config: " + ec.message());
    std::filesystem::rename(tmp, file, ec);
    if (ec)
        throw InputError(file, "cannot replace: " + ec.message());
}

int inspectCommand(const InspectOptions& o) {
    MpcdiReadOptions r;
    r.strict = false; // inspect lists the violations rather than stopping at them
    r.pfmRowOrder = o.pfmTopFirst ? RowOrder::TopToBottom : RowOrder::BottomToTop;
    const MpcdiDocument d = readMpcdi(o.file, r);
    auto j = nlohmann::ordered_json::parse(inspectJson(d));
    nlohmann::ordered_json out;
    out["file"] = o.file.string();
    for (auto it = j.begin(); it != j.end(); ++it)
        out[it.key()] = it.value();
    std::printf("%s\n",
                out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    if (o.strict && !d.violations.empty()) {
        spdlog::error("{}: {} violation(s) of the MPCDI standard", o.file.string(),
                      d.violations.size());
        return 2;
    }
    return 0;
}

int exportCommand(const std::filesystem::path& config, const std::filesystem::path& out) {
    const WallConfig wall = loadWallConfig(config);
    if (!wall.hasWall())
        throw InputError(config, "has no wall section");
    const WallCalibration cal = loadWallCalibration(wall);
    writeMpcdi(out, toMpcdi(cal, wall));
    spdlog::info("wrote {}: {} regions from {}", out.string(), cal.tiles.size(), cal.source);
    return 0;
}

int importCommand(const ImportOptions& o) {
    const WallConfig wall = loadWallConfig(o.config);
    if (!wall.hasWall())
        throw InputError(o.config, "has no wall section");
    MpcdiReadOptions r;
    r.strict = !o.lenient;
    r.pfmRowOrder = o.pfmTopFirst ? RowOrder::TopToBottom : RowOrder::BottomToTop;
    const MpcdiDocument d = readMpcdi(o.mpcdi, r);
    for (const auto& v : d.violations)
        spdlog::warn("{}: {}", o.mpcdi.string(), v);
    for (const auto& b : d.buffers)
        if (b.xResolution != wall.canvasWidth || b.yResolution != wall.canvasHeight)
            spdlog::warn(
                "{}: buffer \"{}\" is {}x{}, the canvas {}x{}: regions are scaled to the canvas",
                o.mpcdi.string(), b.id, b.xResolution, b.yResolution, wall.canvasWidth,
                wall.canvasHeight);
    const WallCalibration cal = fromMpcdi(d, wall, o.mpcdi.string(), true);
    for (const TileCalibration& t : cal.tiles)
        spdlog::info("tile {} <- region \"{}\": canvas {:.0f},{:.0f} {:.0f}x{:.0f}, {} warp",
                     t.tile, t.region, t.rect.x, t.rect.y, t.rect.width, t.rect.height,
                     t.warp.kind == TileWarp::Kind::Identity ? "identity" : "mesh");
    if (o.dryRun) {
        spdlog::info("{} fits the wall (dry run: {} unchanged)", o.mpcdi.string(),
                     o.config.string());
        return 0;
    }
    updateConfigFile(o.config, [&](nlohmann::ordered_json& doc) {
        auto& w = doc["wall"];
        auto& c = w["calibration"];
        if (!c.is_object())
            c = nlohmann::ordered_json::object();
        c["mpcdi"] = relativeTo(o.mpcdi, o.config);
        c["lenient"] = o.lenient;
        c["pfmTopFirst"] = o.pfmTopFirst;
        for (auto& t : w["tiles"]) {
            const int id = t.value("id", -1);
            if (const TileCalibration* tc = cal.tile(id))
                t["rect"] = {std::lround(tc->rect.x), std::lround(tc->rect.y),
                             std::lround(tc->rect.width), std::lround(tc->rect.height)};
        }
    });
    // Read back as a node will: if that fails, the old config comes back.
    try {
        const WallConfig again = loadWallConfig(o.config);
        (void)loadWallCalibration(again);
    } catch (const InputError& e) {
        std::filesystem::copy_file(o.config.string() + ".bak", o.config,
                                   std::filesystem::copy_options::overwrite_existing);
        throw InputError(o.config,
                         std::string("the imported calibration does not load (config restored): ") +
                             e.what());
    }
    spdlog::info(
        "{} now uses {} (the old config is {}.bak); render nodes pick it up within seconds",
        o.config.string(), o.mpcdi.string(), o.config.string());
    return 0;
}

int touchCommand(const TouchOptions& o) {
    const WallConfig wall = loadWallConfig(o.config);
    const std::vector<Correspondence> points =
        readPointPairs(o.points, "npr-touch-points", "touch points", "sensor", "canvas");
    HomographyFit fit;
    try {
        RansacOptions ro;
        ro.threshold =
            0.01 * std::max(wall.canvasWidth, wall.canvasHeight); // a missed target is an outlier
        fit = fitHomographyRansac(points, ro);
    } catch (const DegenerateError& e) {
        throw InputError(o.points, e.what());
    }
    for (size_t i = 0; i < points.size(); ++i)
        if (!fit.inlier[i])
            spdlog::warn(
                "{}: point {} does not fit the others (touched the wrong target?): left out",
                o.points.string(), i);
    spdlog::info("touch mapping from {} of {} targets: error rms {:.2f}, max {:.2f} canvas px",
                 fit.inliers, points.size(), fit.rmsError, fit.maxError);
    if (o.dryRun)
        return 0;
    updateConfigFile(o.config, [&](nlohmann::ordered_json& d) {
        auto& c = d["wall"]["calibration"];
        if (!c.is_object())
            c = nlohmann::ordered_json::object();
        // Twelve significant digits, and round-off noise as zero: a person reads this.
        std::vector<double> m(fit.h.m.begin(), fit.h.m.end());
        double largest = 0;
        for (double v : m)
            largest = std::max(largest, std::abs(v));
        for (double& v : m)
            v = std::abs(v) < 1e-12 * largest ? 0.0 : std::stod(fmt::format("{:.12g}", v));
        c["touch"] = {{"sensorToCanvas", m},
                      {"rmsError", std::stod(fmt::format("{:.4g}", fit.rmsError))},
                      {"targets", fit.inliers}};
    });
    spdlog::info("stored in {}", o.config.string());
    return 0;
}

int runCommand(const std::function<int()>& command) {
    try {
        return command();
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
}

int patternsCommand(const PatternsOptions& o) {
    const std::filesystem::path& out = o.out;
    const PatternSequence s = PatternSequence::make(o.width, o.height, o.period, o.shifts);
    std::filesystem::create_directories(out);
    const Response response = Response::gamma(o.gamma);
    for (int k = 0; k < s.count(); ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "%02d-%s.png", k, s.name(k).c_str());
        writeImage(out / name, s.signal(k, response));
        if (k % 10 == 9 || k + 1 == s.count())
            spdlog::info("patterns: {} of {} written", k + 1, s.count());
    }
    return 0;
}

int captureCommand(const std::filesystem::path& config, const CaptureOptions& o) {
    const WallConfig wall = loadWallConfig(config);
    if (!wall.hasWall())
        throw InputError(config, "has no wall section");
    const CaptureResult r = runCapture(wall, o);
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& t : r.tiles)
        j.push_back({{"tile", t.tile},
                     {"decodedPixels", t.decoded},
                     {"correspondences", t.inliers},
                     {"residualPx", t.rmsResidual},
                     {"uncovered", t.uncovered}});
    std::printf("%s\n",
                nlohmann::ordered_json{{"out", o.out.string()}, {"tiles", j}}.dump(2).c_str());
    return 0;
}

namespace {

/// The alpha map as it blends (linear weight as grey), the beta map stretched to show.
void writeBlendMaps(const TileCalibration& t, const std::filesystem::path& dir,
                    const std::string& id) {
    Image alpha = grey(t.alpha.width, t.alpha.height);
    for (size_t i = 0; i < t.alpha.values.size(); ++i)
        alpha.pixels[i * 3] = alpha.pixels[i * 3 + 1] = alpha.pixels[i * 3 + 2] = t.alpha.values[i];
    if (!t.alpha.values.empty())
        writeImage(dir / ("blend-tile-" + id + ".png"), alpha);
    if (!t.beta.values.empty()) {
        float top = 1e-9f;
        for (float v : t.beta.values)
            top = std::max(top, v);
        Image beta = grey(t.beta.width, t.beta.height);
        for (size_t i = 0; i < t.beta.values.size(); ++i)
            beta.pixels[i * 3] = beta.pixels[i * 3 + 1] = beta.pixels[i * 3 + 2] =
                t.beta.values[i] / top;
        writeImage(dir / ("beta-tile-" + id + ".png"), beta);
    }
}

/// The framebuffer: a canvas grid every 100 px through the warp, over the blend; dark red
/// where the projector shows nothing.
Image warpPicture(const TileCalibration& t) {
    Image warp = grey(t.outputWidth, t.outputHeight);
    for (int y = 0; y < t.outputHeight; ++y)
        for (int x = 0; x < t.outputWidth; ++x) {
            const double px = (x + 0.5) / t.outputWidth, py = (y + 0.5) / t.outputHeight;
            const glm::vec2 uv = t.warp.map({float(px), float(py)});
            float* out = warp.row(y) + size_t(x) * 3;
            if (!(uv.x >= 0 && uv.y >= 0 && uv.x <= 1 && uv.y <= 1)) {
                out[0] = 0.3f;
                continue;
            }
            const double cx = t.rect.x + uv.x * t.rect.width, cy = t.rect.y + uv.y * t.rect.height;
            const double perPixel = t.rect.width / t.outputWidth;
            const bool line = std::abs(cx - 100 * std::round(cx / 100)) < perPixel ||
                              std::abs(cy - 100 * std::round(cy / 100)) < perPixel;
            const float a = t.alpha.values.empty() ? 1.0f : t.alpha.sample(px, py);
            out[0] = out[1] = out[2] = line ? 1.0f : 0.15f + 0.35f * a;
            if (line)
                out[2] = 0.3f;
        }
    return warp;
}

/// A small full-white signal, for the simulated white.
Image white() {
    Image white = grey(16, 16);
    std::fill(white.pixels.begin(), white.pixels.end(), 1.0f);
    return white;
}

/// The part of a canvas picture under a tile's rectangle, as three channels.
Image canvasCrop(const Image& picture, const CanvasRect& rect) {
    Image crop = grey(int(rect.width), int(rect.height));
    for (int y = 0; y < crop.height; ++y)
        for (int x = 0; x < crop.width; ++x)
            for (int c = 0; c < 3; ++c)
                crop.row(y)[size_t(x) * 3 + size_t(c)] = picture.row(
                    int(rect.y) + y)[size_t(int(rect.x) + x) * size_t(picture.channels) +
                                     size_t(std::min(c, picture.channels - 1))];
    return crop;
}

/// The light a full white should make everywhere: the black level lifts all to where the
/// tiles overlap most.
double targetLight(const WallCalibration& cal, double b) {
    std::vector<CanvasRect> rects;
    for (const auto& t : cal.tiles)
        rects.push_back(t.rect);
    return (1 - b) + b * BlendLayout(rects, {}).maxCoverage();
}

struct SeamMap {
    Image picture;
    double worst =
        0; ///< the largest deviation from the target inside the canvas's outer two pixels
};

/// Seam map: grey is on target, each 1% off is a tenth of the way to black or white.
SeamMap seamMap(const Image& light, double target, int step) {
    SeamMap m;
    m.picture = grey(light.width, light.height);
    for (size_t i = 0; i < size_t(light.width) * size_t(light.height); ++i) {
        const double l = 0.2126 * light.pixels[i * 3] + 0.7152 * light.pixels[i * 3 + 1] +
                         0.0722 * light.pixels[i * 3 + 2];
        const double dev = l / target - 1;
        const int x = int(i % size_t(light.width)), y = int(i / size_t(light.width));
        const bool edge = std::min({x, y, light.width - 1 - x, light.height - 1 - y}) * step <
                          2; // the canvas's outer two pixels
        if (!edge)
            m.worst = std::max(m.worst, std::abs(dev));
        const float v = float(std::clamp(0.5 + 10 * dev, 0.0, 1.0));
        m.picture.pixels[i * 3] = m.picture.pixels[i * 3 + 1] = m.picture.pixels[i * 3 + 2] =
            l > 0 ? v : 0.0f;
        if (l <= 0)
            m.picture.pixels[i * 3] = 0.6f; // nobody lights it
    }
    return m;
}

} // namespace

int previewCommand(const PreviewOptions& o) {
    const WallConfig wall = loadWallConfig(o.config);
    if (!wall.hasWall())
        throw InputError(o.config, "has no wall section");
    const WallCalibration cal = loadWallCalibration(wall);
    std::filesystem::create_directories(o.out);
    const double b = wall.calibration.blackLevel;
    Image picture;
    if (!o.image.empty())
        picture = resizeImage(readImage(o.image), wall.canvasWidth, wall.canvasHeight);
    std::vector<Image> whites, pictures;
    for (const TileCalibration& t : cal.tiles) {
        const std::string id = std::to_string(t.tile);
        writeBlendMaps(t, o.out, id);
        writeImage(o.out / ("warp-tile-" + id + ".png"), warpPicture(t));
        whites.push_back(applyCalibration(t, white()));
        if (!picture.pixels.empty())
            pictures.push_back(applyCalibration(t, canvasCrop(picture, t.rect)));
        spdlog::info("preview: tile {} done", t.tile);
    }
    ProjectionOptions po{b, o.step};
    const Image light = simulateProjection(cal, whites, wall.canvasWidth, wall.canvasHeight, po);
    const double target = targetLight(cal, b);
    const SeamMap seams = seamMap(light, target, o.step);
    writeImage(o.out / "simulated-white.png", lightToSignal(light, target - (1 - b), b, 2.2));
    writeImage(o.out / "seams.png", seams.picture);
    spdlog::info("preview: simulated white: worst deviation {:.2f}% from the target inside the "
                 "canvas's outer two pixels (seams.png: grey = on target)",
                 seams.worst * 100);
    if (!pictures.empty()) {
        const Image seen = lightToSignal(
            simulateProjection(cal, pictures, wall.canvasWidth, wall.canvasHeight, po),
            target - (1 - b), b, 2.2);
        writeImage(o.out / "simulated-image.png", seen);
        const Image ref = resizeImage(picture, seen.width, seen.height);
        spdlog::info("preview: simulated projection of {}: PSNR {:.1f} dB", o.image.string(),
                     psnr(seen, ref, 2));
    }
    spdlog::info("preview: pictures in {}", o.out.string());
    return 0;
}

} // namespace npr::calib
