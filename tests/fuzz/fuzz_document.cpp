// Fuzz target: document.json validation and loading, over a real document folder whose
// document.json is replaced by the input. Anything but a canvas or an InputError is a bug.
#include "canvas/document.h"
#include "core/error.h"
#include "scratch.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <unistd.h>

namespace {
const std::filesystem::path& folder() {
    static const npr::fuzz::ScratchPath dir{[] {
        spdlog::set_level(spdlog::level::off);
        auto d = std::filesystem::temp_directory_path() /
                 ("npr-fuzz-document-" + std::to_string(::getpid()));
        npr::CanvasConfig c;
        c.width = 64;
        c.height = 48;
        c.bufferScale = 0.25f;
        npr::Canvas canvas(c);
        canvas.addLayer("a");
        canvas.createPrimitive(npr::PrimitiveKind::Dot, 0, 10, 10);
        canvas.addLayer("b");
        npr::saveDocument(canvas, d);
        return d;
    }()};
    return dir.path;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto dir = folder();
    std::ofstream(dir / "document.json", std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        auto canvas = npr::loadDocument(dir);
        (void)canvas->stateHash();
    } catch (const npr::InputError&) {
    }
    return 0;
}
