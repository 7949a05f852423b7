// The watched texture folder.
#include "canvas/texture_folder.h"

#include "core/error.h"
#include "image/image_io.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <vector>

namespace npr {

namespace fs = std::filesystem;

TextureFolder::TextureFolder(fs::path dir, std::chrono::milliseconds period)
    : dir_(std::move(dir)), period_(period) {
    std::error_code ec;
    fs::create_directories(dir_ / "images", ec);
    if (ec)
        spdlog::error("textureDir {}: cannot be made ({}): no textures from it until it exists",
                      dir_.string(), ec.message());
}

std::unique_ptr<TextureFolder> watchTextureDir(const fs::path& dir, TextureLibrary& library) {
    if (dir.empty())
        return nullptr;
    auto folder = std::make_unique<TextureFolder>(dir);
    folder->loadAll(library);
    return folder;
}

int TextureFolder::loadAll(TextureLibrary& library) {
    next_ = Clock::now() + period_;
    const int added = look(library, false);
    spdlog::info("textureDir {}: {} texture(s); watched every {} ms", dir_.string(), added,
                 period_.count());
    return added;
}

int TextureFolder::poll(TextureLibrary& library, Clock::time_point now) {
    if (now < next_)
        return 0;
    next_ = now + period_;
    return look(library, true);
}

int TextureFolder::look(TextureLibrary& library, bool settle) {
    return lookIn(dir_, TextureKind::Stroke, library, settle) +
           lookIn(dir_ / "images", TextureKind::Image, library, settle);
}

int TextureFolder::lookIn(const fs::path& dir, TextureKind kind, TextureLibrary& library,
                          bool settle) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file(ec) && e.path().filename().string().front() != '.' &&
            isPictureFile(e.path()))
            files.push_back(e.path());
    std::sort(files.begin(), files.end()); // the same order on every look and every machine
    int added = 0;
    for (const fs::path& file : files) {
        Seen now;
        now.size = fs::file_size(file, ec);
        now.time = fs::last_write_time(file, ec);
        if (ec)
            continue; // gone between the listing and now
        Seen& seen = seen_[file];
        const bool same = seen.size == now.size && seen.time == now.time;
        if (same && seen.done)
            continue;
        seen = now;
        if (settle && !same)
            continue; // changed since the last look: read once it has settled
        seen.done = true;
        try {
            const int before = int(library.list(kind).size());
            const int index = library.add(readTexture(file, kind, file.stem().string()));
            if (index >= before) {
                ++added;
                spdlog::info("textureDir: {} joined as {} texture \"{}\"", file.string(),
                             toString(kind), library.list(kind)[size_t(index)].name);
            }
        } catch (const InputError& e) {
            spdlog::error("textureDir: {} (left out; the other textures are there)", e.what());
        }
    }
    return added;
}

} // namespace npr
