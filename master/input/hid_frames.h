// From reports to touch frames: the frame assembler (parallel, hybrid and serial reporting;
// Contact Count in the first report of a frame; Scan Time with wrap-around) and the contact
// tracker (stable ids, releases the device never sent, palms, an optional 1-euro filter).
#pragma once

#include "input/hid_touch.h"
#include "input/touch_frame.h"

#include <cstdint>
#include <vector>

namespace npr::input {

/// The contacts of one device frame: only the slots the frame says are valid.
struct AssembledFrame {
    double seconds = 0;        ///< when its first report was read
    double deviceSeconds = -1; ///< from the unwrapped Scan Time; -1: none
    std::vector<RawContact> contacts;
};

class FrameAssembler {
  public:
    explicit FrameAssembler(const TouchLayout& layout) : layout_(layout) {}

    /// Adds a decoded report read at `seconds`; calls `onFrame(const AssembledFrame&)` for
    /// every frame it completes (a report that starts a new frame while one is incomplete
    /// completes the old one first).
    template <class F> void add(const RawReport& r, double seconds, F&& onFrame) {
        if (beginsFrame(r) && pending_)
            onFrame(finish());
        if (!pending_)
            start(r, seconds);
        take(r);
        if (complete(r))
            onFrame(finish());
    }
    /// Completes an unfinished frame (the source fell silent).
    template <class F> void flush(F&& onFrame) {
        if (pending_)
            onFrame(finish());
    }

  private:
    bool beginsFrame(const RawReport& r) const;
    void start(const RawReport& r, double seconds);
    void take(const RawReport& r);
    bool complete(const RawReport& r) const;
    const AssembledFrame& finish();

    const TouchLayout& layout_;
    AssembledFrame frame_;
    bool pending_ = false;
    int64_t remaining_ = 0, pendingScan_ = -1;
    int64_t lastScan_ = -1;
    uint64_t deviceTicks_ = 0;
};

/// Low-pass filtering that follows fast motion (Casiez, Roussel, Vogel, CHI 2012).
/// Positions are 0..1 across the sensor, so `beta` is per sensor width a second (the paper's
/// 0.007 is per pixel a second: about 10 on a 1400-pixel-wide table).
struct OneEuroFilter {
    double minCutoff = 1.0, beta = 10, dCutoff = 1.0;
    double x = 0, dx = 0, last = -1;
    double filter(double value, double t);
};

struct TrackerOptions {
    double releaseTimeout = 0.5; ///< seconds without a report after which a contact is lifted
    /// -1: when the device reports a Contact Count (every frame lists every contact).
    int notSeenMeansUp = -1;
    bool dropPalms = true; ///< Confidence 0: never down, or lifted
    bool filter = false;   ///< the 1-euro filter on positions
    double minCutoff = 1.0, beta = 10;
};

class ContactTracker {
  public:
    ContactTracker(const TouchLayout& layout, TrackerOptions options);

    /// One device frame in, the frame of down/move/up contacts out (`out` is reused).
    void update(const AssembledFrame& frame, TouchFrame& out);
    /// Releases contacts not reported for longer than the timeout; true when any were.
    bool expire(double seconds, TouchFrame& out);
    size_t active() const { return active_.size(); }

  private:
    struct Active {
        uint32_t deviceId, id;
        double lastSeen;
        bool seen;
        OneEuroFilter fx, fy;
        TouchContact last;
    };
    TouchContact contact(const RawContact& c, Active& a, ContactState state, double t);
    /// Releases the active contacts `which(a)` picks (the device never released them).
    template <class F> void lift(F&& which, TouchFrame& out);

    TouchLayout layout_;
    TrackerOptions options_;
    bool notSeenMeansUp_;
    int64_t pressureMax_ = 0;
    uint32_t next_ = 1;
    std::vector<Active> active_;
};

} // namespace npr::input
