// Fuzz target: the journal's resume, reading a checkpoint (a small canvas record) and the
// input as its events file. Anything it cannot replay must be an InputError, never a crash.
#include "core/error.h"
#include "journal/journal.h"
#include "scratch.h"

#include <spdlog/spdlog.h>

#include <fstream>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const npr::fuzz::ScratchPath scratch{[] {
        spdlog::set_level(spdlog::level::off);
        const auto d = std::filesystem::temp_directory_path() /
                       ("npr-fuzz-journal-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d / "checkpoint-0");
        std::ofstream(d / "checkpoint-0/canvas.json")
            << R"({"canvas": {"width": 64, "height": 48, "bufferScale": 0.5, "seed": 1}, "frame": 0})";
        std::ofstream(d / "checkpoint-0/contacts.json") << "{}";
        std::ofstream(d / "checkpoint-0/COMPLETE") << "0";
        return d;
    }()};
    const std::filesystem::path& dir = scratch.path;
    std::ofstream(dir / "events-0.jsonl", std::ios::trunc | std::ios::binary)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        const npr::Resumed r = npr::resumeJournal(dir);
        (void)r.canvas->stateHash();
    } catch (const npr::InputError&) {
    }
    return 0;
}
