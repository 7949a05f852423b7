// SessionRunner: events to canvas operations, contact paths to down/move/up.
#include "session/session_runner.h"

#include "core/error.h"
#include "tools/source_image.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>

namespace npr {

SessionRunner::SessionRunner(const Session& session, Canvas& canvas)
    : session_(session), canvas_(canvas), contacts_(canvas) {
    // The session's textures join the canvas's, after the built-in ones, in the session's
    // order: its "texture" names resolved to these indices.
    for (const auto& [name, file] : session.strokeTextures)
        addTextureFile(canvas.textures(), name, file, TextureKind::Stroke);
    for (const auto& [name, file] : session.imageTextures)
        addTextureFile(canvas.textures(), name, file, TextureKind::Image);
}

uint32_t SessionRunner::layerId(const SessionEvent& e, size_t index) {
    Layer* layer = canvas_.findLayer(e.layer);
    if (!layer)
        throw InputError(session_.file, "events[" + std::to_string(index) + "] (frame " +
                                            std::to_string(e.at) + "): no layer named \"" +
                                            e.layer + "\"");
    return layer->id;
}

template <class F> void SessionRunner::layerOp(const char* op, uint32_t id, F&& apply, int to) {
    apply(id);
    if (recorder_)
        recorder_->layerOp(op, id, to);
}

void SessionRunner::apply(const SessionEvent& e, size_t index) {
    const std::string where =
        "events[" + std::to_string(index) + "] (frame " + std::to_string(e.at) + ")";
    try {
        switch (e.op) {
        case SessionOp::AddLayer:
            canvas_.addLayer(e.layer, e.defaults);
            if (recorder_)
                recorder_->layerAdded(e.layer, e.defaults);
            break;
        case SessionOp::RemoveLayer:
            layerOp("removeLayer", layerId(e, index),
                    [&](uint32_t id) { canvas_.removeLayer(id); });
            break;
        case SessionOp::MoveLayer:
            layerOp(
                "moveLayer", layerId(e, index), [&](uint32_t id) { canvas_.moveLayer(id, e.to); },
                e.to);
            break;
        case SessionOp::ActivateLayer:
            layerOp("activateLayer", layerId(e, index),
                    [&](uint32_t id) { canvas_.activateLayer(id); });
            break;
        case SessionOp::ShowLayer:
            layerOp("showLayer", layerId(e, index),
                    [&](uint32_t id) { canvas_.setLayerVisible(id, true); });
            break;
        case SessionOp::HideLayer:
            layerOp("hideLayer", layerId(e, index),
                    [&](uint32_t id) { canvas_.setLayerVisible(id, false); });
            break;
        case SessionOp::Tool: {
            std::vector<std::string> errors;
            fromJson(e.settings, canvas_.parameters().users[size_t(e.user)], errors, where);
            canvas_.markParametersChanged();
            if (recorder_)
                recorder_->parametersChanged(canvas_.parameters());
            break;
        }
        case SessionOp::Parameters: {
            std::vector<std::string> errors;
            fromJson(e.settings, canvas_.parameters(), errors, where);
            canvas_.markParametersChanged();
            if (recorder_)
                recorder_->parametersChanged(canvas_.parameters());
            break;
        }
        case SessionOp::LoadImage: {
            loadSourceImage(e.file, canvas_.activeStack(), e.picture);
            if (recorder_)
                recorder_->imageLoaded(e.file, e.picture);
            break;
        }
        case SessionOp::AddTexture:
            // Read now; a file that went since the session was checked is logged, and a plain
            // square keeps the index the session's texture names resolved to.
            addTextureFile(canvas_.textures(), e.name, e.file,
                           e.image ? TextureKind::Image : TextureKind::Stroke);
            break;
        case SessionOp::Path: {
            ActivePath path{&e, {0.0f}};
            for (size_t i = 1; i < e.points.size(); ++i) {
                const glm::vec2 d = e.points[i] - e.points[i - 1];
                path.lengths.push_back(path.lengths.back() + std::sqrt(d.x * d.x + d.y * d.y));
            }
            ui::routeDown(ui_, contacts_, source_, e.contact, e.points.front(), e.user);
            if (recorder_)
                recorder_->contactDown(source_, e.contact, e.points.front(), e.user);
            paths_.push_back(std::move(path));
            break;
        }
        }
    } catch (const CanvasError& err) {
        throw InputError(session_.file, where + ": " + err.what());
    }
}

void SessionRunner::applyFrame(uint64_t frame) {
    // Advance paths started on earlier frames; a path started this frame only puts down.
    for (size_t i = 0; i < paths_.size();) {
        const SessionEvent& e = *paths_[i].event;
        const auto& lengths = paths_[i].lengths;
        const double t = std::min(1.0, double(frame - e.at) / double(e.frames));
        const float target = float(t) * lengths.back();
        size_t k = 1;
        while (k < lengths.size() && lengths[k] < target)
            ++k;
        glm::vec2 p = e.points.back();
        if (k < lengths.size()) {
            const float seg = lengths[k] - lengths[k - 1];
            const float f = seg > 0 ? (target - lengths[k - 1]) / seg : 0.0f;
            p = e.points[k - 1] + f * (e.points[k] - e.points[k - 1]);
        }
        ui::routeMove(ui_, contacts_, source_, e.contact, p);
        if (recorder_)
            recorder_->contactMove(source_, e.contact, p);
        if (t >= 1.0) {
            ui::routeUp(ui_, contacts_, source_, e.contact);
            if (recorder_)
                recorder_->contactUp(source_, e.contact);
            paths_.erase(paths_.begin() + long(i));
        } else {
            ++i;
        }
    }
    while (next_ < session_.events.size() && session_.events[next_].at <= frame) {
        apply(session_.events[next_], next_);
        ++next_;
    }
}

} // namespace npr
