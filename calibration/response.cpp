// Projector response curves.
#include "calibration/response.h"

#include "core/error.h"
#include "core/json_file.h"

#include <algorithm>
#include <cmath>

namespace npr::calib {

Response Response::gamma(double g) {
    Response r;
    r.gamma_ = g;
    return r;
}

Response Response::table(std::array<std::vector<double>, 3> light, const std::string& source) {
    static const char* names[3] = {"red", "green", "blue"};
    std::vector<std::string> problems;
    for (int c = 0; c < 3; ++c) {
        auto& t = light[size_t(c)];
        if (t.size() < 2) {
            problems.push_back(std::string(names[c]) +
                               ": a response table needs at least 2 entries");
            continue;
        }
        bool finite = std::all_of(t.begin(), t.end(), [](double v) { return std::isfinite(v); });
        if (!finite) {
            problems.push_back(std::string(names[c]) +
                               ": holds a value that is not a finite number");
            continue;
        }
        for (size_t i = 1; i < t.size(); ++i)
            if (!(t[i] > t[i - 1])) {
                problems.push_back(std::string(names[c]) +
                                   ": light must increase with the signal (entry " +
                                   std::to_string(i) + ")");
                break;
            }
        if (t.back() <= 0)
            continue;
        const double lo = t.front(), hi = t.back();
        for (double& v : t)
            v = (v - lo) / (hi - lo); // black is the black level's job (beta)
    }
    throwIfProblems(source, problems);
    Response r;
    r.table_ = std::move(light);
    return r;
}

Response Response::load(const std::filesystem::path& file) {
    const auto doc = readJsonFile(file, "npr-response", "projector response");
    std::array<std::vector<double>, 3> t;
    const auto list = [&](const char* key, std::vector<double>& out) {
        if (!doc.contains(key))
            return false;
        if (!doc[key].is_array())
            throw InputError(file, std::string(key) + " must be a list of numbers");
        for (const auto& v : doc[key]) {
            if (!v.is_number())
                throw InputError(file, std::string(key) + " must be a list of numbers");
            out.push_back(v.get<double>());
        }
        return true;
    };
    if (list("gray", t[0]))
        t[1] = t[2] = t[0];
    else if (!list("red", t[0]) || !list("green", t[1]) || !list("blue", t[2]))
        throw InputError(file, "needs \"gray\" or all of \"red\", \"green\" and \"blue\"");
    return table(std::move(t), file.string());
}

double Response::decode(double s, int c) const {
    s = std::clamp(s, 0.0, 1.0);
    if (isGamma())
        return std::pow(s, gamma_);
    const auto& t = table_[size_t(c)];
    const double x = s * double(t.size() - 1);
    const size_t i = std::min(size_t(x), t.size() - 2);
    const double f = x - double(i);
    return t[i] + f * (t[i + 1] - t[i]);
}

double Response::encode(double light, int c) const {
    light = std::clamp(light, 0.0, 1.0);
    if (isGamma())
        return std::pow(light, 1.0 / gamma_);
    const auto& t = table_[size_t(c)];
    const size_t i = size_t(std::upper_bound(t.begin(), t.end(), light) - t.begin());
    if (i == 0)
        return 0;
    if (i >= t.size())
        return 1;
    const double f = (light - t[i - 1]) / (t[i] - t[i - 1]);
    return (double(i - 1) + f) / double(t.size() - 1);
}

std::array<std::vector<float>, 3> Response::encodeTable(int n) const {
    std::array<std::vector<float>, 3> out;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i)
            out[size_t(c)].push_back(float(encode(double(i) / double(n - 1), c)));
    return out;
}

std::array<std::vector<float>, 3> Response::decodeTable(int n) const {
    std::array<std::vector<float>, 3> out;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i)
            out[size_t(c)].push_back(float(decode(double(i) / double(n - 1), c)));
    return out;
}

} // namespace npr::calib
