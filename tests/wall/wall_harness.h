// Helpers of the wall tests: real processes (npr-master, npr-render-node, npr-wall) on
// loopback, each with its own ports and folder, and their logs read back.
#pragma once

#include "image/image_io.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <sys/types.h>

namespace npr::test {

/// A child process with its output in a log file.
class Process {
  public:
    /// `env`: NAME=value entries added to this process's environment; `cwd`: its working
    /// folder (empty: this one's).
    Process(std::vector<std::string> args, const std::filesystem::path& log,
            const std::vector<std::string>& env = {}, const std::filesystem::path& cwd = {});
    ~Process(); ///< kills it if still running
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    pid_t pid() const { return pid_; }
    bool running();
    void kill(int signal);
    /// Waits for exit; the exit code, or -signal, or INT_MIN on timeout.
    int wait(std::chrono::milliseconds timeout);
    std::string log() const;

  private:
    pid_t pid_ = -1;
    int status_ = 0;
    bool exited_ = false;
    std::filesystem::path log_;
};

/// A line of a node's present log: every frame from its snapshot on, with the hash of what it
/// holds; `micros` is when it was presented, 0 for a frame that did not change the tile.
struct Presented {
    uint64_t frame;
    uint64_t hash;
    uint64_t micros;
};
std::vector<Presented> readPresentLog(const std::filesystem::path& file);
/// The frames a tile presented (a swap), without those that did not change it.
std::vector<Presented> presentedOnly(const std::vector<Presented>& log);
/// frame -> state hash from npr-master --hash-log: of the whole state (tile "" or "canvas"),
/// or of what tile `tile` holds.
std::map<uint64_t, uint64_t> readHashLog(const std::filesystem::path& file,
                                         const std::string& tile = "");

/// The stats tile `tile` last reported, from the master's --stats-json (null when absent).
nlohmann::json nodeStats(const nlohmann::json& masterStats, int tile);
/// Peak signal to noise, in dB, of rows [y0, y1) of `a` (y1 < 0: to its bottom) against the
/// same-sized rectangle of `b` at (bx, by); RGB, 0..1 values; 99 when they are equal.
double psnr(const Image& a, const Image& b, int y0 = 0, int y1 = -1, int bx = 0, int by = 0);

/// A fresh folder under the build tree for one test.
std::filesystem::path testDir(const std::string& name);
/// Two ports nobody is listening on (checked by binding), different for every call.
std::pair<int, int> freePorts();
/// The 640x480 canvas of tests/data/wall_session.json in 2x2 tiles with overlaps, at the
/// given ports; `extra` is merged into the wall section.
std::filesystem::path writeWallConfig(const std::filesystem::path& dir,
                                      const std::pair<int, int>& ports,
                                      const nlohmann::json& extra = nlohmann::json::object());

std::string masterBinary();
std::string nodeBinary();
std::string wallBinary();
std::filesystem::path sessionFile();

/// Polls `condition` until it holds or the timeout passes.
template <class F> bool eventually(F&& condition, std::chrono::milliseconds timeout);

/// Microseconds on the steady clock, as the nodes' present logs write them.
uint64_t nowMicros();

} // namespace npr::test

#include <thread>

template <class F> bool npr::test::eventually(F&& condition, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
        if (condition())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return condition();
}
