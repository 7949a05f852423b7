// WallNetwork: npr-wall --netns, one Linux network namespace per process of the wall (the
// master and every render node), joined by veth pairs to one bridge, each with its own IPv4
// address, so one machine carries the traffic the way a cluster's switch would.
#pragma once

#include <string>
#include <vector>

namespace npr {

/// The namespaces are `npr-<run>-<role>`: `m` the master, a tile id or `ref` a node, `net` the
/// one holding the bridge `br0` (nothing is made in the host's namespace). Each role's
/// namespace has `lo` and `eth0`, whose veth peer in `net` is `v-<role>`. Addresses come from
/// 10.213.0.0/16: the master 10.213.0.1, the roles from 10.213.1.1 on (nodeAddress).
///
/// Every change runs `ip` or `tc` (iproute2) as a child and waits for it; do not call these
/// while another thread reaps any child with waitpid(-1) (Supervisor::run), which could take
/// the exit status away (the outcome is then judged by what the command wrote on stderr).
class WallNetwork {
  public:
    /// Makes the master's namespace and one for each of `roles` (tile ids, `ref`: letters,
    /// digits, `_`, `.`, `-`, at most 13 characters so that `v-<role>` fits an interface
    /// name), with `linkRate` (tc rate syntax, "100mbit"; "" for none) on every link. Throws
    /// std::invalid_argument for bad roles or rate, std::runtime_error without root or iproute2
    /// or when a command fails (quoting it and its stderr); what was made is removed first.
    WallNetwork(int run, const std::vector<std::string>& roles, const std::string& linkRate);
    ~WallNetwork(); ///< deletes every namespace this run made (their veths go with them)
    WallNetwork(const WallNetwork&) = delete;
    WallNetwork& operator=(const WallNetwork&) = delete;

    /// Deletes each `npr-<pid>-<role>` namespace whose npr-wall <pid> is gone (no such
    /// process, or one whose name is not npr-wall: a reused pid); never touches any other.
    /// Returns how many were deleted; a failed delete is logged, not thrown.
    static int removeStaleNamespaces();
    /// Throws std::runtime_error saying to use sudo unless we are root or hold CAP_NET_ADMIN.
    static void requireNetAdmin();
    /// The address of the role at `index` in the constructor's list: 10.213.1.1 ... 1.250,
    /// then 10.213.2.1 and so on. Throws std::out_of_range past the /16.
    static std::string nodeAddress(size_t index);

    int run() const { return run_; }
    std::string name(const std::string& role) const;    ///< `npr-<run>-<role>`, for any role
    std::string address(const std::string& role) const; ///< throws std::out_of_range if unknown
    std::string masterAddress() const { return links_.front().address; }
    /// `args` run inside `role`'s namespace: {"ip", "netns", "exec", name(role), args...}.
    /// ip execs the program in place, so a Supervisor's pid is the program's own.
    std::vector<std::string> inNamespace(const std::string& role,
                                         std::vector<std::string> args) const;

    /// Cuts (false) or restores (true) `role`'s link at the bridge, for fault injection.
    void setLinkUp(const std::string& role, bool up);
    /// Caps both directions of `role`'s link to `rate` (tc syntax); "" lifts the cap.
    void setLinkRate(const std::string& role, const std::string& rate);

  private:
    struct Link {
        std::string role, address;
        std::string rate; ///< "" while uncapped
    };
    Link& link(const std::string& role);
    const Link& link(const std::string& role) const;
    void makeNamespace(const std::string& role);
    void makeLink(const Link& link);
    void removeMade() noexcept;

    int run_;
    std::vector<Link> links_;       ///< the master's first
    std::vector<std::string> made_; ///< namespaces created, in order
};

} // namespace npr
