// ContactTools: contact paths to dabs.
#include "tools/contact_tools.h"

#include "canvas/canvas.h"
#include "tools/create_tool.h"
#include "tools/dab.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace npr {

void ContactTools::dab(const Contact& c, glm::vec2 at, glm::vec2 direction, glm::vec2 delta) {
    if (!canvas_.hasActiveLayer())
        return;
    const ToolSettings& t = canvas_.parameters().users[size_t(c.user)];
    ++dabs_;
    if (t.tool == ToolKind::Create) {
        applyCreate(canvas_, t, at);
        return;
    }
    applyDab(canvas_.activeStack(), t, DabInput{at, direction, delta}, canvas_.stencils());
}

ContactTools::~ContactTools() {
    for (size_t i = 0; i < contacts_.size(); ++i)
        canvas_.gestureEnded();
}

void ContactTools::restore(std::unordered_map<uint32_t, Contact> contacts) {
    for (size_t i = 0; i < contacts_.size(); ++i)
        canvas_.gestureEnded();
    contacts_ = std::move(contacts);
    for (size_t i = 0; i < contacts_.size(); ++i)
        canvas_.gestureBegan();
}

void ContactTools::down(uint32_t contact, glm::vec2 position, int user) {
    if (!contacts_.count(contact))
        canvas_.gestureBegan();
    Contact c;
    c.user = std::clamp(user, 0, kMaxUsers - 1);
    c.last = position;
    c.start = position;
    const ToolSettings& t = canvas_.parameters().users[size_t(c.user)];
    if (t.tool == ToolKind::Line) {
        if (canvas_.hasActiveLayer())
            c.line = canvas_.beginLine(t.createTexture, position);
        contacts_[contact] = c;
        return;
    }
    contacts_[contact] = c;
    dab(c, position, {0, 0}, {0, 0});
}

void ContactTools::drawLine(Contact& c, glm::vec2 position, const ToolSettings& t) {
    const glm::vec2 delta = position - c.last;
    const float length = std::sqrt(glm::dot(delta, delta));
    if (length <= 0.0f || !canvas_.hasActiveLayer())
        return;
    const float spacing = canvas_.config().lineSpacing;
    const glm::vec2 direction = delta / length;
    float s = spacing - c.carry;
    for (; s <= length; s += spacing) {
        c.line = c.line ? canvas_.extendLine(c.line, t.createTexture, c.last + direction * s)
                        : canvas_.beginLine(t.createTexture, c.last + direction * s);
        ++dabs_;
    }
    c.carry = length - (s - spacing);
    c.last = position;
}

void ContactTools::move(uint32_t contact, glm::vec2 position) {
    auto it = contacts_.find(contact);
    if (it == contacts_.end())
        return; // a move without a down: ignore, the tracker will send one
    Contact& c = it->second;
    const glm::vec2 delta = position - c.last;
    const float length = std::sqrt(glm::dot(delta, delta));
    if (length <= 0.0f)
        return;
    const ToolSettings& t = canvas_.parameters().users[size_t(c.user)];
    if (t.tool == ToolKind::Line)
        return drawLine(c, position, t);
    if (t.tool == ToolKind::Capture) {
        c.last = position;
        return;
    }
    const float cell = 1.0f / canvas_.geometry().scale;
    const float spacing = std::max(t.radius * 0.25f, cell);
    const glm::vec2 direction = delta / length;
    // Dabs at every `spacing` along the path, carrying the remainder to the next move.
    float s = spacing - c.carry;
    for (; s <= length; s += spacing)
        dab(c, c.last + direction * s, direction, delta);
    c.carry = length - (s - spacing);
    c.last = position;
}

void ContactTools::capture(const Contact& c) {
    const float minimum = 4.0f; // canvas pixels a side: a tap is no capture
    if (!canvas_.hasActiveLayer() || std::abs(c.last.x - c.start.x) < minimum ||
        std::abs(c.last.y - c.start.y) < minimum)
        return;
    TextureLibrary& library = canvas_.textures();
    const int n = int(library.list(TextureKind::Stroke).size()) -
                  TextureLibrary::builtinCount(TextureKind::Stroke) + 1;
    Texture t = captureTexture(canvas_.activeStack(), c.start.x, c.start.y, c.last.x, c.last.y,
                               "capture-" + std::to_string(n));
    if (t.pixels.empty())
        return;
    ToolSettings& settings = canvas_.parameters().users[size_t(c.user)];
    settings.createTexture = uint16_t(library.add(std::move(t)));
    canvas_.markParametersChanged();
}

void ContactTools::up(uint32_t contact) {
    const auto it = contacts_.find(contact);
    if (it == contacts_.end())
        return;
    if (canvas_.parameters().users[size_t(it->second.user)].tool == ToolKind::Capture)
        capture(it->second);
    contacts_.erase(it);
    canvas_.gestureEnded();
}

} // namespace npr
