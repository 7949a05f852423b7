// Tile calibration for the render node.
#include "tile_calibration.h"

#include "core/error.h"

#include <spdlog/spdlog.h>

namespace npr {

PassCalibration toPass(const calib::TileCalibration& t) {
    using calib::TileWarp;
    PassCalibration p;
    switch (t.warp.kind) {
    case TileWarp::Kind::Identity: p.warp = PassCalibration::Warp::Identity; break;
    case TileWarp::Kind::Homography:
        p.warp = PassCalibration::Warp::Homography;
        for (size_t k = 0; k < 9; ++k) p.homography[k] = float(t.warp.h.m[k]);
        break;
    case TileWarp::Kind::Mesh:
        p.warp = PassCalibration::Warp::Mesh;
        p.meshWidth = t.warp.mesh.width, p.meshHeight = t.warp.mesh.height;
        p.cubic = t.warp.mesh.interpolation == calib::Interpolation::Cubic;
        p.mesh.reserve(t.warp.mesh.nodes.size() * 2);
        for (const auto& n : t.warp.mesh.nodes) p.mesh.push_back(n.x), p.mesh.push_back(n.y);
        break;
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
            for (size_t c = 0; c < 3; ++c) p.encodeLut[i * 3 + c] = table[c][i];
    }
    return p;
}

TileCalibrationSource::TileCalibrationSource(const WallConfig& wall, int tile) : wall_(wall), tile_(tile) {}

std::optional<PassCalibration> TileCalibrationSource::load() {
    const calib::WallCalibration cal = calib::loadWallCalibration(wall_);
    const calib::TileCalibration* t = cal.tile(tile_);
    if (!t) throw InputError(cal.source, "has no calibration for tile " + std::to_string(tile_));
    source_ = cal.source;
    spdlog::info("tile {}: calibration from {} ({} warp, {}x{} alpha map{})", tile_, cal.source,
                 t->warp.kind == calib::TileWarp::Kind::Identity ? "identity" : t->warp.kind == calib::TileWarp::Kind::Mesh ? "mesh" : "homography",
                 t->alpha.width, t->alpha.height, t->beta.values.empty() ? "" : ", black-level lift");
    return toPass(*t);
}

std::optional<PassCalibration> TileCalibrationSource::initial() {
    if (!wall_.calibration.present || tile_ < 0) return std::nullopt;
    std::error_code ec;
    if (!wall_.calibration.mpcdi.empty()) stamp_ = std::filesystem::last_write_time(wall_.calibration.mpcdi, ec);
    try {
        return load();
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {}", tile_, e.what());
    }
    if (wall_.calibration.mpcdi.empty()) return std::nullopt;
    try {
        spdlog::warn("tile {}: showing the blend computed from the layout until the calibration file is fixed", tile_);
        WallConfig layout = wall_;
        layout.calibration.mpcdi.clear();
        const calib::WallCalibration cal = calib::layoutCalibration(layout);
        source_ = "layout";
        if (const calib::TileCalibration* t = cal.tile(tile_)) return toPass(*t);
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {}", tile_, e.what());
    }
    return std::nullopt;
}

std::optional<PassCalibration> TileCalibrationSource::poll() {
    if (!wall_.calibration.present || wall_.calibration.mpcdi.empty() || tile_ < 0) return std::nullopt;
    std::error_code ec;
    const auto stamp = std::filesystem::last_write_time(wall_.calibration.mpcdi, ec);
    if (ec || stamp == stamp_) return std::nullopt;
    stamp_ = stamp;
    try {
        auto p = load();
        spdlog::info("tile {}: {} changed: new calibration applied", tile_, wall_.calibration.mpcdi.string());
        return p;
    } catch (const std::exception& e) {
        spdlog::error("tile {}: {} (keeping the calibration shown)", tile_, e.what());
    }
    return std::nullopt;
}

} // namespace npr
