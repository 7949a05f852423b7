// WallNetwork: the namespaces, veths, bridge, addresses and rate caps of npr-wall --netns,
// made and removed through iproute2's `ip` and `tc`.
#include "supervisor/netns.h"

#include "supervisor/supervisor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>

extern char** environ;

namespace npr {
namespace {

const std::string kMaster = "m";
const std::string kNet = "net";
const std::string kBridge = "br0";
constexpr size_t kMaxInterfaceName = 15; // IFNAMSIZ - 1: the kernel refuses longer names
constexpr size_t kRolesPerBlock = 250;   // 10.213.N.1 ... 10.213.N.250

std::string joined(const std::vector<std::string>& args) {
    std::string s;
    for (const auto& a : args)
        s += (s.empty() ? "" : " ") + a;
    return s;
}

struct Ran {
    bool ok = false;
    std::string how;       ///< "exit N" or "signal N"
    std::string errorText; ///< what the program wrote on stderr, trimmed
};

std::string notInstalled(const std::string& program) {
    return "`" + program + "` not found: npr-wall --netns needs the ip and tc programs; " +
           "install iproute2 (apt-get install iproute2)";
}

std::string readAll(int fd) {
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            break;
        text.append(buffer, size_t(n));
    }
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.pop_back();
    return text;
}

/// Spawns `args` (args[0] from PATH), stdin and stdout on /dev/null, stderr into a pipe.
pid_t spawnQuiet(const std::vector<std::string>& args, int stderrFd) {
    std::vector<char*> argv;
    for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, stderrFd, 2);
    pid_t pid = -1;
    const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (err == ENOENT)
        throw std::runtime_error(notInstalled(args[0]));
    if (err != 0)
        throw std::runtime_error("cannot start `" + joined(args) + "`: " + std::strerror(err));
    return pid;
}

/// Runs `args` to its end. Never a shell: every argument reaches the program as it is.
Ran runProgram(const std::vector<std::string>& args) {
    int fds[2];
    // O_CLOEXEC keeps the read end out of the child; dup2 clears it on the child's stderr.
    if (::pipe2(fds, O_CLOEXEC) != 0)
        throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
    pid_t pid = -1;
    try {
        pid = spawnQuiet(args, fds[1]);
    } catch (...) {
        ::close(fds[0]), ::close(fds[1]);
        throw;
    }
    ::close(fds[1]);
    Ran ran;
    ran.errorText = readAll(fds[0]); // EOF once the program has exited
    ::close(fds[0]);
    int status = 0;
    pid_t waited;
    while ((waited = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    if (waited < 0) { // reaped by someone else's waitpid(-1): ip and tc are silent on success
        ran.ok = ran.errorText.empty();
        ran.how = ran.ok ? "exit 0" : "exit status lost";
        return ran;
    }
    ran.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    ran.how = describeExit(status);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && ran.errorText.empty())
        throw std::runtime_error(notInstalled(args[0])); // how a libc may report a failed exec
    return ran;
}

void runOrThrow(const std::vector<std::string>& args) {
    spdlog::debug("netns: {}", joined(args));
    const Ran ran = runProgram(args);
    if (!ran.ok)
        throw std::runtime_error("`" + joined(args) + "` failed (" + ran.how +
                                 (ran.errorText.empty() ? ")" : "): " + ran.errorText));
}

/// Bits per second of a tc rate ("100mbit", "1.5Mbit", "125kbps", "2mibit"): tc(8) RATES, a
/// bare number or `bit` is bits, `bps` bytes per second; SI (k, m, g, t) or IEC (ki ...) prefix.
double rateBitsPerSecond(const std::string& rate) {
    char* end = nullptr;
    const double value = std::strtod(rate.c_str(), &end);
    std::string unit(end);
    std::transform(unit.begin(), unit.end(), unit.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    double scale = 1;
    if (unit.ends_with("bps"))
        scale = 8, unit.resize(unit.size() - 3);
    else if (unit.ends_with("bit"))
        unit.resize(unit.size() - 3);
    else if (!unit.empty())
        unit = "?";
    static const std::pair<const char*, double> prefixes[] = {
        {"", 1},           {"k", 1e3},           {"m", 1e6},
        {"g", 1e9},        {"t", 1e12},          {"ki", 1024.0},
        {"mi", 1048576.0}, {"gi", 1073741824.0}, {"ti", 1099511627776.0}};
    for (const auto& [prefix, factor] : prefixes)
        if (unit == prefix && end != rate.c_str() && std::isfinite(value) && value > 0)
            return value * scale * factor;
    throw std::invalid_argument("link rate \"" + rate +
                                "\" is not a tc rate (a number with bit, kbit, mbit, gbit or "
                                "kbps, mbps ...: \"100mbit\")");
}

/// tbf's bucket in bytes. tc-tbf(8): "the minimum buffer size can be calculated by dividing
/// the rate by HZ": tokens come in per timer tick, so a bucket smaller than one tick's worth
/// (10 ms at HZ=100, the coarsest kernel) caps below the asked rate. At least 15000 bytes, ten
/// full 1500-byte frames: a slow link ("1mbit") still passes a small message whole instead of
/// a packet per tick, and the bucket always holds a full-size packet (tbf drops larger ones).
std::string tbfBurst(const std::string& rate) {
    const double bytesPer10ms = rateBitsPerSecond(rate) / 8 / 100;
    return std::to_string(uint64_t(std::max(std::ceil(bytesPer10ms), 15000.0)));
}

/// Roles become namespace file names and interface names: keep to what both accept.
void checkRoles(const std::vector<std::string>& roles) {
    std::set<std::string> seen;
    for (const auto& r : roles) {
        const bool plain = !r.empty() && std::all_of(r.begin(), r.end(), [](unsigned char c) {
            return std::isalnum(c) || c == '_' || c == '.' || c == '-';
        });
        if (!plain)
            throw std::invalid_argument("netns role \"" + r +
                                        "\" must be letters, digits, '_', '.' or '-'");
        if (("v-" + r).size() > kMaxInterfaceName)
            throw std::invalid_argument("netns role \"" + r + "\" is too long: interface v-" + r +
                                        " exceeds Linux's " + std::to_string(kMaxInterfaceName) +
                                        " characters");
        if (r == kMaster || r == kNet)
            throw std::invalid_argument("netns role \"" + r + "\" is reserved (" + kMaster +
                                        " is the master, " + kNet + " holds the bridge)");
        if (!seen.insert(r).second)
            throw std::invalid_argument("netns role \"" + r + "\" is given twice");
    }
}

/// The npr-wall pid in a namespace's name `npr-<pid>-<role>`; "" for any other name.
std::string ownerPid(const std::string& name) {
    const std::string prefix = "npr-";
    if (name.rfind(prefix, 0) != 0)
        return {};
    const size_t end = name.find('-', prefix.size());
    const std::string digits = name.substr(prefix.size(), end - prefix.size());
    const bool ok =
        end != std::string::npos && end + 1 < name.size() && !digits.empty() &&
        std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
    return ok ? digits : std::string();
}

/// /proc/<pid>/stat holds "<pid> (<program>) <state> ...": a pid reused by another program is
/// not the wall, and a killed one its parent has not reaped yet (a zombie) is gone too.
bool wallAlive(const std::string& pid) {
    if (pid.size() > 9) // beyond any pid_max (2^22): no such process
        return false;
    std::ifstream file("/proc/" + pid + "/stat");
    std::string stat;
    std::getline(file, stat);
    const size_t paren = stat.rfind(')'); // the program's name may hold spaces and parentheses
    if (paren == std::string::npos || paren + 2 >= stat.size())
        return false;
    const char state = stat[paren + 2];
    return stat.compare(0, paren + 1, pid + " (npr-wall)") == 0 && state != 'Z' && state != 'X';
}

} // namespace

void WallNetwork::requireNetAdmin() {
    constexpr int kCapNetAdmin = 12; // linux/capability.h
    if (::geteuid() == 0)
        return;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.starts_with("CapEff:") &&
            (std::strtoull(line.c_str() + 7, nullptr, 16) >> kCapNetAdmin & 1))
            return;
    throw std::runtime_error("npr-wall --netns needs root (CAP_NET_ADMIN) to create network "
                             "namespaces; run it with sudo, or without --netns for one shared "
                             "loopback");
}

std::string WallNetwork::nodeAddress(size_t index) {
    const size_t block = 1 + index / kRolesPerBlock, host = 1 + index % kRolesPerBlock;
    if (block > 255)
        throw std::out_of_range("netns: more roles than 10.213.0.0/16 holds");
    return "10.213." + std::to_string(block) + "." + std::to_string(host);
}

int WallNetwork::removeStaleNamespaces() {
    std::error_code ec;
    std::vector<std::string> stale;
    // `ip netns add` keeps each namespace as a file here; no folder, no namespaces.
    for (const auto& entry : std::filesystem::directory_iterator("/run/netns", ec)) {
        const std::string name = entry.path().filename().string();
        const std::string pid = ownerPid(name);
        if (!pid.empty() && !wallAlive(pid))
            stale.push_back(name);
    }
    int removed = 0;
    for (const auto& name : stale) {
        try {
            runOrThrow({"ip", "netns", "delete", name});
            spdlog::info("removed network namespace {}: its npr-wall is gone", name);
            ++removed;
        } catch (const std::exception& e) {
            spdlog::warn("cannot remove stale network namespace {}: {}", name, e.what());
        }
    }
    return removed;
}

WallNetwork::WallNetwork(int run, const std::vector<std::string>& roles,
                         const std::string& linkRate)
    : run_(run) {
    if (run <= 0)
        throw std::invalid_argument("netns: the run must be npr-wall's pid");
    checkRoles(roles);
    if (!linkRate.empty())
        tbfBurst(linkRate); // a bad rate fails here, before anything is made
    requireNetAdmin();
    links_.push_back({kMaster, "10.213.0.1", ""});
    for (size_t i = 0; i < roles.size(); ++i)
        links_.push_back({roles[i], nodeAddress(i), ""});
    try {
        makeNamespace(kNet);
        runOrThrow({"ip", "-n", name(kNet), "link", "add", kBridge, "type", "bridge"});
        runOrThrow({"ip", "-n", name(kNet), "link", "set", kBridge, "up"});
        for (const Link& l : links_) {
            makeLink(l);
            if (!linkRate.empty())
                setLinkRate(l.role, linkRate);
        }
    } catch (...) {
        removeMade(); // the destructor does not run for a constructor that throws
        throw;
    }
    spdlog::info("network namespaces npr-{}-*: master {}, {} node(s) on bridge {} in {}{}", run_,
                 masterAddress(), roles.size(), kBridge, name(kNet),
                 linkRate.empty() ? "" : ", links capped at " + linkRate);
}

WallNetwork::~WallNetwork() {
    if (!made_.empty())
        spdlog::info("removing network namespaces npr-{}-*", run_);
    removeMade();
}

void WallNetwork::makeNamespace(const std::string& role) {
    runOrThrow({"ip", "netns", "add", name(role)});
    made_.push_back(name(role));
}

void WallNetwork::makeLink(const Link& l) {
    const std::string ns = name(l.role), peer = "v-" + l.role;
    makeNamespace(l.role);
    runOrThrow({"ip", "-n", ns, "link", "set", "lo", "up"});
    // Made inside the role's namespace with the peer sent straight to the bridge's, so
    // neither end ever appears in the host's namespace.
    runOrThrow({"ip", "-n", ns, "link", "add", "eth0", "type", "veth", "peer", "name", peer,
                "netns", name(kNet)});
    runOrThrow({"ip", "-n", name(kNet), "link", "set", peer, "master", kBridge, "up"});
    runOrThrow({"ip", "-n", ns, "addr", "add", l.address + "/16", "dev", "eth0"});
    runOrThrow({"ip", "-n", ns, "link", "set", "eth0", "up"});
}

void WallNetwork::removeMade() noexcept {
    // Roles before the bridge's namespace: each role's veth pair goes with its namespace.
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
        try {
            runOrThrow({"ip", "netns", "delete", *it});
        } catch (const std::exception& e) {
            spdlog::warn("cannot remove network namespace {}: {}", *it, e.what());
        }
    }
    made_.clear();
}

std::string WallNetwork::name(const std::string& role) const {
    return "npr-" + std::to_string(run_) + "-" + role;
}

const WallNetwork::Link& WallNetwork::link(const std::string& role) const {
    for (const Link& l : links_)
        if (l.role == role)
            return l;
    throw std::out_of_range("netns: no role \"" + role + "\" in run " + std::to_string(run_));
}

WallNetwork::Link& WallNetwork::link(const std::string& role) {
    return const_cast<Link&>(std::as_const(*this).link(role));
}

std::string WallNetwork::address(const std::string& role) const {
    return link(role).address;
}

std::vector<std::string> WallNetwork::inNamespace(const std::string& role,
                                                  std::vector<std::string> args) const {
    std::vector<std::string> wrapped{"ip", "netns", "exec", name(link(role).role)};
    wrapped.insert(wrapped.end(), std::make_move_iterator(args.begin()),
                   std::make_move_iterator(args.end()));
    return wrapped;
}

void WallNetwork::setLinkUp(const std::string& role, bool up) {
    // The bridge's end: the role's eth0 then loses its carrier, as with a pulled cable.
    runOrThrow({"ip", "-n", name(kNet), "link", "set", "v-" + link(role).role, up ? "up" : "down"});
    spdlog::info("netns: link of {} {}", role, up ? "restored" : "cut");
}

void WallNetwork::setLinkRate(const std::string& role, const std::string& rate) {
    Link& l = link(role);
    if (rate.empty() && l.rate.empty())
        return; // nothing to lift: tc fails deleting a qdisc that is not there
    const std::string burst = rate.empty() ? "" : tbfBurst(rate);
    // Each tbf shapes what leaves its interface: eth0 what the role sends, v-<role> on the
    // bridge what it receives.
    const std::pair<std::string, std::string> ends[] = {{name(role), "eth0"},
                                                        {name(kNet), "v-" + role}};
    for (const auto& [ns, device] : ends) {
        std::vector<std::string> tc{"tc", "-n", ns, "qdisc", rate.empty() ? "del" : "replace"};
        tc.insert(tc.end(), {"dev", device, "root"});
        if (!rate.empty())
            tc.insert(tc.end(), {"tbf", "rate", rate, "burst", burst, "latency", "200ms"});
        runOrThrow(tc);
    }
    l.rate = rate;
}

} // namespace npr
