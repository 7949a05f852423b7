// Wall test helpers.
#include "wall/wall_harness.h"

#include <cmath>

#include <climits>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <netinet/in.h>
#include <spawn.h>
#include <sstream>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace npr::test {

Process::Process(std::vector<std::string> args, const std::filesystem::path& log,
                 const std::vector<std::string>& extra, const std::filesystem::path& cwd)
    : log_(log) {
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (!cwd.empty())
        posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
    // llvmpipe would start a thread per core in each of the wall's processes.
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
        if (std::string(*e).rfind("LP_NUM_THREADS=", 0) != 0 &&
            std::string(*e).rfind("TMPDIR=", 0) != 0)
            env.emplace_back(*e);
    env.emplace_back("LP_NUM_THREADS=1");
    // The child's temporary files (a canvas's spilled layers) in the test's own folder under
    // the build tree: a process the test kills cannot remove them itself.
    std::error_code ec;
    const std::filesystem::path tmp = log.parent_path() / "tmp";
    std::filesystem::create_directories(tmp, ec);
    if (!ec)
        env.emplace_back("TMPDIR=" + tmp.string());
    env.insert(env.end(), extra.begin(), extra.end());
    std::vector<char*> envp;
    for (auto& e : env)
        envp.push_back(e.data());
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data()) != 0)
        pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
}

Process::~Process() {
    if (running()) {
        ::kill(pid_, SIGKILL);
        wait(std::chrono::seconds(5));
    }
}

bool Process::running() {
    if (pid_ <= 0 || exited_)
        return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
        exited_ = true;
        status_ = status;
        return false;
    }
    return true;
}

void Process::kill(int signal) {
    if (running())
        ::kill(pid_, signal);
}

int Process::wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (running()) {
        if (std::chrono::steady_clock::now() > until)
            return INT_MIN;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (pid_ <= 0)
        return INT_MIN;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -WTERMSIG(status_);
}

std::string Process::log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<Presented> readPresentLog(const std::filesystem::path& file) {
    std::vector<Presented> out;
    std::ifstream in(file);
    Presented p{};
    while (in >> std::dec >> p.frame >> std::hex >> p.hash >> std::dec >> p.micros)
        out.push_back(p);
    return out;
}

std::map<uint64_t, uint64_t> readHashLog(const std::filesystem::path& file,
                                         const std::string& tile) {
    std::map<uint64_t, uint64_t> out;
    std::ifstream in(file);
    const std::string prefix = tile + ":";
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        uint64_t frame = 0, hash = 0;
        if (!(words >> std::dec >> frame >> std::hex >> hash))
            break;
        if (tile.empty() || tile == "canvas") {
            out[frame] = hash;
            continue;
        }
        for (std::string word; words >> word;)
            if (word.rfind(prefix, 0) == 0)
                out[frame] = std::stoull(word.substr(prefix.size()), nullptr, 16);
    }
    return out;
}

std::vector<Presented> presentedOnly(const std::vector<Presented>& log) {
    std::vector<Presented> out;
    for (const Presented& p : log)
        if (p.micros != 0)
            out.push_back(p);
    return out;
}

std::filesystem::path testDir(const std::string& name) {
    const auto dir = std::filesystem::path(NPR_TEST_OUT) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::pair<int, int> freePorts() {
    static int next = 20000 + int(getpid() % 1500) * 20;
    const auto free = [](int port) {
        const int s = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(uint16_t(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        const bool ok = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
        close(s);
        return ok;
    };
    for (;;) {
        const int a = next++, b = next++;
        if (next > 60000)
            next = 20000;
        if (free(a) && free(b))
            return {a, b};
    }
}

std::filesystem::path writeWallConfig(const std::filesystem::path& dir,
                                      const std::pair<int, int>& ports,
                                      const nlohmann::json& extra) {
    nlohmann::json wall = {
        {"master",
         {{"host", "127.0.0.1"}, {"publishPort", ports.first}, {"controlPort", ports.second}}},
        {"rate", 20},
        {"barrierTimeoutMs", 400},
        {"heartbeatMs", 200},
        {"heartbeatTimeoutMs", 1500},
        {"tiles",
         {{{"id", 0}, {"rect", {0, 0, 336, 252}}},
          {{"id", 1}, {"rect", {304, 0, 336, 252}}},
          {{"id", 2}, {"rect", {0, 228, 336, 252}}},
          {{"id", 3}, {"rect", {304, 228, 336, 252}}}}},
        // The status page on any free port, its token beside the config (not in ~/.config).
        {"operator",
         {{"listen", "127.0.0.1:0"}, {"tokenFile", (dir / "operator.token").string()}}}};
    wall.merge_patch(extra);
    const nlohmann::json config = {
        {"format", "npr-config"},
        {"version", 1},
        {"canvas", {{"width", 640}, {"height", 480}, {"bufferScale", 0.5}, {"seed", 5}}},
        {"wall", wall}};
    const auto file = dir / "wall.json";
    std::ofstream(file) << config.dump(2) << "\n";
    return file;
}

nlohmann::json nodeStats(const nlohmann::json& masterStats, int tile) {
    for (const auto& n : masterStats["nodes"])
        if (n["tile"] == tile)
            return n["stats"];
    return nullptr;
}

double psnr(const Image& a, const Image& b, int y0, int y1, int bx, int by) {
    double sum = 0;
    size_t n = 0;
    for (int y = y0; y < (y1 < 0 ? a.height : y1); ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double d = a.row(y)[size_t(x) * size_t(a.channels) + size_t(c)] -
                                 b.row(by + y)[size_t(bx + x) * size_t(b.channels) + size_t(c)];
                sum += d * d, ++n;
            }
    return sum == 0 ? 99.0 : 10.0 * std::log10(double(n) / sum);
}

std::string masterBinary() {
    return NPR_MASTER_BIN;
}
std::string nodeBinary() {
    return NPR_NODE_BIN;
}
std::string wallBinary() {
    return NPR_WALL_BIN;
}
std::filesystem::path sessionFile() {
    return std::filesystem::path(NPR_SOURCE_DIR) / "tests/data/wall_session.json";
}

uint64_t nowMicros() {
    return uint64_t(std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count());
}

} // namespace npr::test
