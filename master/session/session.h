// Scripted sessions: a JSON file of timed contact paths, tool changes, layer operations and
// source image loads that drives the canvas headless (docs/SESSIONS.md describes the format).
#pragma once

#include "canvas/buffer_stack.h"
#include "canvas/canvas.h"
#include "interface/interface.h"
#include "tools/source_image.h"
#include "tools/tool_settings.h"

#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace npr {

enum class SessionOp : uint8_t {
    AddLayer,
    RemoveLayer,
    MoveLayer,
    ActivateLayer,
    ShowLayer,
    HideLayer,
    Tool,
    Parameters,
    LoadImage,
    Path,
    AddTexture, ///< a picture joins the canvas's textures (docs/TEXTURES.md)
};

struct SessionEvent {
    SessionOp op = SessionOp::Path;
    uint64_t at = 0;               ///< frame the event starts on
    std::string layer;             ///< layer name (layer operations)
    LayerDefaults defaults;        ///< AddLayer
    int to = 0;                    ///< MoveLayer: new index, 0 is the bottom
    int user = 0;                  ///< Tool, Path
    nlohmann::json settings;       ///< Tool: fields over the user's current settings; Parameters
    std::filesystem::path file;    ///< LoadImage, AddTexture: resolved against the session's folder
    std::string name;              ///< AddTexture
    bool image = false;            ///< AddTexture: "kind": "image" (else a stroke texture)
    SourceImageOptions picture;    ///< LoadImage: into, blur, fit, strength, tensorScale, sizeRange
    uint32_t contact = 0;          ///< Path
    std::vector<glm::vec2> points; ///< Path polyline, canvas pixels
    uint64_t frames = 1;           ///< Path: frames from down to up
};

struct Session {
    std::filesystem::path file;
    CanvasConfig canvas;
    std::vector<SessionEvent> events; ///< sorted by `at`, file order kept among equals
    uint64_t length = 0;              ///< frames until the last event has finished
    /// User textures by name ("textures": {"strokes": {...}, "images": {...}}), appended after
    /// the built-in ones (bristle-1..4; leaf, teapot), so "texture": "name" in a create tool
    /// resolves to an index here.
    std::vector<std::pair<std::string, std::filesystem::path>> strokeTextures, imageTextures;
    /// "background": {"image": "file"}: a picture behind every layer when rendering.
    std::filesystem::path backgroundImage;
    /// "interface": the palettes the session's contacts meet (none when absent: its contacts
    /// all paint, with the user each path names). A session brings its own palettes, so it
    /// plays the same under any config.
    bool hasInterface = false;
    ui::InterfaceState interface;
};

/// Reads and validates a session, reporting every problem at once in one InputError that
/// names the file.
Session loadSession(const std::filesystem::path& file);
/// The same from text; `file` only names the source in errors and resolves relative paths.
Session parseSession(const std::string& text, const std::filesystem::path& file);

} // namespace npr
