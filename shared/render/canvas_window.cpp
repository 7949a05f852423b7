// The scene's files into a renderer, and the mouse as contacts.
#include "render/canvas_window.h"

#include "core/error.h"
#include "image/image_io.h"
#include "render/glfw_window.h"
#include "render/renderer.h"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace npr {
namespace {

std::string absolutePath(const std::filesystem::path& p) {
    std::error_code ec;
    const auto a = std::filesystem::absolute(p, ec);
    return (ec ? p : a).lexically_normal().string();
}

NamedFiles namedFiles(const nlohmann::json& scene, const char* key) {
    NamedFiles files;
    if (!scene.contains(key) || !scene[key].is_array())
        return files;
    for (const auto& entry : scene[key])
        if (entry.is_array() && entry.size() == 2 && entry[0].is_string() && entry[1].is_string())
            files.emplace_back(entry[0].get<std::string>(), entry[1].get<std::string>());
    return files;
}

} // namespace

std::string sceneToJson(const SceneFiles& scene) {
    nlohmann::json j = {{"strokes", nlohmann::json::array()},
                        {"images", nlohmann::json::array()},
                        {"background", ""}};
    for (const auto& [name, file] : scene.strokes)
        j["strokes"].push_back({name, absolutePath(file)});
    for (const auto& [name, file] : scene.images)
        j["images"].push_back({name, absolutePath(file)});
    if (!scene.background.empty())
        j["background"] = absolutePath(scene.background);
    return j.dump();
}

SceneFiles sceneFromJson(const std::string& text) {
    const nlohmann::json scene = nlohmann::json::parse(text, nullptr, false);
    if (!scene.is_object()) {
        spdlog::error(
            "the master's scene description is not a JSON object: drawing without user textures");
        return {};
    }
    SceneFiles s{namedFiles(scene, "strokes"), namedFiles(scene, "images"), {}};
    if (scene.contains("background") && scene["background"].is_string())
        s.background = scene["background"].get<std::string>();
    return s;
}

void loadScene(Renderer& renderer, const SceneFiles& scene, int canvasWidth, int canvasHeight) {
    for (const auto& [name, file] : scene.strokes)
        if (renderer.strokeTexture(name) < 0)
            renderer.addTextureFile(name, file, true);
    for (const auto& [name, file] : scene.images)
        if (renderer.imageTexture(name) < 0)
            renderer.addTextureFile(name, file, false);
    if (scene.background.empty())
        return;
    try {
        renderer.setBackgroundImage(readImage(scene.background), float(canvasWidth),
                                    float(canvasHeight));
    } catch (const InputError& e) {
        spdlog::error("{} (no background picture)", e.what());
    }
}

WindowPointer::WindowPointer(GlfwWindow& window, MapFn toCanvas, SendFn sendContact)
    : window_(window), map_(std::move(toCanvas)), send_(std::move(sendContact)) {
    window_.onMouseButton = [this](int button, bool pressed) {
        if (button != 0)
            return; // the left button
        double x = 0, y = 0;
        window_.cursor(x, y);
        if (pressed && !down_) {
            ++contact_;
            down_ = send(State::Down, x, y);
        } else if (!pressed && down_) {
            send(State::Up, x, y);
            down_ = false;
        }
    };
    window_.onCursor = [this](double x, double y) {
        if (down_)
            send(State::Move, x, y);
    };
}

bool WindowPointer::send(State state, double x, double y) {
    const auto p = map_(x / std::max(1, window_.width()), y / std::max(1, window_.height()));
    if (!p && state != State::Up)
        return false;
    if (p)
        last_ = *p;
    send_(contact_, state, last_);
    return true;
}

WindowPointer::MapFn wholeCanvasMap(int canvasWidth, int canvasHeight) {
    return [canvasWidth, canvasHeight](double fx, double fy) -> std::optional<glm::vec2> {
        return glm::vec2(float(fx) * float(canvasWidth), float(fy) * float(canvasHeight));
    };
}

} // namespace npr
