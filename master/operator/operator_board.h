// Where the status page's HTTP threads and the master's frame loop meet: requests queued for
// the loop (which alone touches the canvas, the journal and the nodes) and answered by it; the
// status the loop publishes a few times a second; the tiles' thumbnails as they arrive.
#pragma once

#include "protocol/operator_messages.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace npr::op {

inline constexpr int kAllTiles = -1;

enum class Action {
    Pattern,
    Restart,
    ReloadCalibration,
    Checkpoint,
    Save,
    Clear,
    Pause,
    Resume,
    Thumbnail
};
const char* toString(Action action);

struct Request {
    Action action = Action::Checkpoint;
    int tile = kAllTiles;
    std::string pattern;  ///< Pattern: a set-up pattern or "off"
    bool history = false; ///< Clear: the saved document keeps the undo history
    std::string client;   ///< the requester's address, for the log
    uint64_t id = 0;      ///< given by the board
};

struct Reply {
    int status = 200;
    nlohmann::json body = {{"ok", true}};
    static Reply error(int status, std::string why) {
        return {status, {{"error", std::move(why)}}};
    }
};

class OperatorBoard {
  public:
    /// An HTTP thread: queues `request` for the loop and waits for its reply. When the loop
    /// does not take it within `timeout` it is withdrawn (it never runs) and 503 comes back.
    Reply call(Request request, std::chrono::milliseconds timeout);
    /// The loop: the requests waiting, oldest first; each must be answered.
    std::vector<Request> take();
    void answer(uint64_t id, Reply reply);

    /// The loop: the status as it is now.
    void publish(nlohmann::json status);
    /// The newest status (null before the first) and its number.
    std::shared_ptr<const nlohmann::json> status(uint64_t* version = nullptr) const;
    /// Waits up to `timeout` for a status newer than `version`; false on timeout or stop.
    bool waitStatus(uint64_t version, std::chrono::milliseconds timeout) const;

    /// The loop: a tile's thumbnail as it came (answering its `request`).
    void putThumbnail(int tile, ThumbnailMessage thumbnail);
    /// Waits up to `timeout` for tile's thumbnail of request `request` or a later one.
    bool waitThumbnail(int tile, uint64_t request, std::chrono::milliseconds timeout,
                       ThumbnailMessage& thumbnail) const;

    /// Wakes every waiter: the server is stopping.
    void stop();
    bool stopped() const;

  private:
    struct Pending {
        Request request;
        bool taken = false, answered = false;
        Reply reply;
    };
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    std::map<uint64_t, Pending> pending_;
    uint64_t nextId_ = 1, version_ = 0;
    std::shared_ptr<const nlohmann::json> status_;
    std::map<int, ThumbnailMessage> thumbnails_;
    bool stopped_ = false;
};

} // namespace npr::op
