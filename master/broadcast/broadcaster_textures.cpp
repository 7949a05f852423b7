// The broadcaster's textures: the render nodes hold no files of the master's. A snapshot's
// scene lists the canvas's user textures by hash; a node asks for those its cache lacks and
// each goes to it alone; one added while the wall runs goes to every node once.
#include "broadcast/broadcaster.h"

#include "protocol/texture_messages.h"

#include <spdlog/spdlog.h>

namespace npr {

const std::string& WallBroadcaster::scene(const Canvas& canvas) {
    const TextureLibrary& library = canvas.textures();
    if (library.version() != sceneVersion_) {
        scene_ = sceneWithTextures(options_.scene, userTextures(library));
        sceneVersion_ = library.version();
    }
    return scene_;
}

void WallBroadcaster::sendTo(const std::string& peer, Node& node, std::span<const uint8_t> bytes) {
    transport_.send(peer, bytes);
    wireBytes_ += bytes.size();
    egressBytes_ += bytes.size();
    node.bytesSent += bytes.size();
}

bool WallBroadcaster::handleTextureRequest(const Canvas& canvas,
                                           const MasterTransport::Incoming& in, Node& node,
                                           std::string& error) {
    TextureRequestMessage r;
    if (!decode(in.bytes, r, error))
        return false;
    const TextureLibrary& library = canvas.textures();
    size_t sent = 0, unknown = 0;
    for (const uint64_t hash : r.hashes) {
        bool found = false;
        for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image})
            if (const int index = library.find(kind, hash); index >= 0 && !found) {
                sendTo(in.peer, node,
                       encode(TextureMessage{uint32_t(index), library.list(kind)[size_t(index)]}));
                found = true;
            }
        sent += found, unknown += !found;
    }
    texturesSent_ += sent;
    if (unknown)
        spdlog::warn("tile {} asked for {} texture(s) the canvas does not have (an older "
                     "scene's): not sent",
                     r.node, unknown);
    spdlog::info("tile {}: sent {} texture(s) it asked for", r.node, sent);
    return true;
}

void WallBroadcaster::publishNewTextures(const Canvas& canvas) {
    const TextureLibrary& library = canvas.textures();
    for (const TextureKind kind : {TextureKind::Stroke, TextureKind::Image}) {
        const auto& list = library.list(kind);
        size_t& published = texturesPublished_[size_t(kind)];
        for (; published < list.size(); ++published) {
            publish(globalTopic(), encode(TextureMessage{uint32_t(published), list[published]}),
                    encoder_.grid().global());
            ++texturesSent_;
            spdlog::info("{} texture \"{}\" ({:016x}) added: sent to every node", toString(kind),
                         list[published].name, list[published].hash);
        }
    }
}

} // namespace npr
