// hid-recorder files and their replay.
#include "input/hid_transport.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

namespace npr::input {

namespace {

bool hexByte(const std::string& token, uint8_t& out) {
    if (token.empty() || token.size() > 2)
        return false;
    unsigned v = 0;
    for (char c : token) {
        const int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (c >= 'a' && c <= 'f')                    ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F')                    ? c - 'A' + 10
                                                                  : -1;
        if (d < 0)
            return false;
        v = v * 16 + unsigned(d);
    }
    out = uint8_t(v);
    return true;
}

/// "<len> <hex>..." into `out`; false with the reason.
bool bytesWithLength(std::istringstream& in, std::vector<uint8_t>& out, std::string& error) {
    long long length = -1;
    if (!(in >> length) || length < 0 || length > 65536) {
        error = "expected a byte count";
        return false;
    }
    std::string token;
    size_t n = 0;
    while (in >> token) {
        uint8_t b = 0;
        if (!hexByte(token, b)) {
            error = "\"" + token + "\" is not a hex byte";
            return false;
        }
        out.push_back(b);
        ++n;
    }
    if (n != size_t(length)) {
        error = "says " + std::to_string(length) + " bytes but holds " + std::to_string(n);
        return false;
    }
    return true;
}

class ReplayTransport final : public HidTransport {
  public:
    ReplayTransport(HidRecording r, ReplayPace pace, bool loop)
        : r_(std::move(r)), pace_(pace), loop_(loop) {}
    const std::vector<uint8_t>& descriptor() const override { return r_.descriptor; }
    std::string name() const override { return r_.file; }

    int read(std::span<uint8_t> buffer, int timeoutMs, double& seconds) override {
        if (next_ >= r_.events.size()) {
            if (!loop_ || r_.events.empty())
                return -1;
            next_ = 0;
            offset_ += r_.events.back().seconds +
                       0.1; // a pause between rounds: every contact is released by then
        }
        const HidRecording::Event& e = r_.events[next_];
        const double at = e.seconds + offset_;
        if (pace_ == ReplayPace::Recorded) {
            const auto now = std::chrono::steady_clock::now();
            if (!started_)
                start_ = now, started_ = true;
            const auto due =
                start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(at));
            if (due > now) {
                if (due - now > std::chrono::milliseconds(timeoutMs)) {
                    std::this_thread::sleep_for(std::chrono::milliseconds(timeoutMs));
                    seconds =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
                            .count();
                    return 0;
                }
                std::this_thread::sleep_until(due);
            }
        }
        const size_t n = std::min<size_t>(buffer.size(), e.size);
        std::memcpy(buffer.data(), r_.bytes.data() + e.offset, n);
        seconds = at;
        ++next_;
        return int(n);
    }
    int getFeature(std::span<uint8_t>) override { return -1; } // a recording holds no features
    bool setFeature(std::span<const uint8_t>) override { return true; }

  private:
    HidRecording r_;
    ReplayPace pace_;
    bool loop_;
    size_t next_ = 0;
    double offset_ = 0;
    bool started_ = false;
    std::chrono::steady_clock::time_point start_;
};

} // namespace

HidRecording parseHidRecording(const std::string& text, const std::string& file) {
    HidRecording r;
    r.file = file;
    std::vector<std::string> errors;
    std::istringstream lines(text);
    std::string line;
    uint32_t number = 0;
    double last = -1;
    bool haveDescriptor = false;
    while (std::getline(lines, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty() || line[0] == '#')
            continue;
        const std::string where = "line " + std::to_string(number) + ": ";
        if (line.size() < 2 || line[1] != ':') {
            errors.push_back(where + "expected R:, N:, I:, P:, D: or E:");
            continue;
        }
        std::istringstream in(line.substr(2));
        std::string error;
        switch (line[0]) {
        case 'R': {
            if (haveDescriptor) {
                errors.push_back(
                    where +
                    "a second descriptor (recordings of several devices are not supported)");
                break;
            }
            if (!bytesWithLength(in, r.descriptor, error))
                errors.push_back(where + "descriptor " + error);
            haveDescriptor = true;
            break;
        }
        case 'N':
            r.name = line.size() > 3 ? line.substr(3) : "";
            break;
        case 'P':
            break; // the physical path of the recorded device
        case 'D':
            if (std::string d; !(in >> d) || d != "0")
                errors.push_back(where + "only device 0 of a recording is supported");
            break;
        case 'I': {
            unsigned bus = 0, vendor = 0, product = 0;
            if (!(in >> std::hex >> bus >> vendor >> product) || vendor > 0xffff ||
                product > 0xffff)
                errors.push_back(where + "expected \"I: bus vendor product\" in hex");
            r.bus = uint16_t(bus), r.vendor = uint16_t(vendor), r.product = uint16_t(product);
            break;
        }
        case 'E': {
            std::string stamp;
            in >> stamp;
            const size_t dot = stamp.find('.');
            char* end = nullptr;
            const double seconds = std::strtod(stamp.c_str(), &end);
            if (stamp.empty() || dot == std::string::npos || end != stamp.c_str() + stamp.size() ||
                !(seconds >= 0) || seconds > 1e9) {
                errors.push_back(where + "expected \"E: seconds.microseconds length bytes\"");
                break;
            }
            std::vector<uint8_t> bytes;
            if (!bytesWithLength(in, bytes, error)) {
                errors.push_back(where + "report " + error);
                break;
            }
            if (bytes.empty()) {
                errors.push_back(where + "an empty report");
                break;
            }
            if (seconds < last)
                errors.push_back(where + "goes back in time");
            last = seconds;
            r.events.push_back({seconds, uint32_t(r.bytes.size()), uint32_t(bytes.size()), number});
            r.bytes.insert(r.bytes.end(), bytes.begin(), bytes.end());
            break;
        }
        default:
            errors.push_back(where + "unknown line type '" + std::string(1, line[0]) + "'");
        }
        if (errors.size() > 50)
            break;
    }
    if (!haveDescriptor)
        errors.push_back("no R: line (the report descriptor)");
    throwIfProblems(file, errors);
    return r;
}

HidRecording readHidRecording(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(file, "cannot be read");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parseHidRecording(text, file);
}

std::unique_ptr<HidTransport> openReplay(HidRecording recording, ReplayPace pace, bool loop) {
    return std::make_unique<ReplayTransport>(std::move(recording), pace, loop);
}

} // namespace npr::input
