// Supervisor: the processes of a wall on one machine. It starts children, restarts one that
// dies while the run goes on, and once the leader (the master) has finished gives the others
// a deadline to stop on their own (they follow the master's bye) before killing them.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace npr {

class Supervisor {
  public:
    /// `stopDeadline`: how long the other children may take to stop after the leader.
    explicit Supervisor(std::chrono::milliseconds stopDeadline = std::chrono::seconds(5));
    ~Supervisor(); ///< kills and reaps any child still running
    Supervisor(const Supervisor&) = delete;
    Supervisor& operator=(const Supervisor&) = delete;

    /// Starts `args` (args[0] looked up in PATH) as child `name`; returns its index. With
    /// `restart`, a child that exits with an error or a signal before the leader finishes is
    /// started again. Throws std::runtime_error when it cannot be started.
    size_t start(std::string name, std::vector<std::string> args, bool restart);

    /// Runs until child `leader` has exited and every other child has stopped or been killed
    /// at the deadline. `stopRequested` is polled; when it first holds, the leader gets SIGTERM
    /// (the master then says bye to the nodes). Returns the leader's wait status.
    int run(size_t leader, const std::function<bool()>& stopRequested);

    int restarts(size_t child) const { return children_[child].restarts; }
    int totalRestarts() const;
    pid_t pid(size_t child) const { return children_[child].pid; }

  private:
    struct Child {
        std::string name;
        std::vector<std::string> args;
        bool restart = false;
        pid_t pid = -1;
        int restarts = 0;
    };
    void exited(pid_t pid, int status, bool leaderDone);
    bool anyRunning(size_t except) const;
    void killLate(size_t leader);

    std::chrono::milliseconds stopDeadline_;
    std::vector<Child> children_;
};

/// "exit N" or "signal N", for logs.
std::string describeExit(int waitStatus);

} // namespace npr
