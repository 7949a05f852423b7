// FrameOutput: dumps, the present log and the last frame.
#include "frame_output.h"

#include "calibration/pfm.h"
#include "core/error.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>

namespace npr {

void writeDump(const std::filesystem::path& file, const Image& image) {
    if (file.extension() != ".pfm")
        return writeImage(file, image);
    calib::FloatMap m;
    m.width = image.width, m.height = image.height, m.channels = 3;
    m.values.reserve(size_t(image.width) * size_t(image.height) * 3);
    for (size_t p = 0; p < size_t(image.width) * size_t(image.height); ++p)
        for (int c = 0; c < 3; ++c)
            m.values.push_back(
                image.pixels[p * size_t(image.channels) + size_t(std::min(c, image.channels - 1))]);
    const auto bytes = calib::writePfm(m);
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

FrameOutput::FrameOutput(const NodeOptions& o) : options_(o) {
    if (!o.presentLog.empty()) {
        presentLog_.open(o.presentLog, std::ios::app);
        if (!presentLog_)
            throw InputError(o.presentLog, "cannot write the present log");
    }
    if (!o.dump.empty())
        std::filesystem::create_directories(o.dump);
}

void FrameOutput::line(uint64_t frame, uint64_t stateHash, uint64_t micros) {
    if (presentLog_.is_open())
        presentLog_ << frame << " " << std::hex << stateHash << std::dec << " " << micros << "\n"
                    << std::flush;
    loggedFrame_ = frame, loggedHash_ = stateHash;
}

void FrameOutput::unchangedUntil(uint64_t until) {
    if (!logging_)
        return;
    if (pending_ && pendingFrame_ < until) // drawn, then overtaken by a later frame
        unchangedUntil(pendingFrame_), line(pendingFrame_, pendingHash_, 0), pending_ = false;
    for (uint64_t f = loggedFrame_ + 1; f < until; ++f)
        line(f, loggedHash_, 0);
}

void FrameOutput::started(uint64_t frame, uint64_t stateHash) {
    logging_ = true, pending_ = false;
    loggedFrame_ = frame, loggedHash_ = stateHash;
}

void FrameOutput::drawn(uint64_t frame, uint64_t stateHash) {
    if (!logging_ || frame <= loggedFrame_ || (pending_ && frame == pendingFrame_))
        return; // drawn again (a calibration reload): nothing new for the log
    unchangedUntil(frame);
    pending_ = true, pendingFrame_ = frame, pendingHash_ = stateHash;
}

void FrameOutput::ended(uint64_t frame) {
    unchangedUntil(frame + 1);
}

void FrameOutput::presented(uint64_t frame, Image&& image) {
    lastFrame_ = frame;
    lastPattern_.clear();
    if (pending_ && pendingFrame_ == frame) {
        const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::steady_clock::now().time_since_epoch());
        line(frame, pendingHash_, uint64_t(now.count()));
        pending_ = false;
    }
    if (!options_.dump.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "frame-%06llu.%s", static_cast<unsigned long long>(frame),
                      options_.dumpFormat.c_str());
        writeDump(options_.dump / name, image);
    }
    if (wantsPixels())
        last_ = std::move(image);
}

void FrameOutput::shown(const std::string& pattern, Image&& image) {
    lastPattern_ = pattern;
    if (wantsPixels())
        last_ = std::move(image);
}

void FrameOutput::pattern(uint64_t sequence, const Image& image) const {
    if (options_.dump.empty())
        return;
    char name[48];
    std::snprintf(name, sizeof name, "pattern-%06llu.%s", static_cast<unsigned long long>(sequence),
                  options_.dumpFormat.c_str());
    writeDump(options_.dump / name, image);
}

bool FrameOutput::writeLast(const TileConfig& tile, uint64_t presentedCount) const {
    const std::filesystem::path& file = options_.lastFrame;
    if (file.empty())
        return true;
    if (last_.pixels.empty()) {
        spdlog::error("tile {}: --last-frame {}: no frame was presented, so there is none to write",
                      tile.id, file.string());
        return false;
    }
    try {
        if (file.has_parent_path())
            std::filesystem::create_directories(file.parent_path());
        writeImage(file, last_);
    } catch (const std::exception& e) {
        spdlog::error("tile {}: --last-frame: {}", tile.id, e.what());
        return false;
    }
    std::ofstream meta(std::filesystem::path(file).replace_extension(".json"), std::ios::trunc);
    meta << nlohmann::json{{"tile", tile.id},
                           {"frame", lastFrame_},
                           {"rect", {tile.x, tile.y, tile.width, tile.height}},
                           {"presented", presentedCount},
                           {"pattern",
                            lastPattern_.empty() ? nlohmann::json() : nlohmann::json(lastPattern_)}}
                .dump(2)
         << "\n";
    spdlog::info("tile {}: wrote frame {} to {}", tile.id, lastFrame_, file.string());
    return true;
}

} // namespace npr
