// The node's side of the wire (Tide's WallFromMasterChannel): what a node sends to the master,
// and the one place that knows which message types arrive on which socket and decodes them.
#pragma once

#include "protocol/buffer_image.h"
#include "protocol/message.h"
#include "protocol/operator_messages.h"
#include "protocol/snapshot.h"
#include "protocol/texture_messages.h"
#include "test_hooks.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace npr {

/// What the master sends, already decoded and checked (deltas stay bytes: a node that waits
/// for a snapshot holds them as they came).
class ChannelListener {
  public:
    virtual void onSnapshot(Snapshot&& snapshot) = 0;
    /// A part of a frame (shared/protocol/delta.h), with the region its topic names (the grid's
    /// global part: `global`).
    virtual void onPart(bool global, uint32_t region, const std::vector<uint8_t>& bytes) = 0;
    virtual void onSwap(const SwapMessage& swap) = 0;
    virtual void onPattern(const PatternMessage& pattern) = 0;
    virtual void onBye(const ByeMessage& bye) = 0;
    /// The status page's request (the master sends it to this node alone).
    virtual void onOperator(const OperatorMessage& request) = 0;
    /// A texture the node asked for (control socket) or one added while the wall runs
    /// (broadcast), its bytes checked against its hash.
    virtual void onTexture(TextureMessage&& texture) = 0;
    /// A buffer of the active layer as a picture (protocol/buffer_image.h).
    virtual void onBufferImage(BufferImageMessage&& image) = 0;

  protected:
    ~ChannelListener() = default;
};

class MasterChannel {
  public:
    /// Connects to the config's master (`masterHost` overrides its host), with CURVE keys
    /// when the config has them.
    /// `rect`: the canvas rectangle the node shows (the master sends it the regions around it).
    MasterChannel(const WallConfig& wall, const std::string& masterHost, uint32_t nodeId,
                  int tileId, const NodeRect& rect);

    uint32_t nodeId() const { return id_; }
    void setRect(const NodeRect& rect) { rect_ = rect; }
    /// The grid the node has (from its config, then from the master's snapshots): the master
    /// leaves it out of a snapshot when it is its own. `forget`: ask for it with the next one.
    const RegionGrid& grid() const { return grid_; }
    void setGrid(const RegionGrid& grid) { grid_ = grid, gridKnown_ = true; }
    void forgetGrid() { gridKnown_ = false; }
    /// Subscribes to these regions' parts (increasing), and to no others; the global topic and
    /// the node's own always.
    void hold(const std::vector<uint32_t>& regions);
    void hello();
    void requestSnapshot();
    void heartbeat();
    void ready(uint64_t frame);
    void stats(const nlohmann::json& stats);
    void pointer(uint32_t contact, InputMessage::State state, float x, float y);
    /// Any other message for the master (a thumbnail).
    void send(std::span<const uint8_t> message) { transport_.send(message); }

    /// Waits until `deadline` for one message and hands it to `listener`; a malformed or
    /// misplaced one is counted and logged (the first few). False when nothing arrived.
    bool receive(ChannelListener& listener, std::chrono::steady_clock::time_point deadline);
    /// Counts and logs (the first 20) a message the node could not use.
    void malformed(const std::string& what);
    uint64_t malformedCount() const { return malformed_; }
    uint64_t bytesReceived() const { return transport_.bytesReceived(); }

    /// Test hook (render_node/test_hooks.h): the delta of this frame is lost once on arrival.
    void dropDeltaOnce(uint64_t frame);
    /// Test hook: the first `count` texture messages arrive with a pixel byte flipped.
    void corruptTextures(uint64_t count) { corruptTextures_ = count; }
    /// The hooks that act on what arrives (render_node/test_hooks.h).
    void applyTestHooks(const NodeTestHooks& hooks) {
        if (hooks.dropDelta)
            dropDeltaOnce(*hooks.dropDelta);
        corruptTextures(hooks.corruptTextures);
    }

  private:
    void dispatchControl(ChannelListener& listener);
    void dispatchBroadcast(ChannelListener& listener);
    void texture(ChannelListener& listener);

    std::unique_ptr<NodeKeys> keys_;
    NodeTransport transport_;
    HeartbeatSender beats_; ///< alive while a long frame is drawn
    uint32_t id_;
    int tile_;
    NodeRect rect_;
    RegionGrid grid_;
    bool gridKnown_ = true;
    std::vector<uint32_t> held_;
    Topic topic_{};
    uint64_t malformed_ = 0;
    bool dropped_ = false;
    uint64_t corruptTextures_ = 0;
    std::vector<uint8_t> bytes_; ///< reused: deltas arrive every frame
};

} // namespace npr
