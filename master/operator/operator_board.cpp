// The operator board.
#include "operator/operator_board.h"

namespace npr::op {

const char* toString(Action action) {
    switch (action) {
    case Action::Pattern:
        return "pattern";
    case Action::Restart:
        return "restart";
    case Action::ReloadCalibration:
        return "calibration reload";
    case Action::Checkpoint:
        return "checkpoint";
    case Action::Save:
        return "save";
    case Action::Clear:
        return "clear";
    case Action::Pause:
        return "pause";
    case Action::Resume:
        return "resume";
    case Action::Thumbnail:
        return "thumbnail";
    }
    return "unknown";
}

Reply OperatorBoard::call(Request request, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopped_)
        return Reply::error(503, "the master is stopping");
    const uint64_t id = nextId_++;
    request.id = id;
    pending_[id].request = std::move(request);
    const auto until = std::chrono::steady_clock::now() + timeout;
    // Taken requests run to their answer (the loop is between frames); waiting ones time out.
    changed_.wait_until(lock, until, [&] { return pending_[id].answered || stopped_; });
    Pending& p = pending_[id];
    if (!p.answered && p.taken && !stopped_)
        changed_.wait(lock, [&] { return pending_[id].answered || stopped_; });
    Pending done = std::move(pending_[id]);
    pending_.erase(id);
    if (done.answered)
        return done.reply;
    return Reply::error(503, done.taken ? "the master stopped before it answered"
                                        : "the master's frame loop did not take the request "
                                          "in time: nothing was done");
}

std::vector<Request> OperatorBoard::take() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Request> out;
    for (auto& [id, p] : pending_)
        if (!p.taken) {
            p.taken = true;
            out.push_back(p.request);
        }
    return out;
}

void OperatorBoard::answer(uint64_t id, Reply reply) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = pending_.find(id);
        if (it == pending_.end())
            return;
        it->second.answered = true;
        it->second.reply = std::move(reply);
    }
    changed_.notify_all();
}

void OperatorBoard::publish(nlohmann::json status) {
    auto shared = std::make_shared<const nlohmann::json>(std::move(status));
    {
        std::lock_guard<std::mutex> lock(mutex_);
        status_ = std::move(shared);
        ++version_;
    }
    changed_.notify_all();
}

std::shared_ptr<const nlohmann::json> OperatorBoard::status(uint64_t* version) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (version)
        *version = version_;
    return status_;
}

bool OperatorBoard::waitStatus(uint64_t version, std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return version_ > version || stopped_; }) &&
           !stopped_;
}

void OperatorBoard::putThumbnail(int tile, ThumbnailMessage thumbnail) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        thumbnails_[tile] = std::move(thumbnail);
    }
    changed_.notify_all();
}

bool OperatorBoard::waitThumbnail(int tile, uint64_t request, std::chrono::milliseconds timeout,
                                  ThumbnailMessage& thumbnail) const {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto fresh = [&] {
        auto it = thumbnails_.find(tile);
        return it != thumbnails_.end() && it->second.request >= request;
    };
    if (!changed_.wait_for(lock, timeout, [&] { return fresh() || stopped_; }) || !fresh())
        return false;
    thumbnail = thumbnails_.at(tile);
    return true;
}

void OperatorBoard::stop() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopped_ = true;
    }
    changed_.notify_all();
}

bool OperatorBoard::stopped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stopped_;
}

} // namespace npr::op
