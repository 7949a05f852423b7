// Structured-light capture.
#include "calibration/capture.h"

#include "calibration/point_pairs.h"
#include "calibration/wall_calibration.h"
#include "core/error.h"
#include "protocol/message.h"
#include "transport/transport.h"

#include <spdlog/spdlog.h>

#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

extern char** environ;

namespace npr::calib {

namespace {

using Clock = std::chrono::steady_clock;

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

std::string quoted(const std::string& s) {
    return "'" + replaceAll(s, "'", "'\\''") + "'";
}

/// Runs the camera command through /bin/sh; true when it exits 0 and the file appeared.
void shoot(const std::string& command, const std::filesystem::path& file, int tile, int index) {
    std::string cmd = replaceAll(command, "{file}", quoted(file.string()));
    cmd = replaceAll(cmd, "{tile}", std::to_string(tile));
    cmd = replaceAll(cmd, "{index}", std::to_string(index));
    std::error_code ec;
    std::filesystem::remove(file, ec);
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = 0;
    if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
        throw InputError(std::string("--camera-command"), "cannot start /bin/sh");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw InputError(std::string("--camera-command"),
                         "\"" + cmd + "\" failed (exit " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(std::string("--camera-command"),
                         "\"" + cmd + "\" wrote no picture to " + file.string());
}

std::filesystem::path shotFile(const CaptureOptions& o, const PatternSequence& s, int tile, int k) {
    char name[64];
    std::snprintf(name, sizeof name, "%02d-%s.", k, s.name(k).c_str());
    return o.captures / ("tile-" + std::to_string(tile)) / (name + o.pictureFormat);
}

/// Stands in for the master: nodes connect, show what they are told, answer READY.
class PatternDriver {
  public:
    PatternDriver(const WallConfig& wall, const CaptureOptions& o)
        : keys_(wall.masterKeys.empty()
                    ? nullptr
                    : std::make_unique<MasterKeys>(loadMasterKeys(wall.masterKeys))),
          transport_(wall.publishEndpoint(o.masterHost), wall.controlEndpoint(o.masterHost),
                     keys_.get()),
          o_(o) {}

    void waitFor(const std::vector<int>& tiles) {
        const auto deadline = Clock::now() + std::chrono::seconds(o_.waitSeconds);
        auto lastSay = Clock::now() - std::chrono::seconds(10);
        while (true) {
            std::vector<int> missing;
            for (int t : tiles)
                if (!seen_.count(uint32_t(t)))
                    missing.push_back(t);
            if (missing.empty())
                return;
            if (Clock::now() > deadline) {
                std::string list;
                for (int t : missing)
                    list += (list.empty() ? "" : ", ") + std::to_string(t);
                throw InputError(std::string("capture"),
                                 "tiles " + list + " did not connect within " +
                                     std::to_string(o_.waitSeconds) +
                                     " s (are the render nodes running, and the master stopped?)");
            }
            if (Clock::now() - lastSay > std::chrono::seconds(5)) {
                std::string list;
                for (int t : missing)
                    list += (list.empty() ? "" : ", ") + std::to_string(t);
                say("waiting for tiles " + list + " to connect");
                lastSay = Clock::now();
            }
            pump(Clock::now() + std::chrono::milliseconds(200));
        }
    }

    /// Publishes until every connected node answered (re-sending: a subscriber may join late).
    void show(uint32_t tile, int32_t index) {
        PatternMessage m;
        m.sequence = ++sequence_, m.tile = tile, m.index = index;
        m.period = uint16_t(o_.period), m.shifts = uint16_t(o_.shifts);
        const auto bytes = encode(m);
        const auto deadline = Clock::now() + std::chrono::seconds(20);
        while (true) {
            transport_.publish(globalTopic(), bytes);
            const auto resend = Clock::now() + std::chrono::milliseconds(500);
            while (Clock::now() < resend) {
                pump(resend);
                bool all = true;
                for (uint32_t n : seen_)
                    all &= acked_[n] >= m.sequence;
                if (all)
                    return;
            }
            if (Clock::now() > deadline)
                throw InputError(std::string("capture"),
                                 "the render nodes did not show pattern " + std::to_string(index));
        }
    }

    void end() {
        PatternMessage m;
        m.sequence = ++sequence_, m.index = PatternMessage::kPatternEnd;
        for (int i = 0; i < 3; ++i)
            transport_.publish(globalTopic(), encode(m)),
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }

    void say(const std::string& s) const {
        if (o_.progress)
            o_.progress(s);
        else
            spdlog::info("{}", s);
    }

  private:
    void pump(Clock::time_point until) {
        MasterTransport::Incoming in;
        while (transport_.receive(in, until)) {
            Message msg;
            std::string error;
            if (!decodeMessage(in.bytes, msg, error))
                continue;
            if (msg.type == MessageType::Hello) {
                HelloMessage h;
                if (decode(in.bytes, h, error))
                    seen_.insert(h.node);
            } else if (msg.type == MessageType::Heartbeat) {
                HeartbeatMessage h;
                if (decode(in.bytes, h, error))
                    seen_.insert(h.node);
            } else if (msg.type == MessageType::Ready) {
                ReadyMessage r;
                if (decode(in.bytes, r, error))
                    seen_.insert(r.node), acked_[r.node] = std::max(acked_[r.node], r.frame);
            }
            until = Clock::now(); // drain what is there, then return
        }
    }

    std::unique_ptr<MasterKeys> keys_;
    MasterTransport transport_;
    const CaptureOptions& o_;
    std::set<uint32_t> seen_;
    std::map<uint32_t, uint64_t> acked_;
    uint64_t sequence_ = 0;
};

} // namespace

Homography loadFiducials(const std::filesystem::path& file) {
    const std::vector<Correspondence> points =
        readPointPairs(file, "npr-fiducials", "fiducials", "camera", "canvas");
    try {
        if (points.size() <= 5)
            return fitHomographyDlt(points);
        RansacOptions ro;
        ro.threshold = 5;
        return fitHomographyRansac(points, ro).h;
    } catch (const DegenerateError& e) {
        throw InputError(file, e.what());
    }
}

CaptureResult runCapture(const WallConfig& wall, const CaptureOptions& o) {
    const Homography cameraToCanvas = loadFiducials(o.fiducials);
    std::vector<int> tiles = o.tiles;
    if (tiles.empty())
        for (const auto& t : wall.tiles)
            tiles.push_back(t.id);
    for (int t : tiles)
        if (!wall.tile(t))
            throw InputError(wall.file, "has no tile " + std::to_string(t));
    const auto say = [&](const std::string& s) {
        if (o.progress)
            o.progress(s);
        else
            spdlog::info("{}", s);
    };
    if (!o.cameraCommand.empty()) {
        PatternDriver driver(wall, o);
        driver.waitFor(tiles);
        for (size_t n = 0; n < tiles.size(); ++n) {
            const TileConfig& t = *wall.tile(tiles[n]);
            const PatternSequence s =
                PatternSequence::make(t.outputWidth, t.outputHeight, o.period, o.shifts);
            std::filesystem::create_directories(o.captures / ("tile-" + std::to_string(t.id)));
            for (int k = 0; k < s.count(); ++k) {
                driver.show(uint32_t(t.id), k);
                std::this_thread::sleep_for(std::chrono::milliseconds(o.settleMs));
                shoot(o.cameraCommand, shotFile(o, s, t.id, k), t.id, k);
                say("tile " + std::to_string(t.id) + " (" + std::to_string(n + 1) + " of " +
                    std::to_string(tiles.size()) + "): pattern " + std::to_string(k + 1) + " of " +
                    std::to_string(s.count()) + " (" + s.name(k) + ") captured");
            }
        }
        driver.end();
    }
    CaptureResult result;
    std::vector<std::pair<int, TileWarp>> warps;
    for (int id : tiles) {
        const TileConfig& t = *wall.tile(id);
        const PatternSequence s =
            PatternSequence::make(t.outputWidth, t.outputHeight, o.period, o.shifts);
        std::vector<Image> shots;
        for (int k = 0; k < s.count(); ++k) {
            shots.push_back(readImage(shotFile(o, s, id, k)));
            if (k % 10 == 9 || k + 1 == s.count())
                say("tile " + std::to_string(id) + ": read " + std::to_string(k + 1) + " of " +
                    std::to_string(s.count()) + " pictures");
        }
        const Decoded d = decodeCaptures(s, shots);
        shots.clear();
        say("tile " + std::to_string(id) + ": " + std::to_string(d.valid) +
            " camera pixels decoded");
        ProjectorMapping m;
        try {
            m = mapProjector(d, cameraToCanvas, t.outputWidth, t.outputHeight);
        } catch (const DegenerateError& e) {
            throw InputError("tile " + std::to_string(id), e.what());
        }
        TileWarp w = regionWarp(m.mesh, t.x, t.y, t.width, t.height);
        // How much of the rectangle the projector reaches (a hole would be a dark patch).
        const InverseWarp inverse(w, 64, 48);
        size_t holes = 0, n = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 64; ++x, ++n) {
                const glm::vec2 p = inverse.framebufferAt({(x + 0.5f) / 64, (y + 0.5f) / 48});
                holes += !(p.x >= 0 && p.y >= 0 && p.x <= 1 && p.y <= 1);
            }
        CaptureResult::Tile r{id, d.valid, m.inliers, m.rmsResidual, double(holes) / double(n)};
        if (r.uncovered > 0.001)
            spdlog::warn("tile {}: the projector does not reach {:.1f}% of the tile's rectangle: "
                         "shrink the rect or move the projector",
                         id, 100 * r.uncovered);
        say("tile " + std::to_string(id) + ": mapped (" + std::to_string(m.inliers) +
            " correspondences, residual " + std::to_string(m.rmsResidual) + " px)");
        result.tiles.push_back(r);
        warps.emplace_back(id, std::move(w));
    }
    WallConfig layout = wall;
    layout.calibration.mpcdi.clear();
    const WallCalibration cal = layoutCalibration(layout, warps);
    writeMpcdi(o.out, toMpcdi(cal, wall));
    say("wrote " + o.out.string());
    return result;
}

} // namespace npr::calib
