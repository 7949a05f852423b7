// The calibration pass: a tile is rendered into an offscreen texture, then drawn into the
// projector's framebuffer through its geometric warp (homography or mesh), multiplied by its
// alpha blend map and lifted by its black-level (beta) map in linear light:
// out = encode(decode(in) * alpha * (1 - beta) + beta), as MPCDI defines it.
#pragma once

#include <array>
#include <vector>

namespace npr {

/// What the pass needs, as plain arrays (the calibration library fills it).
struct PassCalibration {
    /// Map: the warp evaluated once per framebuffer pixel (a mesh, bilinear or bicubic, made a
    /// lookup table: one fetch per pixel instead of sixteen, which llvmpipe needs).
    enum class Warp { Identity, Homography, Map } warp = Warp::Identity;
    std::array<float, 9> homography{
        1, 0, 0, 0, 1,
        0, 0, 0, 1}; ///< row-major, framebuffer (0..1, y down) -> region (0..1, y down)
    int mapWidth = 0, mapHeight = 0;
    std::vector<float>
        map; ///< (u, v) per framebuffer pixel centre, rows top first; NaN where unlit
    int alphaWidth = 0, alphaHeight = 0;
    std::vector<float> alpha; ///< linear weights over the framebuffer, rows top first (empty: 1)
    int betaWidth = 0, betaHeight = 0;
    std::vector<float> beta;     ///< linear black lift (empty: 0)
    float contentGamma = 2.2f;   ///< how the canvas colours are meant to be seen
    float projectorGamma = 2.2f; ///< the projector's response when there is no table
    int lutSize = 0;
    std::vector<float> encodeLut; ///< RGB per entry: the signal for light i / (lutSize - 1)
};

/// Needs a current OpenGL 4.5 core context for its whole life.
class WarpBlendPass {
  public:
    WarpBlendPass();
    ~WarpBlendPass();
    WarpBlendPass(const WarpBlendPass&) = delete;
    WarpBlendPass& operator=(const WarpBlendPass&) = delete;

    /// Uploads a calibration (replacing the one before).
    void set(const PassCalibration& calibration);
    /// Binds an offscreen target of width x height for the tile's render (draw into it next).
    void begin(int width, int height);
    /// Draws the offscreen tile into the framebuffer that was bound before begin(), of
    /// targetWidth x targetHeight pixels, and leaves that framebuffer bound.
    void apply(int targetWidth, int targetHeight);

  private:
    unsigned program_ = 0, vao_ = 0;
    unsigned framebuffer_ = 0, tile_ = 0;
    unsigned map_ = 0, alpha_ = 0, beta_ = 0, lut_ = 0;
    int tileWidth_ = 0, tileHeight_ = 0, previous_ = 0;
    PassCalibration::Warp warp_ = PassCalibration::Warp::Identity;
    std::array<float, 9> homography_{};
    int mapSize_[2] = {0, 0};
    bool hasAlpha_ = false, hasBeta_ = false;
    float contentGamma_ = 2.2f, projectorGamma_ = 2.2f;
    int lutSize_ = 0;
};

} // namespace npr
