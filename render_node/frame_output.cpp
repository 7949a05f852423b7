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

void FrameOutput::presented(uint64_t frame, uint64_t stateHash, Image&& image) {
    lastFrame_ = frame;
    if (presentLog_.is_open()) {
        const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::steady_clock::now().time_since_epoch());
        presentLog_ << frame << " " << std::hex << stateHash << std::dec << " " << now.count()
                    << "\n"
                    << std::flush;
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

void FrameOutput::pattern(uint64_t sequence, const Image& image) const {
    if (options_.dump.empty())
        return;
    char name[48];
    std::snprintf(name, sizeof name, "pattern-%06llu.%s", static_cast<unsigned long long>(sequence),
                  options_.dumpFormat.c_str());
    writeDump(options_.dump / name, image);
}

void FrameOutput::writeLast(const TileConfig& tile, uint64_t presentedCount) const {
    const std::filesystem::path& file = options_.lastFrame;
    if (file.empty() || last_.pixels.empty())
        return;
    if (file.has_parent_path())
        std::filesystem::create_directories(file.parent_path());
    writeImage(file, last_);
    std::ofstream meta(std::filesystem::path(file).replace_extension(".json"), std::ios::trunc);
    meta << nlohmann::json{{"tile", tile.id},
                           {"frame", lastFrame_},
                           {"rect", {tile.x, tile.y, tile.width, tile.height}},
                           {"presented", presentedCount}}
                .dump(2)
         << "\n";
    spdlog::info("tile {}: wrote frame {} to {}", tile.id, lastFrame_, file.string());
}

} // namespace npr
