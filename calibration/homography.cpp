// Homography estimation. Small dense linear algebra (9x9 symmetric eigenproblem, 8x8 normal
// equations) written out here: the sizes are fixed and tiny.
#include "calibration/homography.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace npr::calib {

glm::dvec2 Homography::apply(glm::dvec2 p) const {
    const double w = m[6] * p.x + m[7] * p.y + m[8];
    return {(m[0] * p.x + m[1] * p.y + m[2]) / w, (m[3] * p.x + m[4] * p.y + m[5]) / w};
}

Homography Homography::inverse() const {
    const auto& a = m;
    Homography r;
    r.m = {a[4] * a[8] - a[5] * a[7], a[2] * a[7] - a[1] * a[8], a[1] * a[5] - a[2] * a[4],
           a[5] * a[6] - a[3] * a[8], a[0] * a[8] - a[2] * a[6], a[2] * a[3] - a[0] * a[5],
           a[3] * a[7] - a[4] * a[6], a[1] * a[6] - a[0] * a[7], a[0] * a[4] - a[1] * a[3]};
    return r.normalised();
}

Homography Homography::operator*(const Homography& o) const {
    Homography r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k)
                s += m[size_t(i * 3 + k)] * o.m[size_t(k * 3 + j)];
            r.m[size_t(i * 3 + j)] = s;
        }
    return r.normalised();
}

Homography Homography::normalised() const {
    Homography r = *this;
    double s = m[8];
    if (std::abs(s) < 1e-12) {
        s = 0;
        for (double v : m)
            s = std::max(s, std::abs(v));
    }
    if (s != 0)
        for (double& v : r.m)
            v /= s;
    return r;
}

Homography Homography::scaleOffset(double sx, double sy, double ox, double oy) {
    Homography r;
    r.m = {sx, 0, ox, 0, sy, oy, 0, 0, 1};
    return r;
}

namespace {

/// Hartley's normalisation: centroid to the origin, mean distance sqrt(2).
Homography normalisingTransform(std::span<const glm::dvec2> p) {
    glm::dvec2 c(0);
    for (const auto& q : p)
        c += q;
    c /= double(p.size());
    double d = 0;
    for (const auto& q : p)
        d += glm::length(q - c);
    d /= double(p.size());
    const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
    return Homography::scaleOffset(s, s, -s * c.x, -s * c.y);
}

/// True when the points lie (nearly) on one line, relative to their spread.
bool collinear(std::span<const glm::dvec2> p) {
    glm::dvec2 c(0);
    for (const auto& q : p)
        c += q;
    c /= double(p.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& q : p) {
        const glm::dvec2 d = q - c;
        sxx += d.x * d.x, sxy += d.x * d.y, syy += d.y * d.y;
    }
    const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
    if (tr <= 0)
        return true;
    const double small = tr / 2 - std::sqrt(std::max(0.0, tr * tr / 4 - det));
    return small < 1e-10 * tr;
}

/// Eigen decomposition of a symmetric n x n matrix by cyclic Jacobi rotations; the
/// eigenvalues land on a's diagonal, the eigenvectors in v's columns.
template <int N> void jacobiEigen(std::array<double, N * N>& a, std::array<double, N * N>& v) {
    v.fill(0);
    for (int i = 0; i < N; ++i)
        v[size_t(i * N + i)] = 1;
    for (int sweep = 0; sweep < 60; ++sweep) {
        double off = 0;
        for (int p = 0; p < N; ++p)
            for (int q = p + 1; q < N; ++q)
                off += a[size_t(p * N + q)] * a[size_t(p * N + q)];
        if (off < 1e-30)
            break;
        for (int p = 0; p < N; ++p)
            for (int q = p + 1; q < N; ++q) {
                const double apq = a[size_t(p * N + q)];
                if (std::abs(apq) < 1e-300)
                    continue;
                const double theta = (a[size_t(q * N + q)] - a[size_t(p * N + p)]) / (2 * apq);
                const double t =
                    (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < N; ++k) { // rows/columns p and q of a
                    const double akp = a[size_t(k * N + p)], akq = a[size_t(k * N + q)];
                    a[size_t(k * N + p)] = c * akp - s * akq;
                    a[size_t(k * N + q)] = s * akp + c * akq;
                }
                for (int k = 0; k < N; ++k) {
                    const double apk = a[size_t(p * N + k)], aqk = a[size_t(q * N + k)];
                    a[size_t(p * N + k)] = c * apk - s * aqk;
                    a[size_t(q * N + k)] = s * apk + c * aqk;
                }
                for (int k = 0; k < N; ++k) {
                    const double vkp = v[size_t(k * N + p)], vkq = v[size_t(k * N + q)];
                    v[size_t(k * N + p)] = c * vkp - s * vkq;
                    v[size_t(k * N + q)] = s * vkp + c * vkq;
                }
            }
    }
}

/// Solves the n x n system a x = b (Gaussian elimination, partial pivoting); false if singular.
template <int N> bool solve(std::array<double, N * N> a, std::array<double, N>& b) {
    for (int col = 0; col < N; ++col) {
        int pivot = col;
        for (int r = col + 1; r < N; ++r)
            if (std::abs(a[size_t(r * N + col)]) > std::abs(a[size_t(pivot * N + col)]))
                pivot = r;
        if (std::abs(a[size_t(pivot * N + col)]) < 1e-300)
            return false;
        if (pivot != col) {
            for (int k = 0; k < N; ++k)
                std::swap(a[size_t(col * N + k)], a[size_t(pivot * N + k)]);
            std::swap(b[size_t(col)], b[size_t(pivot)]);
        }
        for (int r = col + 1; r < N; ++r) {
            const double f = a[size_t(r * N + col)] / a[size_t(col * N + col)];
            for (int k = col; k < N; ++k)
                a[size_t(r * N + k)] -= f * a[size_t(col * N + k)];
            b[size_t(r)] -= f * b[size_t(col)];
        }
    }
    for (int r = N - 1; r >= 0; --r) {
        double s = b[size_t(r)];
        for (int k = r + 1; k < N; ++k)
            s -= a[size_t(r * N + k)] * b[size_t(k)];
        b[size_t(r)] = s / a[size_t(r * N + r)];
    }
    return true;
}

Homography dlt(std::span<const Correspondence> points, std::span<const size_t> use) {
    std::vector<glm::dvec2> from, to;
    for (size_t i : use)
        from.push_back(points[i].from), to.push_back(points[i].to);
    if (from.size() < 4)
        throw DegenerateError("a homography needs at least 4 point pairs, got " +
                              std::to_string(from.size()));
    if (collinear(from))
        throw DegenerateError(
            "the source points lie on one line: they do not determine a homography");
    if (collinear(to))
        throw DegenerateError(
            "the target points lie on one line: they do not determine a homography");
    const Homography t1 = normalisingTransform(from), t2 = normalisingTransform(to);
    std::array<double, 81> ata{};
    for (size_t i = 0; i < from.size(); ++i) {
        const glm::dvec2 p = t1.apply(from[i]), q = t2.apply(to[i]);
        const double r1[9] = {-p.x, -p.y, -1, 0, 0, 0, q.x * p.x, q.x * p.y, q.x};
        const double r2[9] = {0, 0, 0, -p.x, -p.y, -1, q.y * p.x, q.y * p.y, q.y};
        for (int a = 0; a < 9; ++a)
            for (int b = 0; b < 9; ++b)
                ata[size_t(a * 9 + b)] += r1[a] * r1[b] + r2[a] * r2[b];
    }
    std::array<double, 81> v{};
    jacobiEigen<9>(ata, v);
    int smallest = 0, second = -1;
    for (int i = 1; i < 9; ++i)
        if (ata[size_t(i * 10)] < ata[size_t(smallest * 10)])
            smallest = i;
    double largest = 0;
    for (int i = 0; i < 9; ++i) {
        largest = std::max(largest, ata[size_t(i * 10)]);
        if (i != smallest && (second < 0 || ata[size_t(i * 10)] < ata[size_t(second * 10)]))
            second = i;
    }
    // A second (near) null vector: the points allow more than one homography (for example
    // three of four points on a line).
    if (ata[size_t(second * 10)] < 1e-12 * largest)
        throw DegenerateError(
            "the points do not determine a homography (three of them on a line?)");
    Homography hn;
    for (int k = 0; k < 9; ++k)
        hn.m[size_t(k)] = v[size_t(k * 9 + smallest)];
    const Homography h = t2.inverse() * hn * t1;
    for (double x : h.m)
        if (!std::isfinite(x))
            throw DegenerateError("the points do not determine a homography");
    const auto& m = h.m;
    if (std::abs(m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                 m[2] * (m[3] * m[7] - m[4] * m[6])) < 1e-14)
        throw DegenerateError("the points give a singular homography");
    return h;
}

} // namespace

Homography fitHomographyDlt(std::span<const Correspondence> points) {
    std::vector<size_t> all(points.size());
    for (size_t i = 0; i < all.size(); ++i)
        all[i] = i;
    return dlt(points, all);
}

void reprojectionError(const Homography& h, std::span<const Correspondence> points, double& rms,
                       double& max) {
    double sum = 0;
    max = 0;
    for (const auto& c : points) {
        const double e = glm::length(h.apply(c.from) - c.to);
        sum += e * e;
        max = std::max(max, e);
    }
    rms = points.empty() ? 0 : std::sqrt(sum / double(points.size()));
}

Homography refineHomography(const Homography& h0, std::span<const Correspondence> points,
                            std::span<const uint8_t> use) {
    // In normalised coordinates, so the damping means the same for pixels and unit squares.
    std::vector<glm::dvec2> from, to;
    for (size_t i = 0; i < points.size(); ++i)
        if (use.empty() || use[i])
            from.push_back(points[i].from), to.push_back(points[i].to);
    if (from.size() < 4)
        return h0;
    const Homography t1 = normalisingTransform(from), t2 = normalisingTransform(to);
    for (auto& p : from)
        p = t1.apply(p);
    for (auto& q : to)
        q = t2.apply(q);
    Homography h = (t2 * h0 * t1.inverse()).normalised();
    if (std::abs(h.m[8]) < 1e-9)
        return h0;
    const auto cost = [&](const Homography& g) {
        double s = 0;
        for (size_t i = 0; i < from.size(); ++i) {
            const glm::dvec2 d = g.apply(from[i]) - to[i];
            s += glm::dot(d, d);
        }
        return s;
    };
    double lambda = 1e-3, current = cost(h);
    for (int iteration = 0; iteration < 50; ++iteration) {
        std::array<double, 64> jtj{};
        std::array<double, 8> jtr{};
        for (size_t i = 0; i < from.size(); ++i) {
            const double x = from[i].x, y = from[i].y;
            const auto& m = h.m;
            const double w = m[6] * x + m[7] * y + 1;
            const double u = (m[0] * x + m[1] * y + m[2]) / w, v = (m[3] * x + m[4] * y + m[5]) / w;
            const double ju[8] = {x / w, y / w, 1 / w, 0, 0, 0, -u * x / w, -u * y / w};
            const double jv[8] = {0, 0, 0, x / w, y / w, 1 / w, -v * x / w, -v * y / w};
            const double ru = u - to[i].x, rv = v - to[i].y;
            for (int a = 0; a < 8; ++a) {
                jtr[size_t(a)] += ju[a] * ru + jv[a] * rv;
                for (int b = 0; b < 8; ++b)
                    jtj[size_t(a * 8 + b)] += ju[a] * ju[b] + jv[a] * jv[b];
            }
        }
        bool improved = false;
        for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
            auto a = jtj;
            for (int k = 0; k < 8; ++k)
                a[size_t(k * 9)] *= 1 + lambda;
            std::array<double, 8> step = jtr;
            if (!solve<8>(a, step)) {
                lambda *= 10;
                continue;
            }
            Homography candidate = h;
            for (int k = 0; k < 8; ++k)
                candidate.m[size_t(k)] -= step[size_t(k)];
            const double c = cost(candidate);
            if (c < current) {
                const double gain = current - c;
                h = candidate, current = c, improved = true;
                lambda = std::max(lambda / 10, 1e-12);
                if (gain < 1e-16 * (1 + current))
                    iteration = 50;
            } else {
                lambda *= 10;
            }
        }
        if (!improved)
            break;
    }
    return (t2.inverse() * h * t1).normalised();
}

HomographyFit fitHomographyRansac(std::span<const Correspondence> points, const RansacOptions& o) {
    if (points.size() < 4)
        throw DegenerateError("a homography needs at least 4 point pairs, got " +
                              std::to_string(points.size()));
    std::mt19937_64 rng(o.seed);
    std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
    const double t2 = o.threshold * o.threshold;
    std::vector<uint8_t> best, mask(points.size());
    size_t bestCount = 0;
    int needed = o.maxIterations;
    const auto score = [&](const Homography& h, std::vector<uint8_t>& m) {
        size_t n = 0;
        for (size_t i = 0; i < points.size(); ++i) {
            const glm::dvec2 d = h.apply(points[i].from) - points[i].to;
            m[i] = std::isfinite(d.x) && std::isfinite(d.y) && glm::dot(d, d) <= t2;
            n += m[i];
        }
        return n;
    };
    if (points.size() == 4) {
        best.assign(4, 1), bestCount = 4;
    } else {
        for (int it = 0; it < needed; ++it) {
            std::array<size_t, 4> s{};
            for (int k = 0; k < 4; ++k) {
                bool fresh;
                do {
                    s[size_t(k)] = pick(rng);
                    fresh = std::find(s.begin(), s.begin() + k, s[size_t(k)]) == s.begin() + k;
                } while (!fresh);
            }
            Homography h;
            try {
                h = dlt(points, s);
            } catch (const DegenerateError&) {
                continue;
            }
            const size_t n = score(h, mask);
            if (n > bestCount) {
                bestCount = n, best = mask;
                const double ratio = double(n) / double(points.size());
                const double p4 = std::pow(ratio, 4);
                if (p4 >= 1)
                    break;
                needed = std::min(o.maxIterations,
                                  int(std::ceil(std::log(1 - o.confidence) / std::log(1 - p4))));
            }
        }
    }
    if (bestCount < 4)
        throw DegenerateError("no four of the " + std::to_string(points.size()) +
                              " point pairs agree on a homography");
    std::vector<size_t> in;
    for (size_t i = 0; i < points.size(); ++i)
        if (best[i])
            in.push_back(i);
    HomographyFit fit;
    fit.h = refineHomography(dlt(points, in), points, best);
    // The refined map may take in a few more points (or let some go): score once more.
    fit.inlier.assign(points.size(), 0);
    fit.inliers = score(fit.h, fit.inlier);
    if (fit.inliers < 4)
        fit.inlier = best, fit.inliers = bestCount;
    std::vector<Correspondence> inliers;
    for (size_t i = 0; i < points.size(); ++i)
        if (fit.inlier[i])
            inliers.push_back(points[i]);
    reprojectionError(fit.h, inliers, fit.rmsError, fit.maxError);
    return fit;
}

} // namespace npr::calib
