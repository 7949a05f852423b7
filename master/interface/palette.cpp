// Palette geometry: frames, parts, sliders, the rotate-and-translate grab.
#include "interface/palette.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace npr::ui {

using namespace layout;

const std::array<glm::vec3, kWells>& wellColours() {
    static const std::array<glm::vec3, kWells> colours = {{
        {1, 0, 0},
        {1, 0.5f, 0},
        {0, 1, 0},
        {0, 1, 1},
        {0, 0, 1},
        {1, 0, 1},
        {0, 0, 0},
        {1, 1, 1},
    }};
    return colours;
}

glm::vec2 Palette::toCanvas(glm::vec2 l) const {
    const float c = std::cos(angle) * scale, s = std::sin(angle) * scale;
    return centre + glm::vec2(c * l.x - s * l.y, s * l.x + c * l.y);
}

glm::vec2 Palette::toLocal(glm::vec2 p) const {
    const glm::vec2 d = (p - centre) / scale;
    const float c = std::cos(angle), s = std::sin(angle);
    return {c * d.x + s * d.y, -s * d.x + c * d.y};
}

namespace {
bool inBox(glm::vec2 p, glm::vec2 centre, glm::vec2 half) {
    return std::fabs(p.x - centre.x) <= half.x && std::fabs(p.y - centre.y) <= half.y;
}
/// Signed distance to the palette's rounded rectangle (negative inside).
float bodyDistance(glm::vec2 p) {
    const glm::vec2 q = glm::abs(p) - kHalf + glm::vec2(kCorner);
    return glm::length(glm::max(q, glm::vec2(0.0f))) + std::min(std::max(q.x, q.y), 0.0f) - kCorner;
}
} // namespace

bool Palette::inBody(glm::vec2 p) {
    return bodyDistance(p) <= 0.0f;
}
bool Palette::inMixingArea(glm::vec2 p) {
    return inBox(p, kMixCentre, kMixHalf);
}
glm::vec2 Palette::wellCentre(int i) {
    return {kWellX0 + float(i) * kWellStep, kWellY};
}
float Palette::sliderY(int i) {
    return kSliderY0 + float(i) * kSliderStep;
}
float Palette::rowTop(int row) {
    return kPanelY0 + float(row) * kRowHeight;
}

glm::vec3 Palette::gradientColour(const Blob& b, float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    return b.original + t * (b.colour - b.original);
}

int Palette::blobAt(glm::vec2 p, int except) const {
    // Topmost (last placed) first.
    for (int i = int(blobs.size()) - 1; i >= 0; --i) {
        if (i == except)
            continue;
        const glm::vec2 d = p - blobs[size_t(i)].at;
        if (glm::dot(d, d) <= kBlobRadius * kBlobRadius)
            return i;
    }
    return -1;
}

PaletteHit Palette::hit(glm::vec2 p, int layerRows) const {
    PaletteHit h;
    if (panelOpen && p.x >= kPanelX0 && p.x <= kPanelX0 + kPanelWidth && p.y >= kPanelY0 &&
        p.y < rowTop(1 + std::min(layerRows, kPanelRows - 1))) {
        const int row = int((p.y - kPanelY0) / kRowHeight);
        const float x = p.x - kPanelX0;
        if (row == 0) {
            h.part = x < kPanelWidth / 3       ? PaletteHit::PanelAdd
                     : x < 2 * kPanelWidth / 3 ? PaletteHit::PanelRemove
                                               : PaletteHit::PanelDim;
        } else {
            h.part = x < 40.0f ? PaletteHit::PanelEye : PaletteHit::PanelRow;
            h.index = row - 1;
        }
        return h;
    }
    const float d = bodyDistance(p);
    if (d > 0.0f)
        return h;
    if (d > -kRim)
        return h.part = PaletteHit::Rim, h;
    for (int i = 0; i < kWells; ++i) {
        const glm::vec2 q = p - wellCentre(i);
        if (glm::dot(q, q) <= kWellRadius * kWellRadius)
            return h.part = PaletteHit::Well, h.index = i, h;
    }
    if (inMixingArea(p)) {
        if (const int b = blobAt(p); b >= 0)
            return h.part = PaletteHit::Blob, h.index = b, h;
        for (int i = int(blobs.size()) - 1; i >= 0; --i) {
            const Blob& b = blobs[size_t(i)];
            if (b.mixed &&
                inBox(p, b.at + kGradientOffset, kGradientHalf + glm::vec2(0.0f, 3.0f))) {
                h.part = PaletteHit::Gradient;
                h.index = i;
                h.t = std::clamp((p.x - (b.at.x + kGradientOffset.x - kGradientHalf.x)) /
                                     (2 * kGradientHalf.x),
                                 0.0f, 1.0f);
                return h;
            }
        }
    }
    if (inBox(p, kSwatch, kButtonHalf))
        return h.part = PaletteHit::Swatch, h;
    if (inBox(p, kToolButton, kButtonHalf))
        return h.part = PaletteHit::ToolButton, h;
    if (inBox(p, kLayersButton, kButtonHalf))
        return h.part = PaletteHit::LayersButton, h;
    if (inBox(p, kUndoButton, kSmallButtonHalf))
        return h.part = PaletteHit::UndoButton, h;
    if (inBox(p, kRedoButton, kSmallButtonHalf))
        return h.part = PaletteHit::RedoButton, h;
    for (int i = 0; i < kSliders; ++i) {
        if (std::fabs(p.y - sliderY(i)) <= kSliderHalfHeight && p.x >= kSliderX0 - 12 &&
            p.x <= kSliderX1 + 12) {
            h.part = PaletteHit::Slider;
            h.index = i;
            h.t = std::clamp((p.x - kSliderX0) / (kSliderX1 - kSliderX0), 0.0f, 1.0f);
            return h;
        }
    }
    return h.part = PaletteHit::Body, h;
}

namespace {
struct Range {
    float lo, hi;
    bool log;
};
Range range(Slider s) {
    switch (s) {
    case Slider::Radius:
        return {4.0f, 256.0f, true};
    case Slider::Strength:
        return {0.02f, 1.0f, false};
    case Slider::Density:
        return {1.0f, 200.0f, true};
    case Slider::Size:
        return {0.5f, 64.0f, true};
    }
    return {0, 1, false};
}
} // namespace

float sliderValue(Slider s, float t) {
    const Range r = range(s);
    t = std::clamp(t, 0.0f, 1.0f);
    return r.log ? r.lo * std::pow(r.hi / r.lo, t) : r.lo + t * (r.hi - r.lo);
}

float sliderPosition(Slider s, float v) {
    const Range r = range(s);
    v = std::clamp(v, r.lo, r.hi);
    return r.log ? std::log(v / r.lo) / std::log(r.hi / r.lo) : (v - r.lo) / (r.hi - r.lo);
}

const char* sliderName(Slider s) {
    switch (s) {
    case Slider::Radius:
        return "radius";
    case Slider::Strength:
        return "strength";
    case Slider::Density:
        return "density";
    case Slider::Size:
        return "size";
    }
    return "?";
}

void rotateAndTranslate(Palette& p, glm::vec2 from, glm::vec2 to) {
    const glm::vec2 a = from - p.centre, b = to - p.centre;
    float turn = 0.0f;
    if (glm::dot(a, a) > 1.0f && glm::dot(b, b) > 1.0f)
        turn = std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
    const float c = std::cos(turn), s = std::sin(turn);
    const glm::vec2 rotated{c * a.x - s * a.y, s * a.x + c * a.y};
    p.centre = to - rotated;
    p.angle = std::remainder(p.angle + turn, 2.0f * 3.14159265358979f);
}

} // namespace npr::ui
