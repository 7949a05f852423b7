// Fuzz target: the wall config and the CURVE key files, read from a file holding the input.
// Anything malformed must be an InputError naming the problem, never a crash.
#include "core/error.h"
#include "scratch.h"
#include "transport/transport.h"
#include "wall/wall_config.h"

#include <fstream>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const npr::fuzz::ScratchPath scratch{
        std::filesystem::temp_directory_path() /
        ("npr-fuzz-wall-" + std::to_string(::getpid()) + ".json")};
    const std::filesystem::path& file = scratch.path;
    std::ofstream(file, std::ios::trunc | std::ios::binary)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        const npr::WallConfig c = npr::loadWallConfig(file);
        for (const auto& t : c.tiles)
            if (t.width <= 0 || t.height <= 0 || t.x + t.width > c.canvasWidth ||
                t.y + t.height > c.canvasHeight)
                std::abort();
    } catch (const npr::InputError&) {
    }
    try {
        (void)npr::loadMasterKeys(file);
    } catch (const npr::InputError&) {
    }
    try {
        (void)npr::loadNodeKeys(file);
    } catch (const npr::InputError&) {
    }
    return 0;
}
