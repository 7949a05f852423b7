// ZeroMQ transport between the master and its render nodes (cppzmq).
//
// The master binds a PUB socket (frame parts, swaps, bye: under topics, one copy for every
// node subscribed) and a ROUTER
// socket (hello, snapshot requests and snapshots, ready, heartbeats, stats: per node). A node
// connects a SUB and a DEALER. With CURVE keys both master sockets are CURVE servers and a
// ZAP handler admits only the node keys the master's key file lists; refusals are logged.
#pragma once

#include "protocol/regions.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// A CURVE key set (Z85 text, 40 characters each).
struct MasterKeys {
    std::string publicKey, secretKey;
    std::vector<std::string> nodePublicKeys; ///< the nodes admitted
};
struct NodeKeys {
    std::string masterPublicKey;
    std::string publicKey, secretKey;
};

/// Writes master.keys and node.keys (JSON) into `dir`: one master key pair, one node key
/// pair, each file holding what its side needs. Returns the two paths.
std::pair<std::filesystem::path, std::filesystem::path>
generateKeys(const std::filesystem::path& dir);
/// Read and validate a key file; InputError naming the file otherwise.
MasterKeys loadMasterKeys(const std::filesystem::path& file);
NodeKeys loadNodeKeys(const std::filesystem::path& file);

class MasterTransport {
  public:
    /// Binds both sockets; throws InputError naming the endpoint when it cannot.
    MasterTransport(const std::string& publishEndpoint, const std::string& controlEndpoint,
                    const MasterKeys* keys);
    ~MasterTransport();
    MasterTransport(const MasterTransport&) = delete;
    MasterTransport& operator=(const MasterTransport&) = delete;

    /// Publishes `message` under `topic` (shared/protocol/regions.h): the PUB socket sends it
    /// only to the nodes subscribed to the topic.
    void publish(const Topic& topic, std::span<const uint8_t> message);

    struct Incoming {
        std::string peer; ///< the ROUTER's routing id of the sender
        std::vector<uint8_t> bytes;
    };
    /// Waits until `deadline` for one control message, serving CURVE admission and logging
    /// refused handshakes meanwhile. False when the deadline passed.
    bool receive(Incoming& out, std::chrono::steady_clock::time_point deadline);
    /// Sends to one node (dropped if it has gone).
    void send(const std::string& peer, std::span<const uint8_t> message);

    size_t refusedConnections() const { return refused_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    size_t refused_ = 0;
};

class NodeTransport {
  public:
    NodeTransport(const std::string& publishEndpoint, const std::string& controlEndpoint,
                  const NodeKeys* keys);
    ~NodeTransport();
    NodeTransport(const NodeTransport&) = delete;
    NodeTransport& operator=(const NodeTransport&) = delete;

    void send(std::span<const uint8_t> message);
    /// What the broadcast socket receives: nothing until subscribed.
    void subscribe(const Topic& topic);
    void unsubscribe(const Topic& topic);

    enum class Source { None, Broadcast, Control };
    /// Waits until `deadline` for one message from either socket; a broadcast message's topic
    /// goes into `topic`.
    Source receive(std::vector<uint8_t>& out, Topic& topic,
                   std::chrono::steady_clock::time_point deadline);
    /// Every byte received on both sockets (topics included), as the master counts what it
    /// sends.
    uint64_t bytesReceived() const { return bytesReceived_; }

    /// A test hook: broadcast messages for which it returns true are dropped on arrival, as
    /// if the network had lost them.
    void setDropHook(std::function<bool(std::span<const uint8_t>)> hook) {
        drop_ = std::move(hook);
    }

  private:
    bool take(int socket, std::vector<uint8_t>& out, Topic& topic);

    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::function<bool(std::span<const uint8_t>)> drop_;
    uint64_t bytesReceived_ = 0;
};

/// A node's heartbeat from a thread and a connection of its own: a node drawing a long frame
/// (a whole-canvas reference on a loaded machine) is slow, not gone, and the master must not
/// drop it while it draws. The master knows these beats by the node id they carry.
class HeartbeatSender {
  public:
    HeartbeatSender(const std::string& controlEndpoint, const NodeKeys* keys, uint32_t node,
                    std::chrono::milliseconds period);
    ~HeartbeatSender(); ///< stops the thread
    HeartbeatSender(const HeartbeatSender&) = delete;
    HeartbeatSender& operator=(const HeartbeatSender&) = delete;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace npr
