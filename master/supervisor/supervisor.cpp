// Supervisor: spawn, reap, restart, stop deadlines.
#include "supervisor/supervisor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>

extern char** environ;

namespace npr {
namespace {

pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (args.empty() || posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
        throw std::runtime_error("cannot start " +
                                 (args.empty() ? std::string("(nothing)") : args[0]));
    return pid;
}

} // namespace

std::string describeExit(int status) {
    if (WIFSIGNALED(status))
        return "signal " + std::to_string(WTERMSIG(status));
    return "exit " + std::to_string(WEXITSTATUS(status));
}

Supervisor::Supervisor(std::chrono::milliseconds stopDeadline) : stopDeadline_(stopDeadline) {}

Supervisor::~Supervisor() {
    for (Child& c : children_) {
        if (c.pid <= 0)
            continue;
        ::kill(c.pid, SIGKILL);
        waitpid(c.pid, nullptr, 0);
    }
}

size_t Supervisor::start(std::string name, std::vector<std::string> args, bool restart) {
    Child c{std::move(name), std::move(args), restart};
    c.pid = spawn(c.args);
    children_.push_back(std::move(c));
    return children_.size() - 1;
}

int Supervisor::totalRestarts() const {
    int n = 0;
    for (const Child& c : children_)
        n += c.restarts;
    return n;
}

void Supervisor::exited(pid_t pid, int status, bool leaderDone) {
    for (Child& c : children_) {
        if (c.pid != pid)
            continue;
        c.pid = -1;
        const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (leaderDone || clean || !c.restart)
            return;
        ++c.restarts;
        spdlog::warn("{} died ({}): restarting it (restart {})", c.name, describeExit(status),
                     c.restarts);
        c.pid = spawn(c.args);
        return;
    }
}

bool Supervisor::anyRunning(size_t except) const {
    for (size_t i = 0; i < children_.size(); ++i)
        if (i != except && children_[i].pid > 0)
            return true;
    return false;
}

void Supervisor::killLate(size_t leader) {
    for (size_t i = 0; i < children_.size(); ++i) {
        if (i == leader || children_[i].pid <= 0)
            continue;
        spdlog::warn("{} did not stop after {}: killing it", children_[i].name,
                     children_[leader].name);
        ::kill(children_[i].pid, SIGKILL);
    }
}

int Supervisor::run(size_t leader, const std::function<bool()>& stopRequested) {
    using Clock = std::chrono::steady_clock;
    int leaderStatus = 0;
    bool leaderDone = false, forwarded = false, killed = false;
    Clock::time_point deadline = Clock::time_point::max();
    while (true) {
        if (!forwarded && !leaderDone && stopRequested && stopRequested()) {
            ::kill(children_[leader].pid, SIGTERM);
            forwarded = true;
        }
        int status = 0;
        const pid_t pid = waitpid(-1, &status, WNOHANG);
        if (pid > 0 && pid == children_[leader].pid) {
            children_[leader].pid = -1;
            leaderDone = true;
            leaderStatus = status;
            deadline = Clock::now() + stopDeadline_;
            spdlog::info("{} finished ({})", children_[leader].name, describeExit(status));
        } else if (pid > 0) {
            exited(pid, status, leaderDone || forwarded || (stopRequested && stopRequested()));
        } else {
            if (leaderDone && !anyRunning(leader))
                return leaderStatus;
            if (leaderDone && !killed && Clock::now() > deadline)
                killLate(leader), killed = true;
            if (pid < 0 && !anyRunning(children_.size()))
                return leaderStatus; // nothing left to wait for
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
}

} // namespace npr
