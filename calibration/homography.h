// Plane-to-plane homographies from point correspondences: normalised DLT, RANSAC against
// outliers, and a Levenberg-Marquardt refinement of the reprojection error.
#pragma once

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace npr::calib {

/// A 3x3 projective map, row-major: (x, y) -> ((m0 x + m1 y + m2) / w, (m3 x + m4 y + m5) / w)
/// with w = m6 x + m7 y + m8.
struct Homography {
    std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};

    glm::dvec2 apply(glm::dvec2 p) const;
    Homography inverse() const;
    Homography operator*(const Homography& o) const; ///< (a * b).apply(p) == a.apply(b.apply(p))
    /// Scaled so that m8 == 1 (or the largest entry is 1 when m8 is near 0).
    Homography normalised() const;
    static Homography scaleOffset(double sx, double sy, double ox, double oy); ///< p * s + o
};

struct Correspondence {
    glm::dvec2 from, to;
};

struct HomographyFit {
    Homography h;
    std::vector<uint8_t> inlier; ///< per correspondence
    size_t inliers = 0;
    double rmsError = 0, maxError = 0; ///< reprojection error over the inliers, in `to` units
};

/// Thrown for correspondences that do not determine a homography (fewer than four, or the
/// points of either side on one line); what() says which.
struct DegenerateError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Normalised DLT (Hartley): least squares over all points. Throws DegenerateError.
Homography fitHomographyDlt(std::span<const Correspondence> points);

/// Refines h by Levenberg-Marquardt on the squared reprojection error of the points marked
/// (all when `use` is empty).
Homography refineHomography(const Homography& h, std::span<const Correspondence> points,
                            std::span<const uint8_t> use = {});

struct RansacOptions {
    double threshold = 2.0; ///< inlier reprojection error, `to` units
    int maxIterations = 2000;
    double confidence = 0.999;
    uint64_t seed = 1; ///< deterministic: the same points give the same fit
};
/// RANSAC over minimal four-point samples, then DLT on the inliers and refinement.
/// Throws DegenerateError when no sample gives a homography or too few points agree.
HomographyFit fitHomographyRansac(std::span<const Correspondence> points,
                                  const RansacOptions& options = {});

/// Reprojection errors of h over the points.
void reprojectionError(const Homography& h, std::span<const Correspondence> points, double& rms,
                       double& max);

} // namespace npr::calib
