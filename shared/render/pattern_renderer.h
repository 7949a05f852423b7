// Set-up patterns for a technician at a real projector, drawn in canvas coordinates (so they
// go through the calibration pass like the canvas does and must line up across tiles): a
// grid every 100 canvas pixels, grey ramps, full white, a uniform grey level. And a picture
// drawn raw into the framebuffer (structured-light patterns, which must not be warped).
#pragma once

#include "image/image_io.h"
#include "render/renderer.h"

#include <string>

namespace npr {

enum class PatternKind { Grid, Ramps, White, Gray };

struct Pattern {
    PatternKind kind = PatternKind::Grid;
    int level = 128; ///< Gray: 0..255
};
/// Parses grid, ramps, white, gray:N; false with a message when it is none of them.
bool parsePattern(const std::string& text, Pattern& out, std::string& error);

/// Needs a current OpenGL 4.5 core context for its whole life.
class PatternRenderer {
  public:
    PatternRenderer();
    ~PatternRenderer();
    PatternRenderer(const PatternRenderer&) = delete;
    PatternRenderer& operator=(const PatternRenderer&) = delete;

    /// The pattern over `view` of a canvas of canvasWidth x canvasHeight, into the bound target.
    void draw(const Pattern& pattern, const RenderView& view, float canvasWidth, float canvasHeight,
              int targetWidth, int targetHeight);
    /// The picture stretched over the bound target, nearest texel (pixel-exact at equal sizes).
    void drawImage(const Image& image, int targetWidth, int targetHeight);

  private:
    unsigned program_ = 0, imageProgram_ = 0, vao_ = 0, texture_ = 0;
    int textureWidth_ = 0, textureHeight_ = 0;
};

} // namespace npr
