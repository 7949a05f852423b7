// The config's textureDir: a folder the artists' pictures are dropped into on the master's
// machine, looked at every two seconds, so a picture dropped there is in the pie menu within
// seconds (and, as every texture, on the render nodes by its hash).
#pragma once

#include "canvas/texture_library.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>

namespace npr {

/// Pictures at the folder's top level become stroke textures, those in its `images/` folder
/// image primitives, each named by its file name without the extension. A file is read once it
/// has kept its size and time between two looks (a copy still in progress is not read half
/// written); a file that changes is read again (its new bytes are a new texture: the old one
/// stays for the primitives that use it). One that cannot be read, or is too big, is named in
/// the log once (until it changes); the rest keep working.
class TextureFolder {
  public:
    using Clock = std::chrono::steady_clock;
    /// The folder is made when it does not exist (so a technician can drop files from the
    /// start); `period`: the time between looks.
    explicit TextureFolder(std::filesystem::path dir,
                           std::chrono::milliseconds period = std::chrono::milliseconds(2000));

    /// Reads every picture there now, without waiting for them to settle (the start).
    int loadAll(TextureLibrary& library);
    /// A look, when `period` has passed since the last; returns how many textures joined.
    int poll(TextureLibrary& library, Clock::time_point now = Clock::now());

    const std::filesystem::path& dir() const { return dir_; }

  private:
    struct Seen {
        uintmax_t size = 0;
        std::filesystem::file_time_type time{};
        bool done = false; ///< read (or refused) as it is now
    };
    int look(TextureLibrary& library, bool settle);
    int lookIn(const std::filesystem::path& dir, TextureKind kind, TextureLibrary& library,
               bool settle);

    std::filesystem::path dir_;
    std::chrono::milliseconds period_;
    Clock::time_point next_{};
    std::map<std::filesystem::path, Seen> seen_;
};

/// The config's textureDir watched for `library`: its pictures read now; nullptr when the
/// config names none.
std::unique_ptr<TextureFolder> watchTextureDir(const std::filesystem::path& dir,
                                               TextureLibrary& library);

} // namespace npr
