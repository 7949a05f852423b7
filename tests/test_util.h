// Helpers shared by the tests: small canvases, a scratch folder per test.
#pragma once

#include "canvas/canvas.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

namespace npr::test {

/// A fresh folder under the build's temporary directory, removed when the test ends.
class TempDir {
  public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name =
            info ? std::string(info->test_suite_name()) + "." + info->name() : "npr-test";
        for (char& c : name)
            if (c == '/')
                c = '_';
        path_ = std::filesystem::temp_directory_path() /
                ("npr-test-" + name + "-" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  private:
    std::filesystem::path path_;
};

inline std::unique_ptr<Canvas> smallCanvas(int w = 512, int h = 384, float scale = 1.0f,
                                           uint64_t seed = 1) {
    CanvasConfig c;
    c.width = w;
    c.height = h;
    c.bufferScale = scale;
    c.seed = seed;
    auto canvas = std::make_unique<Canvas>(c);
    canvas->addLayer("base");
    return canvas;
}

/// Directory of the source tree's files (configs, assets), passed by CMake.
inline std::filesystem::path sourceDir() {
    return NPR_SOURCE_DIR;
}

} // namespace npr::test
