// npr-wall --netns with real namespaces (needs root, as in CI): TCP from a node's namespace to
// the master's address, nothing left behind, stale namespaces of gone walls removed and live
// ones kept, a cut link refusing connections until restored, rate caps on both ends.
#include "supervisor/netns.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <arpa/inet.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>

namespace npr {
namespace {

/// Runs `args` (from PATH, no shell); returns its stdout, `ok` tells whether it exited 0.
std::string output(const std::vector<std::string>& args, bool* ok = nullptr) {
    int fds[2];
    if (::pipe(fds) != 0)
        return {};
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(fds[1], 1);
        ::close(fds[0]), ::close(fds[1]);
        std::vector<char*> argv;
        for (const auto& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execvp(argv[0], argv.data());
        ::_exit(127);
    }
    ::close(fds[1]);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;)
        text.append(buffer, size_t(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (ok)
        *ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return text;
}

bool succeeds(const std::vector<std::string>& args) {
    bool ok = false;
    output(args, &ok);
    return ok;
}

/// The namespaces named `npr-<run>-*` now, sorted.
std::vector<std::string> namespacesOf(int run) {
    const std::string prefix = "npr-" + std::to_string(run) + "-";
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/run/netns", ec))
        if (e.path().filename().string().starts_with(prefix))
            names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

bool exists(const std::string& name) {
    return std::filesystem::exists("/run/netns/" + name);
}

/// Deletes `names` at the end whatever happened, so a failing test leaves nothing behind.
struct NamespaceGuard {
    std::vector<std::string> names;
    ~NamespaceGuard() {
        for (const auto& n : names)
            if (exists(n))
                succeeds({"ip", "netns", "delete", n});
    }
};

/// A live process named npr-wall whose pid is the test's run id: removeStaleNamespaces in
/// any other process (a parallel test, a real npr-wall) leaves its namespaces alone, and no
/// real run can have its pid while it lives.
class FakeWall {
  public:
    FakeWall() {
        int ready[2];
        EXPECT_EQ(::pipe(ready), 0);
        pid_ = ::fork();
        if (pid_ == 0) {
            ::prctl(PR_SET_NAME, "npr-wall");
            if (::write(ready[1], "x", 1) != 1)
                ::_exit(1);
            for (;;)
                ::pause();
        }
        char c;
        EXPECT_EQ(::read(ready[0], &c, 1), 1); // named before anyone looks
        ::close(ready[0]), ::close(ready[1]);
    }
    ~FakeWall() {
        for (const auto& name : namespacesOf(pid_)) // whatever a failed test left
            succeeds({"ip", "netns", "delete", name});
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
    }
    int pid() const { return pid_; }

  private:
    pid_t pid_ = -1;
};

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0)
            ::close(fd);
    }
};

/// A TCP socket made inside namespace `name` (a socket keeps the namespace it was made in;
/// only this thread visits, and comes back).
int socketIn(const std::string& name) {
    Fd self{::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC)};
    Fd target{::open(("/run/netns/" + name).c_str(), O_RDONLY | O_CLOEXEC)};
    if (self.fd < 0 || target.fd < 0 || ::setns(target.fd, CLONE_NEWNET) != 0)
        return -1;
    const int s = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (::setns(self.fd, CLONE_NEWNET) != 0)
        std::abort(); // stuck in another namespace: every later test would lie
    return s;
}

sockaddr_in endpoint(const std::string& address, uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    ::inet_pton(AF_INET, address.c_str(), &a.sin_addr);
    return a;
}

/// Listens on `address` inside `name`; returns the port (0 if it could not).
uint16_t listenIn(Fd& listener, const std::string& name, const std::string& address) {
    listener.fd = socketIn(name);
    sockaddr_in a = endpoint(address, 0);
    socklen_t size = sizeof a;
    if (listener.fd < 0 || ::bind(listener.fd, (sockaddr*)&a, sizeof a) != 0 ||
        ::listen(listener.fd, 16) != 0 || ::getsockname(listener.fd, (sockaddr*)&a, &size) != 0)
        return 0;
    return ntohs(a.sin_port);
}

/// Connects from inside `name`; -1 if not connected within `timeoutMs`.
int connectFrom(const std::string& name, const std::string& address, uint16_t port, int timeoutMs) {
    Fd s{socketIn(name)};
    if (s.fd < 0)
        return -1;
    ::fcntl(s.fd, F_SETFL, O_NONBLOCK);
    const sockaddr_in a = endpoint(address, port);
    if (::connect(s.fd, (const sockaddr*)&a, sizeof a) != 0 && errno != EINPROGRESS)
        return -1;
    pollfd p{s.fd, POLLOUT, 0};
    int error = 1;
    socklen_t size = sizeof error;
    if (::poll(&p, 1, timeoutMs) != 1 ||
        ::getsockopt(s.fd, SOL_SOCKET, SO_ERROR, &error, &size) != 0 || error != 0)
        return -1;
    ::fcntl(s.fd, F_SETFL, 0);
    return std::exchange(s.fd, -1);
}

int acceptWithin(int listener, int timeoutMs, std::string* peer) {
    pollfd p{listener, POLLIN, 0};
    if (::poll(&p, 1, timeoutMs) != 1)
        return -1;
    sockaddr_in a{};
    socklen_t size = sizeof a;
    const int s = ::accept4(listener, (sockaddr*)&a, &size, SOCK_CLOEXEC);
    char text[INET_ADDRSTRLEN] = {};
    ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
    *peer = text;
    return s;
}

class Netns : public ::testing::Test {
  protected:
    void SetUp() override {
        // The wall's tests run as root (CI too): without it this is a failure, not a skip.
        ASSERT_NO_THROW(WallNetwork::requireNetAdmin());
    }
};

TEST_F(Netns, ANodeReachesTheMasterOverTcpFromItsOwnAddress) {
    FakeWall wall;
    WallNetwork net(wall.pid(), {"3", "ref"}, "");
    EXPECT_EQ(net.masterAddress(), "10.213.0.1");
    EXPECT_EQ(net.address("m"), "10.213.0.1");
    EXPECT_EQ(net.address("3"), "10.213.1.1");
    EXPECT_EQ(net.address("ref"), "10.213.1.2");
    Fd listener;
    const uint16_t port = listenIn(listener, net.name("m"), net.masterAddress());
    ASSERT_NE(port, 0);
    for (const std::string role : {"3", "ref"}) {
        Fd client{connectFrom(net.name(role), net.masterAddress(), port, 5000)};
        ASSERT_GE(client.fd, 0) << role;
        std::string peer;
        Fd served{acceptWithin(listener.fd, 5000, &peer)};
        ASSERT_GE(served.fd, 0) << role;
        EXPECT_EQ(peer, net.address(role)); // the node's own address, not a shared loopback
        char c = 0;
        ASSERT_EQ(::write(client.fd, "n", 1), 1);
        ASSERT_EQ(::read(served.fd, &c, 1), 1);
        EXPECT_EQ(c, 'n');
    }
}

TEST_F(Netns, AProgramRunInANamespaceSeesThatNamespacesAddress) {
    FakeWall wall;
    WallNetwork net(wall.pid(), {"3"}, "");
    EXPECT_EQ(net.inNamespace("3", {"true"}),
              (std::vector<std::string>{"ip", "netns", "exec", net.name("3"), "true"}));
    const std::string eth0 = output(net.inNamespace("3", {"ip", "-4", "-o", "addr", "show"}));
    EXPECT_NE(eth0.find("eth0    inet 10.213.1.1/16"), std::string::npos) << eth0;
    EXPECT_NE(output(net.inNamespace("m", {"ip", "-4", "-o", "addr", "show", "dev", "eth0"}))
                  .find("10.213.0.1/16"),
              std::string::npos);
    EXPECT_THROW(net.inNamespace("7", {"true"}), std::out_of_range);
}

TEST_F(Netns, TheDestructorLeavesNoNamespaceBehind) {
    FakeWall wall;
    const std::string run = "npr-" + std::to_string(wall.pid()) + "-";
    {
        WallNetwork net(wall.pid(), {"0", "1", "ref"}, "1mbit");
        EXPECT_EQ(
            namespacesOf(wall.pid()),
            (std::vector<std::string>{run + "0", run + "1", run + "m", run + "net", run + "ref"}));
    }
    EXPECT_TRUE(namespacesOf(wall.pid()).empty());
}

/// A pid that was ours a moment ago and is no process now.
pid_t deadPid() {
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit(0);
    ::waitpid(child, nullptr, 0);
    return child;
}

/// An npr-wall that has exited and that nobody has reaped (until the caller does).
pid_t zombieWall() {
    const pid_t child = ::fork();
    if (child == 0) {
        ::prctl(PR_SET_NAME, "npr-wall");
        ::_exit(0);
    }
    siginfo_t info;
    ::waitid(P_PID, id_t(child), &info, WEXITED | WNOWAIT); // exited, left unreaped
    return child;
}

TEST_F(Netns, StaleNamespacesOfGoneWallsAreRemovedAndNoOthers) {
    const std::string dead = std::to_string(deadPid()), self = std::to_string(::getpid());
    const pid_t zombie = zombieWall();
    FakeWall live;
    const std::string alive = std::to_string(live.pid());
    const std::vector<std::string> stale{"npr-" + dead + "-m", "npr-" + dead + "-net",
                                         "npr-" + self +
                                             "-m", // a live pid, but not npr-wall's: reused
                                         "npr-" + std::to_string(zombie) + "-3"};
    const std::vector<std::string> kept{"npr-" + alive + "-m", "npr-" + dead, "npr-x" + dead + "-m",
                                        "xnpr-" + dead + "-m"};
    NamespaceGuard guard;
    for (const auto& list : {stale, kept})
        for (const auto& name : list) {
            ASSERT_TRUE(succeeds({"ip", "netns", "add", name})) << name;
            guard.names.push_back(name);
        }
    // Its count is not asserted: a real npr-wall starting meanwhile may remove the same ones.
    WallNetwork::removeStaleNamespaces();
    ::waitpid(zombie, nullptr, 0);
    for (const auto& name : stale)
        EXPECT_FALSE(exists(name)) << name;
    for (const auto& name : kept)
        EXPECT_TRUE(exists(name)) << name;
}

TEST_F(Netns, ACutLinkRefusesConnectionsUntilItIsRestored) {
    FakeWall wall;
    WallNetwork net(wall.pid(), {"3", "4"}, "");
    Fd listener;
    const uint16_t port = listenIn(listener, net.name("m"), net.masterAddress());
    ASSERT_NE(port, 0);
    Fd before{connectFrom(net.name("3"), net.masterAddress(), port, 5000)};
    EXPECT_GE(before.fd, 0);
    net.setLinkUp("3", false);
    Fd cut{connectFrom(net.name("3"), net.masterAddress(), port, 1000)};
    EXPECT_LT(cut.fd, 0);
    Fd other{connectFrom(net.name("4"), net.masterAddress(), port, 5000)};
    EXPECT_GE(other.fd, 0); // only the one link is cut
    net.setLinkUp("3", true);
    Fd restored{connectFrom(net.name("3"), net.masterAddress(), port, 5000)};
    EXPECT_GE(restored.fd, 0);
}

TEST_F(Netns, ARateCapSitsOnBothEndsAndCanBeLifted) {
    FakeWall wall;
    WallNetwork net(wall.pid(), {"3"}, "10mbit");
    const auto qdisc = [&](const std::string& ns, const std::string& device) {
        return output({"tc", "-n", ns, "qdisc", "show", "dev", device});
    };
    // 10 Mbit/s is 12500 bytes per 10 ms: the 15000-byte floor holds.
    for (const auto& [ns, device] : {std::pair{net.name("3"), std::string("eth0")},
                                     {net.name("net"), "v-3"},
                                     {net.name("m"), "eth0"}}) {
        const std::string q = qdisc(ns, device);
        EXPECT_NE(q.find("tbf"), std::string::npos) << ns << " " << device << ": " << q;
        EXPECT_NE(q.find("rate 10Mbit burst 15000b"), std::string::npos) << q;
    }
    net.setLinkRate("3", "");
    EXPECT_EQ(qdisc(net.name("3"), "eth0").find("tbf"), std::string::npos);
    EXPECT_EQ(qdisc(net.name("net"), "v-3").find("tbf"), std::string::npos);
    EXPECT_NE(qdisc(net.name("m"), "eth0").find("tbf"), std::string::npos); // the others keep it
    net.setLinkRate("3", ""); // lifting twice is no error
    net.setLinkRate("3", "1gbit");
    EXPECT_NE(qdisc(net.name("3"), "eth0").find("rate 1Gbit burst 1250000b"), std::string::npos);
    Fd listener;
    const uint16_t port = listenIn(listener, net.name("m"), net.masterAddress());
    Fd client{connectFrom(net.name("3"), net.masterAddress(), port, 5000)};
    EXPECT_GE(client.fd, 0); // capped links still carry traffic
    EXPECT_THROW(net.setLinkRate("3", "fast"), std::invalid_argument);
}

TEST_F(Netns, ASetupFailingHalfWayRemovesWhatItMade) {
    FakeWall wall;
    const std::string taken = "npr-" + std::to_string(wall.pid()) + "-ref";
    ASSERT_TRUE(succeeds({"ip", "netns", "add", taken}));
    try {
        WallNetwork net(wall.pid(), {"3", "ref"}, "");
        ADD_FAILURE() << "made a namespace that exists";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("`ip netns add " + taken + "` failed"), std::string::npos) << what;
        EXPECT_NE(what.find("File exists"), std::string::npos) << what;
    }
    EXPECT_EQ(namespacesOf(wall.pid()), std::vector<std::string>{taken}); // not ours to delete
}

TEST_F(Netns, BadRolesAndRatesFailBeforeAnythingIsMade) {
    FakeWall wall;
    const int run = wall.pid();
    EXPECT_THROW(WallNetwork(run, {"abcdefghijklmn"}, ""), std::invalid_argument); // v-...: 16
    EXPECT_NO_THROW(WallNetwork(run, {"abcdefghijklm"}, ""));                      // 15 fits
    EXPECT_THROW(WallNetwork(run, {"m"}, ""), std::invalid_argument);
    EXPECT_THROW(WallNetwork(run, {"net"}, ""), std::invalid_argument);
    EXPECT_THROW(WallNetwork(run, {"1", "1"}, ""), std::invalid_argument);
    EXPECT_THROW(WallNetwork(run, {"a/b"}, ""), std::invalid_argument);
    EXPECT_THROW(WallNetwork(run, {"1"}, "fast"), std::invalid_argument);
    EXPECT_THROW(WallNetwork(run, {"1"}, "10 mbit"), std::invalid_argument);
    EXPECT_TRUE(namespacesOf(run).empty());
}

TEST_F(Netns, WithoutIproute2TheErrorSaysToInstallIt) {
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    ::setenv("PATH", "/nonexistent-npr-netns-test", 1);
    std::string what;
    try {
        WallNetwork net(::getpid(), {"3"}, "");
    } catch (const std::runtime_error& e) {
        what = e.what();
    }
    ::setenv("PATH", path.c_str(), 1);
    EXPECT_NE(what.find("install iproute2"), std::string::npos) << what;
    EXPECT_TRUE(namespacesOf(::getpid()).empty());
}

TEST_F(Netns, WithoutNetAdminTheErrorSaysToUseSudo) {
    EXPECT_EXIT(
        {
            if (::setresuid(65534, 65534, 65534) != 0) // nobody: the capabilities go with root
                std::_Exit(2);
            try {
                WallNetwork net(::getpid(), {"3"}, "");
            } catch (const std::runtime_error& e) {
                std::fprintf(stderr, "%s\n", e.what());
                std::_Exit(0);
            }
            std::_Exit(1);
        },
        ::testing::ExitedWithCode(0), "needs root \\(CAP_NET_ADMIN\\).*sudo");
}

TEST(NetnsAddresses, RolesFillTheSlash16From10_213_1_1) {
    EXPECT_EQ(WallNetwork::nodeAddress(0), "10.213.1.1");
    EXPECT_EQ(WallNetwork::nodeAddress(249), "10.213.1.250");
    EXPECT_EQ(WallNetwork::nodeAddress(250), "10.213.2.1");
    EXPECT_EQ(WallNetwork::nodeAddress(254 * 250 + 249), "10.213.255.250");
    EXPECT_THROW(WallNetwork::nodeAddress(255 * 250), std::out_of_range);
}

} // namespace
} // namespace npr
