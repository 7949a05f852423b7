// The broadcaster's side of the status page (master/app/wall_operator.h): the tiles as the
// page shows them, its requests to one tile's node, the thumbnails that come back.
#include "broadcast/broadcaster.h"

namespace npr {

using Clock = std::chrono::steady_clock;

bool WallBroadcaster::handleThumbnail(const MasterTransport::Incoming& in, const Node& node,
                                      bool known, std::string& error) {
    ThumbnailMessage t;
    if (!decode(in.bytes, t, error))
        return false;
    if (!known || t.node != node.tile) // only from a node that said hello, of its own tile
        return error = "a thumbnail of tile " + std::to_string(t.node) + " from another node",
               false;
    if (onThumbnail_)
        onThumbnail_(t);
    return true;
}

size_t WallBroadcaster::sendOperator(int tile, const OperatorMessage& request) {
    const std::vector<uint8_t> bytes = encode(request);
    size_t sent = 0;
    for (auto& [id, node] : nodes_)
        if (node.live && !node.holds.empty() && (tile == kAllTiles || int(node.tile) == tile)) {
            transport_.send(id, bytes);
            node.bytesSent += bytes.size(), wireBytes_ += bytes.size(),
                egressBytes_ += bytes.size();
            ++sent;
        }
    return sent;
}

nlohmann::json WallBroadcaster::tileStatus() const {
    nlohmann::json tiles = nlohmann::json::array();
    const auto now = Clock::now();
    for (const TileConfig& t : config_.tiles) {
        const Node* newest = nullptr; // a restarted node is a new connection
        for (const auto& [id, node] : nodes_)
            if (int(node.tile) == t.id && !node.holds.empty() &&
                (!newest || node.lastSeen > newest->lastSeen))
                newest = &node;
        nlohmann::json j = {{"id", t.id}, {"rect", {t.x, t.y, t.width, t.height}}};
        if (!newest) {
            j["state"] = "not joined";
            tiles.push_back(j);
            continue;
        }
        const Node& n = *newest;
        // Four heartbeats missed (their own thread sends them, however long a frame takes):
        // gone for the page, though the wall waits heartbeatTimeoutMs before dropping it.
        const bool silent = now - n.lastSeen > std::chrono::milliseconds(4 * config_.heartbeatMs);
        j["state"] = !n.live || silent ? "dropped"
                     : !n.hasReady     ? "not joined"
                     : n.degraded      ? "degraded"
                                       : "live";
        j["lastSeenMs"] = std::chrono::duration<double, std::milli>(now - n.lastSeen).count();
        j["bytesSent"] = n.bytesSent;
        j["degradedCount"] = n.degradedCount;
        j["barrierWaitMs"] = n.readyDelayMs < 0 ? nlohmann::json() : nlohmann::json(n.readyDelayMs);
        j["snapshotsSent"] = n.snapshots;
        j["stats"] = n.stats;
        tiles.push_back(j);
    }
    return tiles;
}

} // namespace npr
