// Pie menus: the tool menu's tree and the marking of one stroke.
#include "interface/pie_menu.h"

#include "tools/tool_settings.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace npr::ui {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;

MenuItem leaf(std::string label, MenuAction action, int arg = 0, int arg2 = 0) {
    return MenuItem{std::move(label), action, arg, arg2, {}};
}
MenuItem sub(std::string label, std::vector<MenuItem> children) {
    return MenuItem{std::move(label), MenuAction::None, 0, 0, std::move(children)};
}
/// Wedge 5: the eraser first (marking "down-left, then up" reaches it), the tools that process
/// a buffer with the buffer they process, the picture into a buffer, the view laid over the
/// canvas, and direct mode.
std::vector<MenuItem> processMenu() {
    const auto buffers = [](ToolKind tool) {
        std::vector<MenuItem> items;
        for (const auto& [label, b] : {std::pair{"colour", ProcessBuffer::Colour},
                                       {"size", ProcessBuffer::Size},
                                       {"orient", ProcessBuffer::Orientation},
                                       {"shape", ProcessBuffer::Shape},
                                       {"all", ProcessBuffer::All}})
            items.push_back(leaf(label, MenuAction::Process, int(tool), int(b)));
        return items;
    };
    // ImageTarget order (tools/source_image.h): colour, orientation, size, shape.
    std::vector<MenuItem> picture;
    for (const char* label : {"colour", "orient", "size", "shape"})
        picture.push_back(leaf(label, MenuAction::LoadPicture, int(picture.size())));
    // 0: the canvas alone, then BufferView's order (canvas/buffer_view.h).
    std::vector<MenuItem> view;
    for (const char* label : {"canvas", "colour", "size", "orient", "shape", "motion"})
        view.push_back(leaf(label, MenuAction::ShowBuffer, int(view.size())));
    return {leaf("eraser", MenuAction::Tool, int(ToolKind::Eraser)),
            sub("blur", buffers(ToolKind::Blur)),
            sub("sharpen", buffers(ToolKind::Sharpen)),
            sub("smear", buffers(ToolKind::Smear)),
            sub("picture", picture),
            sub("view", view),
            leaf("direct", MenuAction::ToggleDirect)};
}

} // namespace

MenuItem toolMenu(const std::vector<std::string>& strokeTextures,
                  const std::vector<std::string>& imageTextures) {
    std::vector<MenuItem> strokes, images;
    for (size_t i = 0; i < strokeTextures.size() && i < 8; ++i)
        strokes.push_back(
            leaf(strokeTextures[i], MenuAction::Create, int(PrimitiveKind::Stroke), int(i)));
    for (size_t i = 0; i < imageTextures.size() && i < 8; ++i)
        images.push_back(
            leaf(imageTextures[i], MenuAction::Create, int(PrimitiveKind::Image), int(i)));
    std::vector<MenuItem> lines;
    for (size_t i = 0; i < strokeTextures.size() && i < 8; ++i)
        lines.push_back(leaf(strokeTextures[i], MenuAction::Line, 0, int(i)));
    std::vector<MenuItem> create;
    create.push_back(strokes.empty()
                         ? leaf("strokes", MenuAction::Create, int(PrimitiveKind::Stroke))
                         : sub("strokes", strokes));
    create.push_back(leaf("dots", MenuAction::Create, int(PrimitiveKind::Dot)));
    create.push_back(leaf("tiles", MenuAction::Create, int(PrimitiveKind::Mosaic)));
    create.push_back(images.empty() ? leaf("images", MenuAction::Create, int(PrimitiveKind::Image))
                                    : sub("images", images));
    // The capture tool makes stroke textures for lines and strokes: the last of the lines.
    lines.push_back(leaf("capture", MenuAction::Tool, int(ToolKind::Capture)));
    create.push_back(sub("lines", lines));

    // Wedge 0 is at the top, then clockwise: right, bottom, left are 2, 4, 6.
    return sub(
        "tools",
        {
            leaf("colour", MenuAction::Tool, int(ToolKind::Colour)),
            sub("size", {leaf("grow", MenuAction::SizeMode, int(SizeMode::Grow)),
                         leaf("shrink", MenuAction::SizeMode, int(SizeMode::Shrink)),
                         leaf("set", MenuAction::SizeMode, int(SizeMode::Set))}),
            sub("orient",
                {leaf("follow", MenuAction::Orientation, int(OrientationMode::Follow)),
                 leaf("fixed", MenuAction::Orientation, int(OrientationMode::Fixed)),
                 leaf("radial", MenuAction::Orientation, int(OrientationMode::Radial)),
                 leaf("circular", MenuAction::Orientation, int(OrientationMode::Circular))}),
            leaf("shape", MenuAction::Tool, int(ToolKind::Shape)),
            sub("motion", {leaf("follow", MenuAction::Motion, int(MotionMode::Follow)),
                           leaf("attract", MenuAction::Motion, int(MotionMode::Attract)),
                           leaf("repel", MenuAction::Motion, int(MotionMode::Repel))}),
            sub("process", processMenu()),
            sub("create", create),
            sub("layers",
                {leaf("add", MenuAction::AddLayer), leaf("remove", MenuAction::RemoveLayer),
                 leaf("up", MenuAction::LayerUp), leaf("down", MenuAction::LayerDown),
                 leaf("next", MenuAction::NextLayer),
                 leaf("hide/show", MenuAction::ToggleLayerVisible),
                 leaf("dim others", MenuAction::ToggleDim), leaf("panel", MenuAction::LayerPanel)}),
        });
}

void PieMenu::open(const MenuItem& root, glm::vec2 centre, float angle, float scale, uint64_t key) {
    open_ = true;
    scale_ = scale;
    root_ = level_ = &root;
    centre_ = centre;
    angle_ = angle;
    key_ = key;
    highlighted_ = -1;
}

void PieMenu::close() {
    open_ = false;
    key_ = 0;
    highlighted_ = -1;
    root_ = level_ = nullptr;
}

int PieMenu::wedgeAt(glm::vec2 p) const {
    const glm::vec2 d = p - centre_;
    if (glm::dot(d, d) < inner() * inner() || !level_ || level_->children.empty())
        return -1;
    // Into the menu's frame: its "up" is the palette's top.
    const float c = std::cos(angle_), s = std::sin(angle_);
    const glm::vec2 local{c * d.x + s * d.y, -s * d.x + c * d.y};
    const float theta = std::atan2(local.x, -local.y); // 0 up, clockwise positive
    const int n = int(level_->children.size());
    const float step = 2.0f * kPi / float(n);
    int i = int(std::floor(theta / step + 0.5f));
    return ((i % n) + n) % n;
}

void PieMenu::wedgeSpan(int i, float& start, float& sweep) const {
    const int n = level_ ? int(level_->children.size()) : 1;
    sweep = 2.0f * kPi / float(n);
    // Wedge i is centred on "up" turned clockwise by i steps; canvas angles run clockwise from +x.
    start = angle_ - kPi / 2.0f + float(i) * sweep - sweep / 2.0f;
}

glm::vec2 PieMenu::labelAt(int i) const {
    float start, sweep;
    wedgeSpan(i, start, sweep);
    const float mid = start + sweep / 2.0f, r = (inner() + outer()) / 2.0f;
    return centre_ + r * glm::vec2(std::cos(mid), std::sin(mid));
}

void PieMenu::move(glm::vec2 p) {
    if (!open_)
        return;
    highlighted_ = wedgeAt(p);
    const glm::vec2 d = p - centre_;
    if (highlighted_ >= 0 && glm::dot(d, d) > outer() * outer()) {
        const MenuItem& item = level_->children[size_t(highlighted_)];
        if (!item.children.empty()) {
            level_ = &item;
            centre_ = p;
            highlighted_ = -1;
        }
    }
}

const MenuItem* PieMenu::up(glm::vec2 p) {
    if (!open_)
        return nullptr;
    move(p);
    key_ = 0;
    if (highlighted_ < 0)
        return nullptr; // waits for another touch
    const MenuItem& item = level_->children[size_t(highlighted_)];
    if (!item.children.empty()) {
        level_ = &item;
        centre_ = p;
        highlighted_ = -1;
        return nullptr;
    }
    close();
    return &item;
}

bool PieMenu::down(glm::vec2 p, uint64_t key) {
    if (!open_ || key_)
        return false;
    const glm::vec2 d = p - centre_;
    if (glm::dot(d, d) > 2.25f * outer() * outer()) {
        close();
        return true;
    }
    key_ = key;
    move(p);
    return true;
}

} // namespace npr::ui
