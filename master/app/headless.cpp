// The headless run.
#include "app/headless.h"

#include "app/export.h"
#include "app/render_canvas.h"
#include "app/run_stats.h"
#include "canvas/buffer_view.h"
#include "canvas/document.h"
#include "core/error.h"
#include "render/headless_egl.h"
#include "session/session_runner.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>

namespace npr {

namespace {
constexpr int kOneTile = 4096; // larger renders go through the tiled export

/// The active layer's buffer `name` as a picture (--show-buffer).
Image bufferViewOf(Canvas& canvas, const std::string& name, int width, int height) {
    BufferView view = BufferView::Colour;
    if (!bufferViewFrom(name, view))
        throw InputError(std::filesystem::path(name),
                         "is not a buffer (colour, size, orientation, shape, motion)");
    spdlog::info("showing the {} buffer of layer \"{}\"", toString(view),
                 canvas.activeLayer().name);
    return renderBufferView(canvas.activeStack(), view, width, height,
                            bufferViewSpacing(width, height));
}

/// Runs `body`; a bad input (named file and problem), a GL failure or a canvas refusal is
/// logged and becomes exit code 1.
template <class F>
int exitCode(const HeadlessOptions& o, const std::filesystem::path& source, F&& body) {
    try {
        return body();
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
    } catch (const GlError& e) {
        spdlog::error("rendering {}: {}", o.render.string(), e.what());
    } catch (const CanvasError& e) {
        spdlog::error("{}: {}", source.string(), e.what());
    }
    return 1;
}
} // namespace

int runDocumentExport(const HeadlessOptions& o) {
    return exitCode(o, o.document, [&] {
        const auto canvas = loadDocument(o.document);
        if (o.render.empty())
            throw InputError(o.document,
                             "nothing to do with the document: give --render FILE --size WxH");
        if (!o.showBuffer.empty()) { // the active layer's buffer instead of the canvas
            writeImage(o.render,
                       bufferViewOf(*canvas, o.showBuffer, o.renderWidth, o.renderHeight));
            return 0;
        }
        exportCanvas(*canvas, o.render, {o.renderWidth, o.renderHeight, kOneTile, {}, {}, {}});
        return 0;
    });
}

int runHeadless(const HeadlessOptions& o) {
    return exitCode(o, o.session, [&] {
        const Session session = loadSession(o.session);
        const uint64_t frames = o.frames ? o.frames : session.length;
        spdlog::info("session {}: {} events, {} frames on a {}x{} canvas (buffers at {}x)",
                     o.session.string(), session.events.size(), frames, session.canvas.width,
                     session.canvas.height, session.canvas.bufferScale);
        // Check the outputs can be written before spending minutes on the run.
        if (!o.statsJson.empty()) {
            std::error_code ec;
            if (o.statsJson.has_parent_path())
                std::filesystem::create_directories(o.statsJson.parent_path(), ec);
            std::ofstream probe(o.statsJson, std::ios::app);
            if (!probe)
                throw InputError(o.statsJson, "cannot write the stats file");
        }
        Canvas canvas(session.canvas);
        SessionRunner runner(session, canvas);
        std::unique_ptr<ui::Interface> interface;
        if (session.hasInterface) {
            interface = std::make_unique<ui::Interface>(canvas, session.interface);
            runner.setInterface(interface.get());
        }
        RunStats stats;
        const uint64_t progressEvery = std::max<uint64_t>(1, frames / 10);
        for (uint64_t f = 0; f < frames; ++f) {
            runner.applyFrame(f);
            const auto t0 = std::chrono::steady_clock::now();
            const ChangeSet& changes = canvas.step();
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            stats.addFrame(ms, changes);
            if ((f + 1) % progressEvery == 0 || f + 1 == frames) {
                size_t prims = 0;
                for (const auto& l : canvas.layers())
                    prims += l->primitives.liveCount();
                spdlog::info("frame {}/{} ({}%): {} primitives, {} layers", f + 1, frames,
                             (f + 1) * 100 / frames, prims, canvas.layers().size());
            }
        }
        if (!o.save.empty())
            saveDocument(canvas, o.save);
        if (!o.render.empty() && o.showBuffer.empty() &&
            std::max(o.renderWidth, o.renderHeight) > kOneTile) {
            // The session's textures are the canvas's (SessionRunner added them).
            exportCanvas(
                canvas, o.render,
                {o.renderWidth, o.renderHeight, kOneTile, {}, {}, session.backgroundImage});
        } else if (!o.render.empty()) {
            const Image image =
                o.showBuffer.empty()
                    ? renderCanvasHeadless(canvas, o.renderWidth, o.renderHeight, {}, {},
                                           session.backgroundImage)
                    : bufferViewOf(canvas, o.showBuffer, o.renderWidth, o.renderHeight);
            if (o.render.has_parent_path())
                std::filesystem::create_directories(o.render.parent_path());
            writeImage(o.render, image);
            spdlog::info("rendered {}x{} to {}", o.renderWidth, o.renderHeight, o.render.string());
        }
        const nlohmann::json j = stats.toJson(canvas);
        if (!o.statsJson.empty()) {
            std::ofstream out(o.statsJson, std::ios::trunc);
            out << j.dump(2) << "\n";
            if (!out)
                throw InputError(o.statsJson, "cannot write the stats file");
            spdlog::info("wrote stats {}", o.statsJson.string());
        }
        spdlog::info("done: {} primitives, step p50 {:.3f} ms, p99 {:.3f} ms, state {}",
                     j["primitives"]["total"].get<size_t>(), j["stepMs"]["p50"].get<double>(),
                     j["stepMs"]["p99"].get<double>(), j["stateHash"].get<std::string>());
        return 0;
    });
}

} // namespace npr
