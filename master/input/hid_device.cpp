// Real digitizers through hidapi's hidraw backend.
#include "input/hid_transport.h"

#include "core/error.h"

#include <hidapi/hidapi.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cwchar>
#include <fstream>
#include <iterator>
#include <mutex>

namespace npr::input {

namespace {

std::string narrow(const wchar_t* w) {
    if (!w)
        return {};
    std::string out;
    for (; *w; ++w)
        out += *w < 128 ? char(*w) : '?';
    return out;
}

void initOnce() {
    static std::once_flag once;
    std::call_once(once, [] {
        if (hid_init() != 0)
            throw std::runtime_error("hidapi: hid_init failed");
    });
}

class DeviceTransport final : public HidTransport {
  public:
    DeviceTransport(hid_device* device, std::string path)
        : device_(device), path_(std::move(path)) {
#if HID_API_VERSION >= HID_API_MAKE_VERSION(0, 14, 0)
        std::vector<uint8_t> d(HID_API_MAX_REPORT_DESCRIPTOR_SIZE);
        const int n = hid_get_report_descriptor(device_, d.data(), d.size());
        if (n > 0)
            descriptor_.assign(d.begin(), d.begin() + n);
#endif
        if (descriptor_.empty())
            descriptor_ = readSysfsDescriptor(path_);
        start_ = std::chrono::steady_clock::now();
    }
    ~DeviceTransport() override {
        hid_close(device_);
    }
    const std::vector<uint8_t>& descriptor() const override {
        return descriptor_;
    }
    std::string name() const override {
        return path_;
    }

    int read(std::span<uint8_t> buffer, int timeoutMs, double& seconds) override {
        const int n = hid_read_timeout(device_, buffer.data(), buffer.size(), timeoutMs);
        if (n < 0)
            throw InputError(path_,
                             "reading failed: " + narrow(hid_error(device_)) + " (unplugged?)");
        seconds = // also on a timeout: the tracker releases contacts by this clock
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        return n;
    }
    int getFeature(std::span<uint8_t> buffer) override {
        return hid_get_feature_report(device_, buffer.data(), buffer.size());
    }
    bool setFeature(std::span<const uint8_t> report) override {
        return hid_send_feature_report(device_, report.data(), report.size()) == int(report.size());
    }

  private:
    hid_device* device_;
    std::string path_;
    std::vector<uint8_t> descriptor_;
    std::chrono::steady_clock::time_point start_;
};

} // namespace

std::vector<HidDeviceInfo> listTouchDevices() {
    initOnce();
    std::vector<HidDeviceInfo> out;
    hid_device_info* all = hid_enumerate(0, 0);
    for (const hid_device_info* d = all; d; d = d->next) {
        if (d->usage_page != 0x0d || (d->usage != 0x04 && d->usage != 0x05))
            continue;
        out.push_back({d->path ? d->path : "", d->vendor_id, d->product_id, d->usage_page, d->usage,
                       d->interface_number, narrow(d->manufacturer_string),
                       narrow(d->product_string), narrow(d->serial_number)});
    }
    hid_free_enumeration(all);
    return out;
}

std::unique_ptr<HidTransport> openDevice(const std::string& spec) {
    initOnce();
    std::string path = spec;
    if (spec.rfind("/dev/", 0) != 0) {
        unsigned vendor = 0, product = 0;
        char extra = 0;
        if (std::sscanf(spec.c_str(), "%x:%x%c", &vendor, &product, &extra) != 2 ||
            vendor > 0xffff || product > 0xffff)
            throw InputError(spec,
                             "expected VID:PID in hex (e.g. 0eef:790a) or a /dev/hidrawN path");
        path.clear();
        for (const HidDeviceInfo& d : listTouchDevices())
            if (d.vendor == vendor && d.product == product) {
                path = d.path;
                break;
            }
        if (path.empty()) {
            std::string seen;
            for (const HidDeviceInfo& d : listTouchDevices()) {
                char b[16];
                std::snprintf(b, sizeof b, "%04x:%04x", d.vendor, d.product);
                seen += std::string(seen.empty() ? "" : ", ") + b + " " + d.path;
            }
            throw InputError(
                spec, "no touch screen or touch pad with this id is connected (hidapi sees " +
                          (seen.empty() ? std::string("none; check the udev rule in docs/INPUT.md")
                                        : seen) +
                          ")");
        }
    }
    hid_device* device = hid_open_path(path.c_str());
    if (!device)
        throw InputError(path, "cannot be opened (" + narrow(hid_error(nullptr)) +
                                   "): is it a hidraw node, and may this user read it? "
                                   "docs/INPUT.md has the udev rule");
    return std::make_unique<DeviceTransport>(device, path);
}

std::vector<uint8_t> readSysfsDescriptor(const std::string& hidrawPath,
                                         const std::string& sysRoot) {
    const std::string node = hidrawPath.substr(hidrawPath.find_last_of('/') + 1);
    const std::string file = sysRoot + "/class/hidraw/" + node + "/device/report_descriptor";
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(file, "cannot be read: no report descriptor for " + hidrawPath);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
    if (bytes.empty())
        throw InputError(file, "is empty");
    return bytes;
}

} // namespace npr::input
