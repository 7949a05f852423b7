// The TUIO decoder and its liblo receiver.
#include "input/tuio.h"

#include "core/error.h"

#include <lo/lo.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

namespace npr::input {

namespace {

bool isNumber(char t) {
    return t == 'i' || t == 'h' || t == 'f' || t == 'd' || t == 't';
}
bool isText(char t) {
    return t == 's' || t == 'S';
}

/// True when the first `n` arguments are numbers.
bool numbers(const OscMessage& m, size_t first, size_t n) {
    if (m.types.size() < first + n)
        return false;
    for (size_t i = first; i < first + n; ++i)
        if (!isNumber(m.types[i]))
            return false;
    return true;
}

float unit(double v) {
    return float(std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0);
}

} // namespace

void TuioDecoder::bundleStart(uint64_t readMicros) {
    ++stats_.bundles;
    readMicros_ = readMicros;
    source_.clear();
    pending_.clear();
    frame_.contacts.clear();
}

void TuioDecoder::malformed(const OscMessage& m, const char* why) {
    if (stats_.malformed++ < 20)
        spdlog::warn("TUIO: dropped {} ,{}: {}", std::string(m.address), std::string(m.types), why);
}

TuioDecoder::Pending& TuioDecoder::pending(const std::string& key) {
    for (Pending& p : pending_)
        if (p.key == key)
            return p;
    pending_.push_back({});
    pending_.back().key = key;
    return pending_.back();
}

bool TuioDecoder::acceptFrame(Profile& profile, int64_t frame) {
    // The reference client (TuioClient.cpp): a frame id above zero older than the last by at
    // most 100 is late and dropped; a jump back by more is a restarted tracker; 0 and -1 are
    // always taken (senders that do not count).
    if (frame <= 0)
        return true;
    if (frame >= profile.frame || profile.frame - frame > 100) {
        profile.frame = frame;
        return true;
    }
    ++stats_.lateFrames;
    return false;
}

void TuioDecoder::message(const OscMessage& m) {
    const std::string_view a = m.address;
    const bool v1 = a.rfind("/tuio/", 0) == 0, v2 = a.rfind("/tuio2/", 0) == 0;
    if (!v1 && !v2)
        return; // not TUIO: someone else's OSC
    if (v1) {
        const std::string_view profile = a.substr(6);
        const ContactKind kind = profile == "2Dcur"   ? ContactKind::Finger
                                 : profile == "2Dobj" ? ContactKind::Object
                                 : profile == "2Dblb" ? ContactKind::Blob
                                                      : ContactKind(255);
        if (kind == ContactKind(255))
            return; // 2.5D and 3D profiles: not for a flat table
        if (m.types.empty() || !isText(m.types[0]))
            return malformed(m, "the first argument must be the command");
        const std::string_view command = m.args[0].text;
        const std::string key = source_ + "|" + std::string(profile);
        if (command == "source") {
            if (m.types.size() < 2 || !isText(m.types[1]))
                return malformed(m, "source needs a name");
            source_ = std::string(m.args[1].text);
            return;
        }
        if (command == "alive") {
            if (!numbers(m, 1, m.types.size() - 1))
                return malformed(m, "alive takes session ids");
            Pending& p = pending(key);
            p.haveAlive = true;
            p.alive.clear();
            for (size_t i = 1; i < m.args.size(); ++i)
                p.alive.push_back(int64_t(m.args[i].number));
            return;
        }
        if (command == "set") {
            // 2Dcur: s x y X Y m; 2Dobj: s i x y a X Y A m r; 2Dblb: s x y a w h f X Y A m r.
            const size_t at = kind == ContactKind::Object ? 3 : 2;
            if (!numbers(m, 1, at + 1))
                return malformed(m, "set needs a session id and a position");
            TouchContact c;
            c.kind = kind;
            c.x = unit(m.args[at].number), c.y = unit(m.args[at + 1].number);
            c.nx = float(c.x), c.ny = float(c.y);
            pending(key).set.emplace_back(int64_t(m.args[1].number), c);
            return;
        }
        if (command == "fseq") {
            if (!numbers(m, 1, 1))
                return malformed(m, "fseq needs a frame id");
            Pending& p = pending(key);
            p.late = !acceptFrame(profiles_[key], int64_t(m.args[1].number));
            p.complete = true;
            return;
        }
        return malformed(m, "unknown command");
    }
    const std::string_view command = a.substr(7);
    const std::string key = source_ + "|tuio2";
    if (command == "frm") {
        if (!numbers(m, 0, 1))
            return malformed(m, "frm needs a frame id");
        if (m.types.size() >= 3 && isText(m.types[2]))
            source_ = std::string(m.args[2].text);
        Pending& p = pending(source_ + "|tuio2");
        p.late = !acceptFrame(profiles_[p.key], int64_t(m.args[0].number));
        return;
    }
    if (command == "ptr" || command == "tok" || command == "bnd") {
        // ptr: s_id tu_id c_id x y a shear radius press ...; tok: s_id tu_id c_id x y a ...; bnd:
        // s_id x y a w h f ...
        const bool bounds = command == "bnd";
        const size_t at = bounds ? 1 : 3;
        if (!numbers(m, 0, at + 2))
            return malformed(m, "needs a session id and a position");
        TouchContact c;
        c.kind = command == "ptr"   ? ContactKind::Finger
                 : command == "tok" ? ContactKind::Object
                                    : ContactKind::Blob;
        c.x = unit(m.args[at].number), c.y = unit(m.args[at + 1].number);
        c.nx = float(c.x), c.ny = float(c.y);
        if (command == "ptr" && numbers(m, 8, 1) && m.args[8].number >= 0)
            c.pressure = unit(m.args[8].number);
        pending(key).set.emplace_back(int64_t(m.args[0].number), c);
        return;
    }
    if (command == "alv") {
        if (!numbers(m, 0, m.types.size()))
            return malformed(m, "alv takes session ids");
        Pending& p = pending(key);
        p.haveAlive = true, p.complete = true;
        p.alive.clear();
        for (const OscValue& v : m.args)
            p.alive.push_back(int64_t(v.number));
        return;
    }
    // Other TUIO 2.0 components (sym, chg, ocg, ...) carry nothing a canvas paints with.
}

void TuioDecoder::commit(Pending& p) {
    if (p.late || (!p.haveAlive && p.set.empty()))
        return;
    Profile& profile = profiles_[p.key];
    ++stats_.frames;
    const auto alive = [&](int64_t s) {
        return !p.haveAlive || std::find(p.alive.begin(), p.alive.end(), s) != p.alive.end();
    };
    // Ended sessions first, so that a frame reads "up" before a new "down" on the same spot.
    if (p.haveAlive) {
        for (auto it = profile.alive.begin(); it != profile.alive.end();) {
            if (alive(it->first)) {
                ++it;
                continue;
            }
            TouchContact up = it->second.contact;
            up.state = ContactState::Up;
            frame_.contacts.push_back(up);
            it = profile.alive.erase(it);
        }
    }
    for (auto& [s, c] : p.set) {
        if (!alive(s))
            continue; // set for a session the same bundle says has ended
        auto [it, fresh] = profile.alive.try_emplace(s);
        if (fresh)
            it->second.id = next_++;
        TouchContact& out = it->second.contact;
        out = c;
        out.id = it->second.id;
        out.deviceId = uint32_t(s);
        out.state = fresh ? ContactState::Down : ContactState::Move;
        frame_.contacts.push_back(out);
    }
}

void TuioDecoder::bundleEnd(const OnFrame& onFrame) {
    for (Pending& p : pending_)
        if (p.complete || p.haveAlive)
            commit(p);
    pending_.clear();
    if (frame_.contacts.empty())
        return;
    frame_.readMicros = readMicros_;
    if (!firstMicros_)
        firstMicros_ = readMicros_;
    frame_.t = double(readMicros_ - firstMicros_) / 1e6; // seconds since the first bundle
    onFrame(frame_);
    frame_.contacts.clear();
}

// ---- the receiver -----------------------------------------------------------------------

namespace {
std::atomic<uint64_t> gLiblo{0};
void loError(int number, const char* message, const char* where) {
    if (gLiblo++ < 20)
        spdlog::warn("TUIO: liblo error {}: {}{}{}", number, message ? message : "",
                     where ? " in " : "", where ? where : "");
}
} // namespace

struct TuioReceiver::Impl {
    lo_server server = nullptr;
    TuioDecoder decoder;
    const TuioDecoder::OnFrame* onFrame = nullptr;
    std::vector<OscValue> args;
    int depth = 0;
    bool handled = false;

    static int onStart(lo_timetag, void* user) {
        auto* self = static_cast<Impl*>(user);
        if (self->depth++ == 0)
            self->decoder.bundleStart(monotonicMicros());
        return 0;
    }
    static int onEnd(void* user) {
        auto* self = static_cast<Impl*>(user);
        if (--self->depth == 0 && self->onFrame)
            self->decoder.bundleEnd(*self->onFrame);
        return 0;
    }
    static int onMessage(const char* path, const char* types, lo_arg** argv, int argc, lo_message,
                         void* user) {
        auto* self = static_cast<Impl*>(user);
        const bool alone = self->depth == 0; // a message outside any bundle is a frame of its own
        if (alone)
            self->decoder.bundleStart(monotonicMicros());
        self->args.assign(size_t(std::max(argc, 0)), OscValue{});
        const std::string_view typeTags = types ? types : "";
        // liblo's arguments point into the packet, 4-byte aligned at best: copied out, not
        // read through its 8-byte union.
        const auto read = [&](int i, auto& out) {
            std::memcpy(&out, static_cast<const void*>(argv[i]), sizeof out);
        };
        for (int i = 0; i < argc && size_t(i) < typeTags.size(); ++i) {
            OscValue& v = self->args[size_t(i)];
            switch (typeTags[size_t(i)]) {
            case 'i': {
                int32_t x;
                read(i, x);
                v.number = x;
                break;
            }
            case 'h': {
                int64_t x;
                read(i, x);
                v.number = double(x);
                break;
            }
            case 'f': {
                float x;
                read(i, x);
                v.number = x;
                break;
            }
            case 'd': {
                double x;
                read(i, x);
                v.number = x;
                break;
            }
            case 't': {
                uint32_t t[2];
                read(i, t);
                v.number = double(t[0]) + double(t[1]) / 4294967296.0;
                break;
            }
            case 's':
            case 'S':
                v.text = reinterpret_cast<const char*>(argv[i]);
                break;
            default:
                break;
            }
        }
        self->decoder.message(
            {path ? path : "", typeTags.substr(0, self->args.size()), self->args});
        if (alone && self->onFrame)
            self->decoder.bundleEnd(*self->onFrame);
        return 0;
    }
};

TuioReceiver::TuioReceiver(int port) : impl_(new Impl) {
    const std::string p = std::to_string(port);
    impl_->server = lo_server_new_with_proto(port > 0 ? p.c_str() : nullptr, LO_UDP, loError);
    if (!impl_->server) {
        delete impl_;
        throw InputError("TUIO UDP port " + p,
                         "cannot be bound (another program on it? TUIO's own is 3333)");
    }
    lo_server_enable_queue(impl_->server, 0, 1); // a bundle stamped in the future is not held back
    lo_server_add_bundle_handlers(impl_->server, Impl::onStart, Impl::onEnd, impl_);
    lo_server_add_method(impl_->server, nullptr, nullptr, Impl::onMessage, impl_);
}

TuioReceiver::~TuioReceiver() {
    lo_server_free(impl_->server);
    delete impl_;
}

void TuioReceiver::poll(int timeoutMs, const TuioDecoder::OnFrame& onFrame) {
    impl_->onFrame = &onFrame;
    int wait = timeoutMs;
    while (lo_server_recv_noblock(impl_->server, wait) > 0) { // everything that is there
        wait = 0;
        if (impl_->depth != 0)
            impl_->depth = 0,
            impl_->decoder.bundleEnd(onFrame); // a malformed bundle stopped midway
    }
    impl_->onFrame = nullptr;
}

void TuioReceiver::dispatch(std::span<const uint8_t> packet, const TuioDecoder::OnFrame& onFrame) {
    impl_->onFrame = &onFrame;
    std::vector<uint8_t> copy(packet.begin(), packet.end()); // liblo may swap bytes in place
    impl_->depth = 0;
    if (!copy.empty())
        lo_server_dispatch_data(impl_->server, copy.data(), copy.size());
    if (impl_->depth != 0)
        impl_->depth = 0, impl_->decoder.bundleEnd(onFrame); // a bundle cut short
    impl_->onFrame = nullptr;
}

int TuioReceiver::port() const {
    return lo_server_get_port(impl_->server);
}
const TuioStats& TuioReceiver::stats() const {
    return impl_->decoder.stats();
}

} // namespace npr::input
