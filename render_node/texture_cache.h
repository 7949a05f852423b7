// The node's textures by content: the master's scene lists the canvas's user textures by hash;
// those the node has seen are on its disk (one file a texture, named by its hash), the others
// it asks the master for and draws as plain squares until they come. So a node holds no file
// of the master's, and one that joins late draws textures made before it started.
#pragma once

#include "protocol/texture_messages.h"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace npr {

class MasterChannel;
class Renderer;

class TextureCache {
  public:
    using Clock = std::chrono::steady_clock;
    /// `dir` is made when the first texture is kept (a relative one under the working folder).
    TextureCache(std::filesystem::path dir, int tile);

    /// The scene's list: each texture into the renderer at its index, from the renderer itself,
    /// then the disk; a plain square for each still missing (asked for by `due`). True when the
    /// renderer changed.
    bool need(const std::string& scene, Renderer& renderer);
    /// A texture from the master (asked for, or added while the wall runs): kept on disk and
    /// put at its index unless the scene holds another texture there. True when the renderer
    /// changed (the tile is drawn again).
    bool arrived(const TextureMessage& message, Renderer& renderer);
    /// The hashes to ask for now: at once after `need`, then every second while some are
    /// missing (a request or its answer may be lost; a damaged answer is dropped on arrival).
    std::vector<uint64_t> due(Clock::time_point now);

    /// Sends `due`'s request, when there is one.
    void ask(MasterChannel& channel);
    /// {"missing", "fromDisk", "received"} for the node's stats.
    void stats(nlohmann::json& j) const;

    size_t missing() const { return missing_.size(); }
    uint64_t fromDisk() const { return fromDisk_; }
    uint64_t received() const { return received_; }

  private:
    std::filesystem::path fileOf(uint64_t hash) const;
    bool load(uint64_t hash, Texture& out);
    void keep(const Texture& texture);
    /// Puts `texture` at `index` of its kind, squares before it where the renderer has none.
    static bool place(Renderer& renderer, uint32_t index, const Texture& texture);

    std::filesystem::path dir_;
    int tile_;
    std::vector<TextureRef> refs_;    ///< the scene's list
    std::vector<TextureRef> missing_; ///< of refs_: not on disk, not yet arrived
    Clock::time_point nextAsk_{};     ///< when `due` asks again
    uint64_t fromDisk_ = 0, received_ = 0;
};

} // namespace npr
