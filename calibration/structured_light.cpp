// Gray code and phase shift: patterns, decoding, mapping.
#include "calibration/structured_light.h"

#include "core/error.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace npr::calib {

namespace {

constexpr double kPi = 3.14159265358979323846;

int bitsFor(int stripes) {
    int b = 0;
    while ((1 << b) < stripes)
        ++b;
    return std::max(b, 1);
}

uint32_t grayToBinary(uint32_t g) {
    for (uint32_t shift = 1; shift < 32; shift <<= 1)
        g ^= g >> shift;
    return g;
}

Image plain(int w, int h) {
    Image im;
    im.width = w, im.height = h, im.channels = 1;
    im.pixels.assign(size_t(w) * size_t(h), 0.0f);
    return im;
}

} // namespace

PatternSequence PatternSequence::make(int width, int height, int period, int shifts) {
    PatternSequence s;
    s.width = width, s.height = height, s.period = period, s.shifts = shifts;
    const int half = std::max(1, period / 2);
    s.bitsX = bitsFor((width + half - 1) / half);
    s.bitsY = bitsFor((height + half - 1) / half);
    return s;
}

std::string PatternSequence::name(int k) const {
    if (k == 0)
        return "white";
    if (k == 1)
        return "black";
    k -= 2;
    for (int axis = 0; axis < 2; ++axis) {
        const int bits = axis ? bitsY : bitsX;
        const char* a = axis ? "y" : "x";
        if (k < 2 * bits)
            return std::string("gray-") + a + "-" + std::to_string(k / 2) +
                   (k % 2 ? "-inverse" : "");
        k -= 2 * bits;
    }
    for (int axis = 0; axis < 2; ++axis) {
        if (k < shifts)
            return std::string("phase-") + (axis ? "y" : "x") + "-" + std::to_string(k);
        k -= shifts;
    }
    return "none";
}

Image PatternSequence::light(int k) const {
    Image im = plain(width, height);
    if (k == 0) {
        std::fill(im.pixels.begin(), im.pixels.end(), 1.0f);
        return im;
    }
    if (k == 1)
        return im;
    k -= 2;
    const int half = std::max(1, period / 2);
    for (int axis = 0; axis < 2; ++axis) {
        const int bits = axis ? bitsY : bitsX;
        if (k < 2 * bits) {
            const int bit = bits - 1 - k / 2; // coarse first
            const bool inverse = k % 2;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    const uint32_t stripe = uint32_t((axis ? y : x) / half);
                    const bool on = (((stripe ^ (stripe >> 1)) >> bit) & 1) != inverse;
                    im.pixels[size_t(y) * size_t(width) + size_t(x)] = on ? 1.0f : 0.0f;
                }
            return im;
        }
        k -= 2 * bits;
    }
    for (int axis = 0; axis < 2; ++axis) {
        if (k < shifts) {
            const double delta = 2 * kPi * k / shifts;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    const double pos = (axis ? y : x) + 0.5; // the pixel's centre
                    im.pixels[size_t(y) * size_t(width) + size_t(x)] =
                        float(0.5 + 0.5 * std::cos(2 * kPi * pos / period - delta));
                }
            return im;
        }
        k -= shifts;
    }
    return im;
}

Image PatternSequence::signal(int k, const Response& response) const {
    Image im = light(k);
    for (float& v : im.pixels)
        v = float(response.encode(v, 1));
    return im;
}

Decoded decodeCaptures(const PatternSequence& s, const std::vector<Image>& captures,
                       const DecodeOptions& o) {
    if (int(captures.size()) != s.count())
        throw InputError(std::string("captures"), std::to_string(captures.size()) +
                                                      " pictures, the sequence has " +
                                                      std::to_string(s.count()));
    const int w = captures[0].width, h = captures[0].height;
    std::vector<std::vector<float>> lum(captures.size());
    for (size_t k = 0; k < captures.size(); ++k) {
        const Image& c = captures[k];
        if (c.width != w || c.height != h)
            throw InputError("capture " + std::to_string(k) + " (" + s.name(int(k)) + ")",
                             std::to_string(c.width) + "x" + std::to_string(c.height) +
                                 ", the first is " + std::to_string(w) + "x" + std::to_string(h));
        lum[k].resize(size_t(w) * size_t(h));
        for (size_t p = 0; p < lum[k].size(); ++p) {
            const float* px = &c.pixels[p * size_t(c.channels)];
            lum[k][p] =
                c.channels >= 3 ? 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2] : px[0];
        }
    }
    Decoded d;
    d.width = w, d.height = h;
    d.projector.assign(size_t(w) * size_t(h), glm::vec2(std::numeric_limits<float>::quiet_NaN()));
    const int half = std::max(1, s.period / 2);
    const size_t phaseStart = 2 + 2 * size_t(s.bitsX + s.bitsY);
    size_t valid = 0;
#pragma omp parallel for reduction(+ : valid) schedule(dynamic, 16)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * size_t(w) + size_t(x);
            if (lum[0][p] - lum[1][p] < o.minContrast)
                continue;
            float pos[2];
            bool ok = true;
            size_t k = 2;
            for (int axis = 0; axis < 2 && ok; ++axis) {
                const int bits = axis ? s.bitsY : s.bitsX;
                uint32_t gray = 0;
                for (int b = 0; b < bits; ++b, k += 2) {
                    const float on = lum[k][p], off = lum[k + 1][p];
                    gray = (gray << 1) | (on > off ? 1u : 0u);
                }
                const uint32_t stripe = grayToBinary(gray);
                // The phase within the period, then unwrapped by the stripe's centre.
                double sn = 0, cs = 0, amplitude = 0;
                for (int i = 0; i < s.shifts; ++i) {
                    const double v = lum[phaseStart + size_t(axis * s.shifts + i)][p];
                    const double delta = 2 * kPi * i / s.shifts;
                    sn += v * std::sin(delta), cs += v * std::cos(delta);
                }
                amplitude = 2 * std::sqrt(sn * sn + cs * cs) / s.shifts;
                if (amplitude < 0.25 * (lum[0][p] - lum[1][p]) * 0.5) {
                    ok = false;
                    break;
                }
                double theta = std::atan2(sn, cs);
                if (theta < 0)
                    theta += 2 * kPi;
                const double fine = theta / (2 * kPi) * s.period; // centre position mod period
                const double coarse = (stripe + 0.5) * half; // within a quarter period of the truth
                const double centre = fine + s.period * std::round((coarse - fine) / s.period);
                pos[axis] = float(centre); // pixel centres were at i + 0.5: continuous coordinates
                const int limit = axis ? s.height : s.width;
                if (centre < -1 || centre > limit + 1)
                    ok = false;
            }
            if (!ok)
                continue;
            d.projector[p] = {pos[0], pos[1]};
            ++valid;
        }
    d.valid = valid;
    return d;
}

namespace {

/// Per decoded camera pixel: where in the projector it looks, and where on the canvas it is.
std::vector<Correspondence> decodedCorrespondences(const Decoded& d,
                                                   const Homography& camToCanvas) {
    std::vector<Correspondence> all;
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x) {
            const glm::vec2 p = d.projector[size_t(y) * size_t(d.width) + size_t(x)];
            if (!std::isfinite(p.x))
                continue;
            all.push_back({glm::dvec2(p), camToCanvas.apply({x + 0.5, y + 0.5})});
        }
    return all;
}

/// Every n-th correspondence, n chosen for about 4000 of them.
std::vector<Correspondence> spreadSubset(const std::vector<Correspondence>& all) {
    std::vector<Correspondence> sample;
    const size_t stride = std::max<size_t>(1, all.size() / 4000);
    for (size_t i = 0; i < all.size(); i += stride)
        sample.push_back(all[i]);
    return sample;
}

/// The correspondences within 8 canvas pixels of the homography; the others are misdecoded.
std::vector<Correspondence> nearHomography(const std::vector<Correspondence>& all,
                                           const Homography& h) {
    std::vector<Correspondence> kept;
    for (const auto& c : all) {
        const glm::dvec2 r = c.to - h.apply(c.from);
        if (glm::length(r) > 8.0)
            continue; // a misdecoded pixel
        kept.push_back(c);
    }
    return kept;
}

/// The mesh's nodes over the projector, with the correspondences bucketed by their nearest
/// node, so each node looks only near itself.
struct NodeGrid {
    int width = 0, height = 0; ///< nodes
    double sx = 0, sy = 0;     ///< projector pixels from node to node
    std::vector<std::vector<uint32_t>> cells;
};

NodeGrid bucketByNode(const std::vector<Correspondence>& kept, int pw, int ph, int meshStep) {
    NodeGrid g;
    const int gw = std::max(2, pw / meshStep + 1), gh = std::max(2, ph / meshStep + 1);
    const double sx = double(pw) / (gw - 1), sy = double(ph) / (gh - 1);
    g.width = gw, g.height = gh, g.sx = sx, g.sy = sy;
    g.cells.resize(size_t(gw) * size_t(gh));
    for (size_t i = 0; i < kept.size(); ++i) {
        const int cx = std::clamp(int(std::lround(kept[i].from.x / sx)), 0, gw - 1),
                  cy = std::clamp(int(std::lround(kept[i].from.y / sy)), 0, gh - 1);
        g.cells[size_t(cy) * size_t(gw) + size_t(cx)].push_back(uint32_t(i));
    }
    return g;
}

double det3(const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

/// What the homography leaves at node (i, j): weighted least squares of r = a + B (p - node)
/// over a widening neighbourhood of cells; zero when no neighbourhood holds enough points.
glm::dvec2 localCorrection(const NodeGrid& g, const std::vector<Correspondence>& kept,
                           const std::vector<glm::dvec2>& residual, int i, int j) {
    const int gw = g.width, gh = g.height;
    const double sx = g.sx, sy = g.sy;
    const glm::dvec2 node(i * sx, j * sy);
    for (int radius = 1; radius <= 4; ++radius) {
        double s[3][3] = {}, tx[3] = {}, ty[3] = {};
        size_t n = 0;
        const double sigma = radius * std::max(sx, sy) * 0.75;
        for (int cy = std::max(0, j - radius); cy <= std::min(gh - 1, j + radius); ++cy)
            for (int cx = std::max(0, i - radius); cx <= std::min(gw - 1, i + radius); ++cx)
                for (uint32_t k : g.cells[size_t(cy) * size_t(gw) + size_t(cx)]) {
                    const glm::dvec2 dp = kept[k].from - node;
                    const double wgt = std::exp(-glm::dot(dp, dp) / (2 * sigma * sigma));
                    const double f[3] = {1, dp.x / sx, dp.y / sy};
                    for (int a = 0; a < 3; ++a) {
                        tx[a] += wgt * f[a] * residual[k].x, ty[a] += wgt * f[a] * residual[k].y;
                        for (int b = 0; b < 3; ++b)
                            s[a][b] += wgt * f[a] * f[b];
                    }
                    ++n;
                }
        if (n < 30)
            continue;
        // Solve the 3x3 normal equations (Cramer).
        const double det = det3(s);
        if (std::abs(det) < 1e-9 * std::pow(s[0][0], 3))
            continue;
        double ax[3][3], ay[3][3];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                ax[r][c] = c == 0 ? tx[r] : s[r][c], ay[r][c] = c == 0 ? ty[r] : s[r][c];
        return {det3(ax) / det, det3(ay) / det};
    }
    return glm::dvec2(0);
}

/// The root mean square distance from the mesh to the correspondences, canvas pixels.
double rmsResidual(const WarpMesh& mesh, const std::vector<Correspondence>& kept, int pw, int ph) {
    double sum = 0;
    for (const auto& c : kept) {
        const glm::vec2 got = mesh.sample({float(c.from.x / pw), float(c.from.y / ph)});
        const double e = glm::length(glm::dvec2(got) - c.to);
        sum += e * e;
    }
    return kept.empty() ? 0 : std::sqrt(sum / double(kept.size()));
}

} // namespace

ProjectorMapping mapProjector(const Decoded& d, const Homography& camToCanvas, int pw, int ph,
                              int meshStep) {
    const std::vector<Correspondence> all = decodedCorrespondences(d, camToCanvas);
    if (all.size() < 100)
        throw DegenerateError("only " + std::to_string(all.size()) +
                              " camera pixels decode: is the projector in the camera's view?");
    // RANSAC on a spread subset (it only needs to find the plane), then the full set refines.
    RansacOptions ro;
    ro.threshold = 3.0;
    const HomographyFit fit = fitHomographyRansac(spreadSubset(all), ro);
    ProjectorMapping m;
    m.correspondences = all.size();
    // What the homography cannot explain (lens distortion), fitted per node by a weighted
    // local linear regression of the residuals: unbiased for a smooth residual field, and it
    // extrapolates sensibly past the last decoded pixels.
    const std::vector<Correspondence> kept = nearHomography(all, fit.h);
    m.inliers = kept.size();
    m.global = refineHomography(fit.h, kept);
    std::vector<glm::dvec2> residual(kept.size());
    for (size_t i = 0; i < kept.size(); ++i)
        residual[i] = kept[i].to - m.global.apply(kept[i].from);
    const NodeGrid g = bucketByNode(kept, pw, ph, meshStep);
    const int gw = g.width, gh = g.height;
    m.mesh.width = gw, m.mesh.height = gh;
    m.mesh.interpolation = Interpolation::Cubic;
    m.mesh.nodes.resize(size_t(gw) * size_t(gh));
#pragma omp parallel for schedule(dynamic, 4)
    for (int j = 0; j < gh; ++j)
        for (int i = 0; i < gw; ++i) {
            const glm::dvec2 node(i * g.sx, j * g.sy);
            m.mesh.nodes[size_t(j) * size_t(gw) + size_t(i)] =
                glm::vec2(m.global.apply(node) + localCorrection(g, kept, residual, i, j));
        }
    m.rmsResidual = rmsResidual(m.mesh, kept, pw, ph);
    return m;
}

TileWarp regionWarp(const WarpMesh& canvasMesh, double x, double y, double width, double height) {
    WarpMesh m = canvasMesh;
    for (glm::vec2& n : m.nodes)
        n = {float((n.x - x) / width), float((n.y - y) / height)};
    return TileWarp::fromMesh(std::move(m));
}

} // namespace npr::calib
