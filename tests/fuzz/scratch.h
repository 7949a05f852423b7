// A fuzz target's scratch file or folder in the temporary directory, removed when the process
// ends (a corpus replay under ctest, or a fuzzing run that reaches its time limit).
#pragma once

#include <filesystem>
#include <system_error>

namespace npr::fuzz {

struct ScratchPath {
    std::filesystem::path path;
    ~ScratchPath() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

} // namespace npr::fuzz
