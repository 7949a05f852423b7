// The ZeroMQ transport.
#include "transport/transport.h"

#include "core/error.h"
#include "core/json_file.h"
#include "protocol/message.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace npr {

namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";
constexpr int kHighWater =
    100000; // messages queued per peer before ZeroMQ drops (a gap, then a snapshot)

int msUntil(std::chrono::steady_clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    return int(std::clamp<int64_t>(left, 0, 1000));
}

/// zmq::poll that treats a signal (EINTR: SIGTERM asking us to stop) as "nothing yet"; false
/// then, so the caller returns to its loop and sees the stop flag.
bool pollOnce(zmq::pollitem_t* items, size_t n, std::chrono::steady_clock::time_point deadline) {
    try {
        zmq::poll(items, n, std::chrono::milliseconds(msUntil(deadline)));
        return true;
    } catch (const zmq::error_t& e) {
        if (e.num() == EINTR)
            return false;
        throw;
    }
}

bool validZ85Key(const std::string& key) {
    if (key.size() != 40)
        return false;
    uint8_t bytes[32];
    return zmq_z85_decode(bytes, key.c_str()) != nullptr;
}

std::string keyField(const nlohmann::json& j, const char* key, std::vector<std::string>& errors) {
    if (!j.contains(key) || !j[key].is_string() || !validZ85Key(j[key].get<std::string>())) {
        errors.push_back(std::string(key) + " must be a 40-character Z85 CURVE key");
        return {};
    }
    return j[key].get<std::string>();
}

} // namespace

std::pair<std::filesystem::path, std::filesystem::path>
generateKeys(const std::filesystem::path& dir) {
    char masterPublic[41], masterSecret[41], nodePublic[41], nodeSecret[41];
    if (zmq_curve_keypair(masterPublic, masterSecret) != 0 ||
        zmq_curve_keypair(nodePublic, nodeSecret) != 0)
        throw std::runtime_error("this libzmq cannot make CURVE keys (built without libsodium?)");
    std::filesystem::create_directories(dir);
    const auto master = dir / "master.keys", node = dir / "node.keys";
    const nlohmann::json m = {{"format", "npr-master-keys"},
                              {"publicKey", masterPublic},
                              {"secretKey", masterSecret},
                              {"nodePublicKeys", {nodePublic}}};
    const nlohmann::json n = {{"format", "npr-node-keys"},
                              {"masterPublicKey", masterPublic},
                              {"publicKey", nodePublic},
                              {"secretKey", nodeSecret}};
    for (const auto& [file, j] : {std::pair{master, m}, std::pair{node, n}}) {
        std::ofstream out(file, std::ios::trunc);
        out << j.dump(2) << "\n";
        if (!out)
            throw InputError(file, "cannot write the key file");
        std::filesystem::permissions(file, std::filesystem::perms::owner_read |
                                               std::filesystem::perms::owner_write);
    }
    return {master, node};
}

MasterKeys loadMasterKeys(const std::filesystem::path& file) {
    const nlohmann::json j = readJsonFile(file, "npr-master-keys", "master key");
    std::vector<std::string> errors;
    MasterKeys k;
    k.publicKey = keyField(j, "publicKey", errors);
    k.secretKey = keyField(j, "secretKey", errors);
    if (!j.contains("nodePublicKeys") || !j["nodePublicKeys"].is_array() ||
        j["nodePublicKeys"].empty())
        errors.push_back("nodePublicKeys must list the public keys of the nodes to admit");
    else
        for (const auto& key : j["nodePublicKeys"]) {
            if (key.is_string() && validZ85Key(key.get<std::string>()))
                k.nodePublicKeys.push_back(key.get<std::string>());
            else
                errors.push_back("nodePublicKeys holds something that is not a Z85 CURVE key");
        }
    throwIfProblems(file, errors);
    return k;
}

NodeKeys loadNodeKeys(const std::filesystem::path& file) {
    const nlohmann::json j = readJsonFile(file, "npr-node-keys", "node key");
    std::vector<std::string> errors;
    NodeKeys k;
    k.masterPublicKey = keyField(j, "masterPublicKey", errors);
    k.publicKey = keyField(j, "publicKey", errors);
    k.secretKey = keyField(j, "secretKey", errors);
    throwIfProblems(file, errors);
    return k;
}

// ---- master ------------------------------------------------------------------------------

struct MasterTransport::Impl {
    zmq::context_t context{1};
    zmq::socket_t pub{context, zmq::socket_type::pub};
    zmq::socket_t router{context, zmq::socket_type::router};
    std::unique_ptr<zmq::socket_t> zap;     ///< CURVE admission (only with keys)
    std::unique_ptr<zmq::socket_t> monitor; ///< handshake failures of the control socket
    std::vector<std::string> admitted;
    /// Refusals per peer address: the first is logged, then one summary every ten seconds
    /// (a refused node retries several times a second).
    struct Refusals {
        size_t count = 0, logged = 0;
        std::chrono::steady_clock::time_point last{};
    };
    std::map<std::string, Refusals> refusals;
    bool shouldLog(const std::string& address) {
        Refusals& r = refusals[address];
        ++r.count;
        const auto now = std::chrono::steady_clock::now();
        if (r.logged && now - r.last < std::chrono::seconds(10))
            return false;
        r.logged = r.count;
        r.last = now;
        return true;
    }
};

MasterTransport::MasterTransport(const std::string& publishEndpoint,
                                 const std::string& controlEndpoint, const MasterKeys* keys)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.pub.set(zmq::sockopt::sndhwm, kHighWater);
    m.pub.set(zmq::sockopt::linger, 200);
    m.router.set(zmq::sockopt::sndhwm, kHighWater);
    m.router.set(zmq::sockopt::rcvhwm, kHighWater);
    m.router.set(zmq::sockopt::linger, 200);
    m.router.set(zmq::sockopt::router_mandatory, 0);
    m.router.set(zmq::sockopt::maxmsgsize,
                 int64_t(1) << 20); // control messages are small: a peer sending more is cut off
    if (keys) {
        m.zap = std::make_unique<zmq::socket_t>(m.context, zmq::socket_type::rep);
        m.zap->bind(kZapEndpoint);
        m.admitted = keys->nodePublicKeys;
        for (zmq::socket_t* s : {&m.pub, &m.router}) {
            s->set(zmq::sockopt::curve_server, 1);
            s->set(zmq::sockopt::curve_secretkey, keys->secretKey);
            s->set(zmq::sockopt::zap_domain, "npr-wall");
        }
    }
    zmq_socket_monitor(m.router.handle(), "inproc://npr-control-monitor",
                       ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                           ZMQ_EVENT_HANDSHAKE_FAILED_AUTH);
    m.monitor = std::make_unique<zmq::socket_t>(m.context, zmq::socket_type::pair);
    m.monitor->connect("inproc://npr-control-monitor");
    for (auto [socket, endpoint] :
         {std::pair{&m.pub, &publishEndpoint}, std::pair{&m.router, &controlEndpoint}}) {
        try {
            socket->bind(*endpoint);
        } catch (const zmq::error_t& e) {
            throw InputError(*endpoint, std::string("cannot listen: ") + e.what());
        }
    }
    spdlog::info("master listening: deltas on {}, control on {}{}", publishEndpoint,
                 controlEndpoint,
                 keys ? " (CURVE: encrypted, only listed node keys admitted)"
                      : " (no keys: open and unencrypted)");
}

MasterTransport::~MasterTransport() = default;

void MasterTransport::publish(const Topic& topic, std::span<const uint8_t> message) {
    Impl& m = *impl_;
    m.pub.send(zmq::buffer(topic.data(), topic.size()),
               zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    m.pub.send(zmq::buffer(message.data(), message.size()), zmq::send_flags::dontwait);
}

void MasterTransport::send(const std::string& peer, std::span<const uint8_t> message) {
    Impl& m = *impl_;
    m.router.send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    m.router.send(zmq::buffer(message.data(), message.size()), zmq::send_flags::dontwait);
}

bool MasterTransport::receive(Incoming& out, std::chrono::steady_clock::time_point deadline) {
    Impl& m = *impl_;
    for (;;) {
        std::vector<zmq::pollitem_t> items{{m.router.handle(), 0, ZMQ_POLLIN, 0},
                                           {m.monitor->handle(), 0, ZMQ_POLLIN, 0}};
        if (m.zap)
            items.push_back({m.zap->handle(), 0, ZMQ_POLLIN, 0});
        if (!pollOnce(items.data(), items.size(), deadline))
            return false;
        if (items.size() > 2 && (items[2].revents & ZMQ_POLLIN)) {
            // ZAP request: version, request id, domain, address, routing id, mechanism, key.
            std::vector<zmq::message_t> request;
            if (zmq::recv_multipart(*m.zap, std::back_inserter(request)) && request.size() >= 7) {
                const std::string address = request[3].to_string(),
                                  mechanism = request[5].to_string();
                bool ok = false;
                std::string key;
                if (mechanism == "CURVE" && request[6].size() == 32) {
                    char z85[41];
                    zmq_z85_encode(z85, static_cast<const uint8_t*>(request[6].data()), 32);
                    key = z85;
                    ok = std::find(m.admitted.begin(), m.admitted.end(), key) != m.admitted.end();
                }
                if (!ok) {
                    ++refused_;
                    if (m.shouldLog(address))
                        spdlog::warn("refused a node at {}: its {} key {} is not in the master's "
                                     "key file ({} attempt(s))",
                                     address, mechanism, key.empty() ? "(none)" : key,
                                     m.refusals[address].count);
                }
                std::array<zmq::const_buffer, 6> reply{
                    zmq::buffer(std::string_view("1.0")),
                    zmq::buffer(request[1].data(), request[1].size()),
                    zmq::buffer(std::string_view(ok ? "200" : "400")),
                    zmq::buffer(std::string_view(ok ? "OK" : "unknown key")),
                    zmq::buffer(std::string_view("")),
                    zmq::buffer(std::string_view(""))};
                zmq::send_multipart(*m.zap, reply);
            }
            continue;
        }
        if (items[1].revents & ZMQ_POLLIN) {
            std::vector<zmq::message_t> event;
            if (zmq::recv_multipart(*m.monitor, std::back_inserter(event)) && event.size() == 2) {
                ++refused_;
                const std::string address = event[1].to_string();
                if (m.shouldLog(address))
                    spdlog::warn("refused a connection to the control socket from {}: the CURVE "
                                 "handshake failed (wrong master key?) "
                                 "({} attempt(s))",
                                 address, m.refusals[address].count);
            }
            continue;
        }
        if (items[0].revents & ZMQ_POLLIN) {
            std::vector<zmq::message_t> parts;
            if (!zmq::recv_multipart(m.router, std::back_inserter(parts),
                                     zmq::recv_flags::dontwait))
                continue;
            if (parts.size() != 2) {
                spdlog::warn("dropped a control message of {} parts (expected one)",
                             parts.empty() ? 0 : parts.size() - 1);
                continue;
            }
            out.peer = parts[0].to_string();
            const auto* data = static_cast<const uint8_t*>(parts[1].data());
            out.bytes.assign(data, data + parts[1].size());
            return true;
        }
        if (std::chrono::steady_clock::now() >= deadline)
            return false;
    }
}

// ---- node --------------------------------------------------------------------------------

struct NodeTransport::Impl {
    zmq::context_t context{1};
    zmq::socket_t sub{context, zmq::socket_type::sub};
    zmq::socket_t dealer{context, zmq::socket_type::dealer};
};

NodeTransport::NodeTransport(const std::string& publishEndpoint, const std::string& controlEndpoint,
                             const NodeKeys* keys)
    : impl_(std::make_unique<Impl>()) {
    Impl& n = *impl_;
    n.sub.set(zmq::sockopt::rcvhwm, kHighWater);
    n.dealer.set(zmq::sockopt::linger, 200); // the last stats reach the master
    n.sub.set(zmq::sockopt::linger, 0);
    for (zmq::socket_t* s : {&n.sub, &n.dealer})
        s->set(zmq::sockopt::maxmsgsize, int64_t(kWireHeaderSize + kWireMaxPayload));
    n.dealer.set(zmq::sockopt::sndhwm, 1000);
    if (keys)
        for (zmq::socket_t* s : {&n.sub, &n.dealer}) {
            s->set(zmq::sockopt::curve_serverkey, keys->masterPublicKey);
            s->set(zmq::sockopt::curve_publickey, keys->publicKey);
            s->set(zmq::sockopt::curve_secretkey, keys->secretKey);
        }
    for (auto [socket, endpoint] :
         {std::pair{&n.sub, &publishEndpoint}, std::pair{&n.dealer, &controlEndpoint}}) {
        try {
            socket->connect(*endpoint);
        } catch (const zmq::error_t& e) {
            throw InputError(*endpoint, std::string("cannot connect: ") + e.what());
        }
    }
}

NodeTransport::~NodeTransport() = default;

void NodeTransport::send(std::span<const uint8_t> message) {
    impl_->dealer.send(zmq::buffer(message.data(), message.size()), zmq::send_flags::dontwait);
}

void NodeTransport::subscribe(const Topic& topic) {
    impl_->sub.set(zmq::sockopt::subscribe,
                   std::string_view(reinterpret_cast<const char*>(topic.data()), topic.size()));
}

void NodeTransport::unsubscribe(const Topic& topic) {
    impl_->sub.set(zmq::sockopt::unsubscribe,
                   std::string_view(reinterpret_cast<const char*>(topic.data()), topic.size()));
}

namespace {

/// Reads the rest of a multi-part message and drops it.
void discardRest(zmq::socket_t& s, zmq::message_t& m) {
    while (m.more() && s.recv(m, zmq::recv_flags::dontwait)) {
    }
}

} // namespace

bool NodeTransport::take(int socket, std::vector<uint8_t>& out, Topic& topic) {
    Impl& n = *impl_;
    zmq::socket_t& s = socket == 0 ? n.dealer : n.sub;
    zmq::message_t m;
    if (!s.recv(m, zmq::recv_flags::dontwait))
        return false;
    // The control socket's messages are one part; the broadcast's two: topic, message.
    if (socket == 1) {
        if (!m.more() || m.size() == 0 || m.size() > topic.bytes.size()) {
            discardRest(s, m);
            spdlog::warn("dropped a broadcast message without a topic");
            return false;
        }
        std::memcpy(topic.bytes.data(), m.data(), m.size());
        topic.length = uint8_t(m.size());
        bytesReceived_ += m.size();
        if (!s.recv(m, zmq::recv_flags::dontwait))
            return false;
    }
    bytesReceived_ += m.size();
    if (m.more()) { // a stranger's: drop the rest
        discardRest(s, m);
        spdlog::warn("dropped a multi-part message");
        return false;
    }
    const auto* data = static_cast<const uint8_t*>(m.data());
    if (socket == 1 && drop_ && drop_(std::span(data, m.size())))
        return false;
    out.assign(data, data + m.size());
    return true;
}

NodeTransport::Source NodeTransport::receive(std::vector<uint8_t>& out, Topic& topic,
                                             std::chrono::steady_clock::time_point deadline) {
    Impl& n = *impl_;
    for (;;) {
        zmq::pollitem_t items[] = {{n.dealer.handle(), 0, ZMQ_POLLIN, 0},
                                   {n.sub.handle(), 0, ZMQ_POLLIN, 0}};
        if (!pollOnce(items, 2, deadline))
            return Source::None;
        for (int i = 0; i < 2; ++i)
            if ((items[i].revents & ZMQ_POLLIN) && take(i, out, topic))
                return i == 0 ? Source::Control : Source::Broadcast;
        if (std::chrono::steady_clock::now() >= deadline)
            return Source::None;
    }
}

// ---- heartbeat thread ----------------------------------------------------------------------

struct HeartbeatSender::Impl {
    zmq::context_t context{1};
    zmq::socket_t dealer{context, zmq::socket_type::dealer};
    std::mutex mutex;
    std::condition_variable wake;
    bool stop = false;
    std::thread thread;
};

HeartbeatSender::HeartbeatSender(const std::string& controlEndpoint, const NodeKeys* keys,
                                 uint32_t node, std::chrono::milliseconds period)
    : impl_(std::make_unique<Impl>()) {
    Impl& h = *impl_;
    h.dealer.set(zmq::sockopt::linger, 0);
    h.dealer.set(zmq::sockopt::sndhwm, 4); // beats that cannot go are not worth keeping
    if (keys) {
        h.dealer.set(zmq::sockopt::curve_serverkey, keys->masterPublicKey);
        h.dealer.set(zmq::sockopt::curve_publickey, keys->publicKey);
        h.dealer.set(zmq::sockopt::curve_secretkey, keys->secretKey);
    }
    h.dealer.connect(controlEndpoint);
    h.thread = std::thread([&h, node, period] {
        std::unique_lock lock(h.mutex);
        while (!h.wake.wait_for(lock, period, [&] { return h.stop; })) {
            const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                std::chrono::steady_clock::now().time_since_epoch());
            const auto beat = encode(HeartbeatMessage{node, uint64_t(now.count())});
            h.dealer.send(zmq::buffer(beat.data(), beat.size()), zmq::send_flags::dontwait);
        }
    });
}

HeartbeatSender::~HeartbeatSender() {
    {
        std::lock_guard lock(impl_->mutex);
        impl_->stop = true;
    }
    impl_->wake.notify_all();
    impl_->thread.join();
}

} // namespace npr
