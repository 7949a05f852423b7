// Frame assembly and contact tracking.
#include "input/hid_frames.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace npr::input {

// ---- the frame assembler ----------------------------------------------------------------

namespace {
// More contacts than any digitizer reports in a frame (Contact Count Maximum is 8 bits in
// practice): a device that claims more, or never ends a frame, cannot grow one without bound.
constexpr size_t kMaxFrameContacts = 256;
} // namespace

bool FrameAssembler::beginsFrame(const RawReport& r) const {
    if (r.contactCount > 0) {
        // A continuation report that repeats the count instead of writing 0 (some firmware):
        // same scan time as the frame it continues.
        return !(pending_ && r.scanTime >= 0 && r.scanTime == pendingScan_);
    }
    if (r.contactCount == 0)
        return !pending_;
    // No Contact Count: a new scan time starts a frame; without one, a contact id seen twice.
    if (!pending_)
        return true;
    if (r.scanTime >= 0)
        return r.scanTime != pendingScan_;
    for (const RawContact& s : r.slots)
        for (const RawContact& c : frame_.contacts)
            if (c.id == s.id)
                return true;
    return false;
}

void FrameAssembler::start(const RawReport& r, double seconds) {
    pending_ = true;
    frame_.contacts.clear();
    frame_.seconds = seconds;
    frame_.deviceSeconds = -1;
    pendingScan_ = r.scanTime;
    remaining_ = std::min<int64_t>(r.contactCount, int64_t(kMaxFrameContacts));
    if (r.scanTime >= 0 && layout_.scanTimeModulo) {
        if (lastScan_ >= 0) {
            const uint64_t m = layout_.scanTimeModulo;
            deviceTicks_ +=
                (uint64_t(r.scanTime) % m + m - uint64_t(lastScan_) % m) % m; // wraps around
        }
        lastScan_ = r.scanTime;
        frame_.deviceSeconds = double(deviceTicks_) / layout_.scanTimePerSecond;
    }
}

void FrameAssembler::take(const RawReport& r) {
    if (r.contactCount >= 0) {
        // Hybrid and parallel: the first `remaining` slots across the frame's reports are valid.
        for (const RawContact& s : r.slots) {
            if (remaining_ <= 0)
                break;
            frame_.contacts.push_back(s);
            --remaining_;
        }
        return;
    }
    // Without a count, an all-zero slot is unused (a lifted contact still has its id or position).
    for (const RawContact& s : r.slots)
        if ((s.tip || s.inRange || s.id != 0 || s.x != 0 || s.y != 0) &&
            frame_.contacts.size() < kMaxFrameContacts)
            frame_.contacts.push_back(s);
}

bool FrameAssembler::complete(const RawReport& r) const {
    if (r.contactCount >= 0)
        return remaining_ <= 0;
    // Parallel reporting without a count: each report is a frame; serial (one slot a report):
    // the frame ends when the next one begins, or at a flush.
    return layout_.slotsPerReport() > 1 || frame_.contacts.size() >= kMaxFrameContacts;
}

const AssembledFrame& FrameAssembler::finish() {
    pending_ = false;
    remaining_ = 0;
    return frame_;
}

// ---- the 1-euro filter -------------------------------------------------------------------

double OneEuroFilter::filter(double value, double t) {
    if (last < 0 || t <= last) {
        const bool first = last < 0;
        last = t;
        if (first)
            x = value, dx = 0;
        return x;
    }
    const double dt = t - last;
    last = t;
    const auto alpha = [dt](double cutoff) {
        const double tau = 1.0 / (2 * std::numbers::pi * cutoff);
        return 1.0 / (1.0 + tau / dt);
    };
    const double rawDx = (value - x) / dt;
    dx += alpha(dCutoff) * (rawDx - dx);
    x += alpha(minCutoff + beta * std::abs(dx)) * (value - x);
    return x;
}

// ---- the contact tracker ----------------------------------------------------------------

ContactTracker::ContactTracker(const TouchLayout& layout, TrackerOptions options)
    : layout_(layout), options_(options),
      notSeenMeansUp_(options.notSeenMeansUp < 0
                          ? !layout.reports.empty() && layout.reports.front().contactCount >= 0
                          : options.notSeenMeansUp > 0),
      pressureMax_(layout.pressureMax) {}

TouchContact ContactTracker::contact(const RawContact& c, Active& a, ContactState state, double t) {
    TouchContact out;
    out.id = a.id, out.deviceId = a.deviceId, out.state = state, out.confidence = c.confidence;
    if (c.positionNull) { // no position this time: where it was
        out.x = a.last.x, out.y = a.last.y, out.nx = a.last.nx, out.ny = a.last.ny;
    } else {
        out.x = double(c.x), out.y = double(c.y);
        double nx = (double(c.x) - double(layout_.xMin)) / double(layout_.xMax - layout_.xMin);
        double ny = (double(c.y) - double(layout_.yMin)) / double(layout_.yMax - layout_.yMin);
        if (options_.filter && state != ContactState::Up)
            nx = a.fx.filter(nx, t), ny = a.fy.filter(ny, t);
        out.nx = float(std::clamp(nx, 0.0, 1.0)), out.ny = float(std::clamp(ny, 0.0, 1.0));
    }
    out.pressure = pressureMax_ > 0 && c.pressure >= 0
                       ? float(std::clamp(double(c.pressure) / double(pressureMax_), 0.0, 1.0))
                       : -1.0f;
    a.last = out;
    return out;
}

void ContactTracker::update(const AssembledFrame& frame, TouchFrame& out) {
    out.contacts.clear();
    const double t = frame.deviceSeconds >= 0 ? frame.deviceSeconds : frame.seconds;
    out.t = frame.seconds;
    for (Active& a : active_)
        a.seen = false;
    for (const RawContact& c : frame.contacts) {
        const bool touching = c.hasTip ? c.tip : (c.hasInRange ? c.inRange : true);
        const bool palm = options_.dropPalms && !c.confidence;
        auto it = std::find_if(active_.begin(), active_.end(),
                               [&](const Active& a) { return a.deviceId == c.id; });
        if (it != active_.end() && it->seen)
            continue; // the same id twice in one frame: the first counts
        if (touching && !palm) {
            if (it == active_.end()) {
                if (c.positionNull)
                    continue; // a touch with no place yet
                Active a{c.id,
                         next_++,
                         frame.seconds,
                         true,
                         {options_.minCutoff, options_.beta},
                         {options_.minCutoff, options_.beta},
                         {}};
                active_.push_back(a);
                out.contacts.push_back(contact(c, active_.back(), ContactState::Down, t));
            } else {
                it->seen = true, it->lastSeen = frame.seconds;
                out.contacts.push_back(contact(c, *it, ContactState::Move, t));
            }
        } else if (it != active_.end()) {
            out.contacts.push_back(contact(c, *it, ContactState::Up, t));
            active_.erase(it);
        }
    }
    if (notSeenMeansUp_)
        lift([](const Active& a) { return !a.seen; }, out);
}

template <class F> void ContactTracker::lift(F&& which, TouchFrame& out) {
    for (auto it = active_.begin(); it != active_.end();) {
        if (!which(*it)) {
            ++it;
            continue;
        }
        TouchContact up = it->last; // where it was last seen: the device never said
        up.state = ContactState::Up;
        out.contacts.push_back(up);
        it = active_.erase(it);
    }
}

bool ContactTracker::expire(double seconds, TouchFrame& out) {
    out.contacts.clear();
    out.t = seconds;
    lift([&](const Active& a) { return seconds - a.lastSeen > options_.releaseTimeout; }, out);
    return !out.contacts.empty();
}

} // namespace npr::input
