// TUIO over UDP: 1.1 (/tuio/2Dcur, /tuio/2Dobj, /tuio/2Dblb: source, alive, set, fseq) and
// 2.0 (/tuio2/frm, ptr, tok, bnd, alv). OSC packets are parsed by liblo; the decoder turns the
// messages of one bundle into a touch frame, with the reference client's rule for late
// frames: a frame sequence number below the last one (by at most 100) is dropped.
#pragma once

#include "input/touch_frame.h"

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace npr::input {

/// One OSC argument: numbers (i, f, d, h, t) as `number`, strings and symbols as `text`.
struct OscValue {
    double number = 0;
    std::string_view text;
};

struct OscMessage {
    std::string_view address;
    std::string_view types; ///< without the leading ','
    std::span<const OscValue> args;
};

struct TuioStats {
    uint64_t bundles = 0, frames = 0, lateFrames = 0, malformed = 0;
};

class TuioDecoder {
  public:
    using OnFrame = std::function<void(const TouchFrame&)>;

    void bundleStart(uint64_t readMicros);
    void message(const OscMessage& m);
    /// The end of a bundle: a frame it completed (fseq or alv) is handed on when it has contacts.
    void bundleEnd(const OnFrame& onFrame);
    const TuioStats& stats() const { return stats_; }

  private:
    struct Session {
        uint32_t id = 0;
        TouchContact contact;
    };
    /// What one profile of one source has alive.
    struct Profile {
        int64_t frame = 0;
        std::map<int64_t, Session> alive;
    };
    struct Pending {
        std::string key; ///< source and profile
        bool haveAlive = false, complete = false, late = false;
        std::vector<int64_t> alive;
        std::vector<std::pair<int64_t, TouchContact>> set;
    };
    void malformed(const OscMessage& m, const char* why);
    Pending& pending(const std::string& key);
    void commit(Pending& p);
    bool acceptFrame(Profile& profile, int64_t frame);

    std::map<std::string, Profile> profiles_;
    std::vector<Pending> pending_;
    std::string source_; ///< TUIO 1.1 "source" of this bundle, or the 2.0 frm's source
    TouchFrame frame_;
    uint64_t readMicros_ = 0, firstMicros_ = 0;
    uint32_t next_ = 1;
    TuioStats stats_;
};

/// A UDP port with liblo behind it.
class TuioReceiver {
  public:
    explicit TuioReceiver(int port); ///< throws InputError when the port cannot be bound
    ~TuioReceiver();
    TuioReceiver(const TuioReceiver&) = delete;
    TuioReceiver& operator=(const TuioReceiver&) = delete;

    /// Receives for up to `timeoutMs` and hands on the frames completed.
    void poll(int timeoutMs, const TuioDecoder::OnFrame& onFrame);
    /// Decodes one packet as if it had arrived (tests, the fuzz target).
    void dispatch(std::span<const uint8_t> packet, const TuioDecoder::OnFrame& onFrame);
    int port() const;
    const TuioStats& stats() const;

  private:
    struct Impl;
    Impl* impl_;
};

} // namespace npr::input
