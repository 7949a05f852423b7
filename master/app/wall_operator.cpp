// The status page in the wall master.
#include "app/wall_operator.h"

#include "app/desktop_config.h"
#include "app/touch_input.h"
#include "broadcast/broadcaster.h"
#include "canvas/document.h"
#include "core/error.h"
#include "journal/journal.h"
#include "operator/operator_server.h"
#include "operator/operator_token.h"
#include "tools/source_image.h"

#include <spdlog/spdlog.h>

#include <ctime>
#include <fstream>

namespace npr {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using op::Action;
using op::Reply;

std::string utcNow(const char* format) {
    const std::time_t now = std::time(nullptr);
    std::tm t{};
    gmtime_r(&now, &t);
    char text[32];
    std::strftime(text, sizeof text, format, &t);
    return text;
}

namespace {

std::string detailOf(const op::Request& r) {
    const std::string tile =
        r.tile == op::kAllTiles ? "every tile" : "tile " + std::to_string(r.tile);
    switch (r.action) {
    case Action::Pattern:
        return tile + ": " + r.pattern;
    case Action::Restart:
    case Action::Thumbnail:
        return tile;
    case Action::Clear:
        return r.history ? "saved with the history first" : "saved first";
    default:
        return "";
    }
}

} // namespace

WallOperator::WallOperator(Parts parts, std::shared_ptr<op::LogRing> log)
    : p_(parts), log_(std::move(log)), started_(Clock::now()), rateFrom_(started_) {
    // Kept as they come; the HTTP thread that asked encodes the JPEG, not the frame loop.
    p_.broadcaster.setThumbnailHandler(
        [this](const ThumbnailMessage& t) { board_.putThumbnail(int(t.node), t); });
    const OperatorConfig& c = p_.wall.operatorPage;
    if (!c.enabled) {
        spdlog::info("status page off (wall.operator.listen is \"\")");
        return;
    }
    const fs::path tokenFile = c.tokenFile.empty() ? op::defaultTokenFile() : c.tokenFile;
    bool created = false;
    const std::string token = op::loadOrCreateToken(tokenFile, created);
    try {
        server_ = std::make_unique<op::OperatorServer>(c, token, board_, log_);
    } catch (const InputError& e) {
        spdlog::warn("{}: the wall runs without its status page", e.what());
        return;
    }
    if (created) // the first run: the one time the token is in the log
        spdlog::info("status page: open {}#token={} (a new token, kept in {})", server_->url(),
                     token, tokenFile.string());
    else
        spdlog::info("status page: {} (its token is in {})", server_->url(), tokenFile.string());
}

WallOperator::~WallOperator() = default;

void WallOperator::stepped(double stepMs) {
    stepMs_ = stepped_ ? 0.9 * stepMs_ + 0.1 * stepMs : stepMs;
    ++stepped_, ++rateFrames_;
}

void WallOperator::serve() {
    if (!server_)
        return;
    for (const op::Request& r : board_.take()) {
        Reply reply;
        try {
            reply = carryOut(r);
        } catch (const std::exception& e) {
            reply = Reply::error(500, e.what());
        }
        if (r.action != Action::Thumbnail)
            record(r, reply);
        board_.answer(r.id, std::move(reply));
    }
    const auto now = Clock::now();
    if (now - lastStatus_ >= std::chrono::milliseconds(250)) {
        const double seconds = std::chrono::duration<double>(now - rateFrom_).count();
        if (seconds >= 1.0)
            fps_ = double(rateFrames_) / seconds, rateFrames_ = 0, rateFrom_ = now;
        board_.publish(status());
        lastStatus_ = now;
    }
}

Reply WallOperator::toTiles(const op::Request& r) {
    if (r.tile != op::kAllTiles && !p_.wall.tile(r.tile))
        return Reply::error(404, "the wall has no tile " + std::to_string(r.tile));
    OperatorMessage m;
    switch (r.action) {
    case Action::Pattern:
        m.action = r.pattern == "off" ? OperatorMessage::Action::PatternOff
                                      : OperatorMessage::Action::Pattern;
        m.pattern = r.pattern == "off" ? "" : r.pattern;
        break;
    case Action::Restart:
        m.action = OperatorMessage::Action::Restart;
        break;
    case Action::ReloadCalibration:
        m.action = OperatorMessage::Action::ReloadCalibration;
        break;
    default:
        m.action = OperatorMessage::Action::Thumbnail;
        m.request = r.id;
    }
    const size_t sent = p_.broadcaster.sendOperator(r.tile, m);
    if (sent == 0)
        return Reply::error(409, r.tile == op::kAllTiles
                                     ? std::string("no tile is live")
                                     : "tile " + std::to_string(r.tile) + " is not live");
    if (r.action == Action::Pattern)
        for (const TileConfig& t : p_.wall.tiles)
            if (r.tile == op::kAllTiles || r.tile == t.id)
                patterns_[t.id] = r.pattern == "off" ? "" : r.pattern;
    return {200, {{"ok", true}, {"nodes", sent}, {"request", r.id}}};
}

Reply WallOperator::carryOut(const op::Request& r) {
    switch (r.action) {
    case Action::Pattern:
    case Action::Restart:
    case Action::ReloadCalibration:
    case Action::Thumbnail:
        return toTiles(r);
    case Action::Checkpoint:
        if (!p_.journal)
            return Reply::error(409, "there is no journal (wall.journal.dir) to checkpoint");
        p_.journal->checkpoint(p_.canvas);
        return {200, {{"ok", true}, {"frame", p_.canvas.frame()}}};
    case Action::Save: {
        json saved;
        return save("saved", false, saved);
    }
    case Action::Clear:
        return clear(r);
    case Action::Pause:
    case Action::Resume:
        paused_ = r.action == Action::Pause;
        return {200, {{"ok", true}, {"paused", paused_}, {"frame", p_.canvas.frame()}}};
    }
    return Reply::error(400, "an action this master does not know");
}

Reply WallOperator::save(const char* why, bool history, json& saved) {
    if (!p_.journal)
        return Reply::error(409, "there is no journal folder (wall.journal.dir) to save into");
    const fs::path dir = p_.journal->dir() / "saved" /
                         (std::string(why) + "-" + utcNow("%Y%m%d-%H%M%S") + "-frame-" +
                          std::to_string(p_.canvas.frame()));
    saveDocument(p_.canvas, dir / "document");
    if (history) { // the journal so far: checkpoints and inputs, for a time-lapse of it all
        std::error_code ec;
        fs::create_directories(dir / "history");
        for (const auto& entry : fs::directory_iterator(p_.journal->dir(), ec)) {
            const std::string name = entry.path().filename().string();
            if (name.rfind("checkpoint-", 0) == 0 || name.rfind("events-", 0) == 0 ||
                name == "scene.json")
                fs::copy(entry.path(), dir / "history" / name,
                         fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        }
    }
    saved = dir.string();
    spdlog::info("status page: the canvas of frame {} saved in {}", p_.canvas.frame(),
                 dir.string());
    return {200, {{"ok", true}, {"path", dir.string()}, {"frame", p_.canvas.frame()}}};
}

Reply WallOperator::clear(const op::Request& r) {
    json saved;
    const Reply s = save("cleared", r.history, saved);
    if (s.status != 200)
        return s; // not saved: nothing is cleared
    Canvas& canvas = p_.canvas;
    Journal* j = p_.journal;
    // The fresh canvas the config starts: a new layer, the old ones removed, the source image;
    // each step journaled as the palettes' layer panel does, so a resume replays it.
    std::vector<uint32_t> old;
    for (const auto& layer : canvas.layers())
        old.push_back(layer->id);
    LayerDefaults defaults;
    defaults.size = 28;
    const uint32_t fresh = canvas.addLayer("layer 1", defaults);
    j->layerAdded("layer 1", defaults);
    canvas.activateLayer(fresh);
    j->layerOp("activateLayer", fresh);
    for (uint32_t id : old) {
        canvas.removeLayer(id);
        j->layerOp("removeLayer", id);
    }
    if (!p_.desktop.sourceImage.empty()) {
        const SourceImageOptions options{p_.desktop.sourceBlur};
        loadSourceImage(p_.desktop.sourceImage, canvas.activeStack(), options);
        j->imageLoaded(p_.desktop.sourceImage, options);
    }
    spdlog::warn("status page: the canvas was cleared at frame {} (the old one is in {})",
                 canvas.frame(), saved.get<std::string>());
    return {200, {{"ok", true}, {"saved", saved}, {"frame", canvas.frame()}}};
}

void WallOperator::record(const op::Request& r, const Reply& reply) {
    const bool ok = reply.status == 200;
    json a = {
        {"time", utcNow()},      {"frame", p_.canvas.frame()}, {"action", op::toString(r.action)},
        {"detail", detailOf(r)}, {"client", r.client},         {"status", reply.status}};
    if (!ok)
        a["error"] = reply.body.value("error", "");
    if (ok)
        spdlog::info("status page: {} ({}) by {} at frame {}", op::toString(r.action), detailOf(r),
                     r.client, p_.canvas.frame());
    else
        spdlog::warn("status page: {} ({}) by {} refused: {}", op::toString(r.action), detailOf(r),
                     r.client, a["error"].get<std::string>());
    if (p_.journal) {
        std::ofstream out(p_.journal->dir() / "operator.jsonl", std::ios::app);
        out << a.dump() << "\n";
    }
    actions_.push_front(std::move(a));
    if (actions_.size() > 20)
        actions_.pop_back();
}

} // namespace npr
