// npr_test_camera: the camera of the capture wall test. It photographs the simulated table
// (tests/calibration/simulated_camera.h) lit by what the render nodes show right now: the
// newest pattern-*.pfm each node dumped (signals, turned to light through gamma 2.2), and
// writes a PFM. It links no OpenImageIO: capture starts it once per picture, and loading that
// library would be most of its time.
#include "calibration/pfm.h"
#include "calibration/zip_archive.h"
#include "core/error.h"
#include "simulated_camera.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

int main(int argc, char** argv) {
    CLI::App app{"npr_test_camera: a simulated camera over a simulated 2x2 table (tests only)"};
    std::filesystem::path dumps, out;
    int canvasW = 700, canvasH = 525, projW = 400, projH = 300, camW = 640, camH = 480;
    app.add_option("--dumps", dumps, "Folder with tile-N/ dump folders of the render nodes")
        ->required();
    app.add_option("--out", out, "The picture to write")->required();
    app.add_option("--canvas-width", canvasW);
    app.add_option("--canvas-height", canvasH);
    app.add_option("--projector-width", projW);
    app.add_option("--projector-height", projH);
    CLI11_PARSE(app, argc, argv);
    using namespace npr;
    const calib::sim::Table table =
        calib::sim::Table::make(canvasW, canvasH, projW, projH, camW, camH);
    std::vector<Image> lights(table.projectors.size());
    std::vector<const Image*> lit(table.projectors.size(), nullptr);
    // Where each camera pixel looks into each projector does not change between pictures:
    // computed by the first picture, read back by the others.
    std::vector<std::vector<glm::dvec2>> maps(table.projectors.size());
    const auto cache = dumps / "camera-maps.bin";
    const size_t count = size_t(camW) * size_t(camH);
    if (std::ifstream in{cache, std::ios::binary}) {
        for (auto& m : maps) {
            m.resize(count);
            in.read(reinterpret_cast<char*>(m.data()), std::streamsize(count * sizeof(glm::dvec2)));
        }
        if (!in)
            maps.assign(table.projectors.size(), {});
    }
    if (maps[0].size() != count) {
        for (size_t i = 0; i < maps.size(); ++i)
            maps[i] = table.framebufferOfCamera(i);
        const auto tmp = cache.string() + ".partial";
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            for (const auto& m : maps)
                out.write(reinterpret_cast<const char*>(m.data()),
                          std::streamsize(count * sizeof(glm::dvec2)));
        }
        std::filesystem::rename(tmp, cache);
    }
    for (size_t i = 0; i < table.projectors.size(); ++i) {
        std::filesystem::path newest;
        const auto dir = dumps / ("tile-" + std::to_string(i));
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(dir, ec))
            if (e.path().filename().string().rfind("pattern-", 0) == 0 &&
                e.path().filename() > newest.filename())
                newest = e.path();
        if (newest.empty())
            continue; // this projector has shown nothing yet: dark
        const calib::FloatMap f = calib::readPfm(calib::readFileBytes(newest), newest.string());
        Image signal;
        signal.width = f.width, signal.height = f.height, signal.channels = f.channels;
        signal.pixels = f.values;
        Image& light = lights[i];
        light.width = signal.width, light.height = signal.height, light.channels = 1;
        light.pixels.resize(size_t(signal.width) * size_t(signal.height));
        for (size_t p = 0; p < light.pixels.size(); ++p)
            light.pixels[p] = std::pow(signal.pixels[p * size_t(signal.channels) + 1], 2.2f);
        lit[i] = &light;
    }
    const Image photo =
        table.photograph(lit, maps, uint32_t(std::hash<std::string>{}(out.string())));
    calib::FloatMap m;
    m.width = photo.width, m.height = photo.height, m.channels = 1;
    m.values = photo.pixels;
    const auto bytes = calib::writePfm(m);
    std::ofstream(out, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return 0;
}
