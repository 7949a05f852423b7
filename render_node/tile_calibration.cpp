// Tile calibration for the render node.
#include "tile_calibration.h"

#include "core/error.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace npr {

PassCalibration toPass(const calib::TileCalibration& t) {
    using calib::TileWarp;
    PassCalibration p;
    switch (t.warp.kind) {
    case TileWarp::Kind::Identity:
        p.warp = PassCalibration::Warp::Identity;
        break;
    case TileWarp::Kind::Homography:
        p.warp = PassCalibration::Warp::Homography;
        for (size_t k = 0; k < 9; ++k)
            p.homography[k] = float(t.warp.h.m[k]);
        break;
    case TileWarp::Kind::Mesh: {
        // Evaluated once per framebuffer pixel centre, exactly as the CPU twin samples it.
        p.warp = PassCalibration::Warp::Map;
        p.mapWidth = t.outputWidth, p.mapHeight = t.outputHeight;
        p.map.resize(size_t(p.mapWidth) * size_t(p.mapHeight) * 2);
#pragma omp parallel for schedule(static, 16)
        for (int y = 0; y < p.mapHeight; ++y)
            for (int x = 0; x < p.mapWidth; ++x) {
                const glm::vec2 uv = t.warp.mesh.sample({(float(x) + 0.5f) / float(p.mapWidth),
                                                         (float(y) + 0.5f) / float(p.mapHeight)});
                const size_t k = (size_t(y) * size_t(p.mapWidth) + size_t(x)) * 2;
                p.map[k] = uv.x, p.map[k + 1] = uv.y;
            }
        break;
    }
    }
    p.alphaWidth = t.alpha.width, p.alphaHeight = t.alpha.height, p.alpha = t.alpha.values;
    p.betaWidth = t.beta.width, p.betaHeight = t.beta.height, p.beta = t.beta.values;
    p.contentGamma = float(t.contentGamma);
    if (t.response.isGamma()) {
        p.projectorGamma = float(t.response.gammaValue());
    } else {
        p.lutSize = 1024;
        const auto table = t.response.encodeTable(p.lutSize);
        p.encodeLut.resize(size_t(p.lutSize) * 3);
        for (size_t i = 0; i < size_t(p.lutSize); ++i)
            for (size_t c = 0; c < 3; ++c)
                p.encodeLut[i * 3 + c] = table[c][i];
    }
    return p;
}

namespace {

std::filesystem::file_time_type stampOf(const std::filesystem::path& file) {
    std::error_code ec;
    if (file.empty())
        return {};
    const auto t = std::filesystem::last_write_time(file, ec);
    return ec ? std::filesystem::file_time_type{} : t;
}

} // namespace

TileCalibrationSource::TileCalibrationSource(const WallConfig& wall, int tile)
    : wall_(wall), tile_(tile) {}

std::optional<PassCalibration> TileCalibrationSource::load(const WallConfig& wall) {
    const calib::WallCalibration cal = calib::loadWallCalibration(wall);
    const calib::TileCalibration* t = cal.tile(tile_);
    if (!t)
        throw InputError(cal.source, "has no calibration for tile " + std::to_string(tile_));
    source_ = cal.source;
    error_.clear();
    spdlog::info("tile {}: calibration from {} ({} warp, {}x{} alpha map{})", tile_, cal.source,
                 t->warp.kind == calib::TileWarp::Kind::Identity ? "identity"
                 : t->warp.kind == calib::TileWarp::Kind::Mesh   ? "mesh"
                                                                 : "homography",
                 t->alpha.width, t->alpha.height,
                 t->beta.values.empty() ? "" : ", black-level lift");
    return toPass(*t);
}

std::optional<PassCalibration> TileCalibrationSource::initial() {
    configStamp_ = stampOf(wall_.file);
    mpcdiStamp_ = stampOf(wall_.calibration.mpcdi);
    if (!wall_.calibration.present || tile_ < 0)
        return std::nullopt;
    try {
        return load(wall_);
    } catch (const std::exception& e) {
        error_ = e.what();
        spdlog::error("tile {}: {}", tile_, e.what());
    }
    if (wall_.calibration.mpcdi.empty())
        return std::nullopt;
    try {
        spdlog::warn("tile {}: showing the blend computed from the layout until the calibration "
                     "file is fixed",
                     tile_);
        WallConfig layout = wall_;
        layout.calibration.mpcdi.clear();
        const calib::WallCalibration cal = calib::layoutCalibration(layout);
        source_ = "layout";
        if (const calib::TileCalibration* t = cal.tile(tile_))
            return toPass(*t);
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {}", tile_, e.what());
    }
    return std::nullopt;
}

std::optional<TileCalibrationSource::Update> TileCalibrationSource::poll() {
    if (tile_ < 0)
        return std::nullopt;
    const auto configStamp = stampOf(wall_.file), mpcdiStamp = stampOf(wall_.calibration.mpcdi);
    if (configStamp == configStamp_ && mpcdiStamp == mpcdiStamp_)
        return std::nullopt;
    configStamp_ = configStamp, mpcdiStamp_ = mpcdiStamp;
    try {
        WallConfig next = wall_;
        if (!wall_.file.empty())
            next = loadWallConfig(wall_.file);
        const TileConfig* tile = next.tile(tile_);
        if (!tile)
            throw InputError(next.file, "has no tile " + std::to_string(tile_) + " any more");
        Update u;
        u.tile = *tile;
        if (next.calibration.present)
            u.pass = load(next);
        mpcdiStamp_ = stampOf(next.calibration.mpcdi);
        wall_ = std::move(next);
        spdlog::info("tile {}: the calibration changed: {} applied", tile_,
                     u.pass ? source_ : "no calibration pass");
        return u;
    } catch (const std::exception& e) {
        error_ = e.what();
        spdlog::error("tile {}: {} (keeping the calibration shown)", tile_, e.what());
    }
    return std::nullopt;
}

std::optional<std::array<float, 2>>
framebufferToCanvas(const PassCalibration* pass, const TileConfig& tile, double fx, double fy) {
    double u = fx, v = fy;
    if (pass && pass->warp == PassCalibration::Warp::Homography) {
        const auto& h = pass->homography;
        const double w = h[6] * fx + h[7] * fy + h[8];
        if (!(std::abs(w) > 1e-12))
            return std::nullopt;
        u = (h[0] * fx + h[1] * fy + h[2]) / w, v = (h[3] * fx + h[4] * fy + h[5]) / w;
    } else if (pass && pass->warp == PassCalibration::Warp::Map && pass->mapWidth > 0 &&
               pass->mapHeight > 0) {
        const int x = std::clamp(int(fx * pass->mapWidth), 0, pass->mapWidth - 1),
                  y = std::clamp(int(fy * pass->mapHeight), 0, pass->mapHeight - 1);
        const size_t at = (size_t(y) * size_t(pass->mapWidth) + size_t(x)) * 2;
        if (at + 1 >= pass->map.size())
            return std::nullopt;
        u = pass->map[at], v = pass->map[at + 1];
    }
    if (!std::isfinite(u) || !std::isfinite(v) || u < -0.01 || u > 1.01 || v < -0.01 || v > 1.01)
        return std::nullopt;
    return std::array<float, 2>{float(tile.x + u * tile.width), float(tile.y + v * tile.height)};
}

} // namespace npr
