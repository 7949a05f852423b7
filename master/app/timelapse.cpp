// The time-lapse: replay with a step callback that renders every N frames.
#include "app/timelapse.h"

#include "app/canvas_mirror.h"
#include "core/error.h"
#include "image/image_io.h"
#include "journal/journal.h"
#include "render/headless_egl.h"
#include "render/renderer.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>

namespace npr {

namespace {

/// The textures and background the run's nodes loaded (the journal's scene.json).
void loadScene(Renderer& renderer, const std::filesystem::path& journal, const Canvas& canvas) {
    std::ifstream in(journal / "scene.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object())
        return;
    const auto named = [&](const char* key, bool stroke) {
        if (!j.contains(key) || !j[key].is_array())
            return;
        for (const auto& e : j[key])
            if (e.is_array() && e.size() == 2 && e[0].is_string() && e[1].is_string())
                renderer.addTextureFile(e[0].get<std::string>(), e[1].get<std::string>(), stroke);
    };
    named("strokes", true);
    named("images", false);
    if (j.contains("background") && j["background"].is_string()) {
        try {
            renderer.setBackgroundImage(readImage(j["background"].get<std::string>()),
                                        float(canvas.config().width),
                                        float(canvas.config().height));
        } catch (const InputError& e) {
            spdlog::error("{} (no background picture)", e.what());
        }
    }
}

} // namespace

int runTimelapse(const TimelapseOptions& o) {
    try {
        if (!hasJournal(o.journal))
            throw InputError(o.journal,
                             "holds no complete journal checkpoint (is it a wall.journal.dir?)");
        const JournalSpan span = journalSpan(o.journal);
        const uint64_t frames = span.lastFrame - span.firstFrame;
        std::error_code ec;
        std::filesystem::create_directories(o.out, ec);
        if (ec)
            throw InputError(o.out, "cannot create the folder: " + ec.message());
        spdlog::info(
            "time-lapse of {}: frames {} to {}, a picture every {} frame(s) at {}x{} into {}",
            o.journal.string(), span.firstFrame, span.lastFrame, o.every, o.width, o.height,
            o.out.string());
        HeadlessEgl context(o.width, o.height);
        Renderer renderer;
        CanvasMirror mirror;
        bool first = true;
        uint64_t pictures = 0, done = 0, nextReport = 1;
        const auto picture = [&](const Canvas& canvas) {
            context.makeCurrent();
            renderer.draw(mirror.refs(canvas),
                          {0, 0, float(canvas.config().width), float(canvas.config().height)},
                          o.width, o.height, canvas.parameters().background);
            char name[32];
            std::snprintf(name, sizeof name, "frame-%06llu.png",
                          static_cast<unsigned long long>(pictures++));
            writeImage(o.out / name, Renderer::readPixels(o.width, o.height));
        };
        const Resumed r =
            replayJournal(o.journal, [&](const Canvas& canvas, const ChangeSet& changes) {
                if (first) {
                    loadScene(renderer, o.journal, canvas);
                    mirror.reset(canvas); // the checkpoint and this first step, whole
                    first = false;
                } else {
                    mirror.apply(canvas, changes);
                }
                ++done;
                if ((canvas.frame() - span.firstFrame) % o.every == 0)
                    picture(canvas);
                if (frames && done * 10 >= nextReport * frames) {
                    spdlog::info("time-lapse: {}% ({} of {} frames, {} pictures)", nextReport * 10,
                                 done, frames, pictures);
                    ++nextReport;
                }
            });
        if (!first && (r.canvas->frame() - span.firstFrame) % o.every != 0)
            picture(*r.canvas); // the end, always
        spdlog::info("time-lapse: {} pictures of {} frames in {} (e.g. ffmpeg -framerate 30 -i "
                     "{}/frame-%06d.png timelapse.mp4)",
                     pictures, done, o.out.string(), o.out.string());
        return 0;
    } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return 1;
    } catch (const std::exception& e) {
        spdlog::error("time-lapse of {}: {}", o.journal.string(), e.what());
        return 1;
    }
}

} // namespace npr
