// Tiled export.
#include "app/export.h"

#include "core/error.h"
#include "render/headless_egl.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace npr {

void renderTiled(const Canvas& canvas, const ExportOptions& o,
                 const std::function<void(int, int, const uint8_t*)>& band) {
    if (o.width < 1 || o.height < 1 || o.width > 65536 || o.height > 65536 || o.tile < 16)
        throw InputError(std::string("export"), "a size of " + std::to_string(o.width) + "x" +
                                                    std::to_string(o.height) +
                                                    " (each must be 1..65536)");
    const int tile = std::min({o.tile, std::max(o.width, o.height), 16384});
    HeadlessEgl context(std::min(tile, o.width), std::min(tile, o.height));
    Renderer renderer;
    for (const auto& [name, file] : o.strokes)
        renderer.addTextureFile(name, file, true);
    for (const auto& [name, file] : o.images)
        renderer.addTextureFile(name, file, false);
    syncTextures(renderer, canvas.textures());
    const float cw = float(canvas.config().width), ch = float(canvas.config().height);
    if (!o.background.empty())
        renderer.setBackgroundImage(readImage(o.background), cw, ch);
    const CanvasRenderScene scene(canvas);
    std::vector<uint8_t> rows(size_t(o.width) * size_t(std::min(tile, o.height)) * 4);
    // Output pixel x maps to canvas x * cw / width: each tile is a view of its part of the canvas.
    const double sx = double(cw) / o.width, sy = double(ch) / o.height;
    for (int y0 = 0; y0 < o.height; y0 += tile) {
        const int th = std::min(tile, o.height - y0);
        for (int x0 = 0; x0 < o.width; x0 += tile) {
            const int tw = std::min(tile, o.width - x0);
            const RenderView view{float(x0 * sx), float(y0 * sy), float(tw * sx), float(th * sy)};
            context.makeCurrent();
            renderer.draw(scene.layers(), view, tw, th, canvas.parameters().background);
            const Image piece = Renderer::readPixels(tw, th);
            for (int y = 0; y < th; ++y) {
                const float* src = piece.row(y);
                uint8_t* dst = rows.data() + (size_t(y) * size_t(o.width) + size_t(x0)) * 4;
                for (int x = 0; x < tw; ++x)
                    for (int c = 0; c < 4; ++c) {
                        const float v = c < piece.channels
                                            ? src[size_t(x) * size_t(piece.channels) + size_t(c)]
                                            : 1.0f;
                        dst[size_t(x) * 4 + size_t(c)] =
                            uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
                    }
            }
        }
        band(y0, th, rows.data());
    }
}

void exportCanvas(const Canvas& canvas, const std::filesystem::path& file, const ExportOptions& o) {
    if (file.has_parent_path())
        std::filesystem::create_directories(file.parent_path());
    ImageRowWriter out(file, o.width, o.height, 4);
    const auto t0 = std::chrono::steady_clock::now();
    renderTiled(canvas, o, [&](int y, int rows, const uint8_t* pixels) {
        out.write(rows, pixels);
        spdlog::info("export {}: rows {}..{} of {} ({}%)", file.string(), y, y + rows, o.height,
                     (y + rows) * 100 / o.height);
    });
    out.close();
    spdlog::info("exported the canvas at {}x{} to {} in {:.1f} s", o.width, o.height, file.string(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

} // namespace npr
