// Point pairs from a JSON file (fiducials, touched targets): {"format": F, "points": [{A: [x, y],
// B: [x, y]}, ...]}, every problem reported at once naming the file.
#pragma once

#include "calibration/homography.h"
#include "core/error.h"
#include "core/json_file.h"

#include <string>
#include <vector>

namespace npr::calib {

inline std::vector<Correspondence> readPointPairs(const std::filesystem::path& file,
                                                  const std::string& format,
                                                  const std::string& what, const char* from,
                                                  const char* to) {
    const auto doc = readJsonFile(file, format, what);
    std::vector<Correspondence> points;
    std::vector<std::string> problems;
    if (!doc.contains("points") || !doc["points"].is_array())
        problems.push_back(std::string("points must be a list of {\"") + from + "\": [x, y], \"" +
                           to + "\": [x, y]}");
    else
        for (size_t i = 0; i < doc["points"].size(); ++i) {
            const auto& p = doc["points"][i];
            Correspondence c;
            for (auto [key, out] : {std::pair{from, &c.from}, std::pair{to, &c.to}}) {
                if (!p.is_object() || !p.contains(key) || !p[key].is_array() ||
                    p[key].size() != 2 || !p[key][0].is_number() || !p[key][1].is_number())
                    problems.push_back("points[" + std::to_string(i) + "]." + key +
                                       " must be [x, y]");
                else
                    *out = {p[key][0].get<double>(), p[key][1].get<double>()};
            }
            points.push_back(c);
        }
    throwIfProblems(file, problems);
    return points;
}

} // namespace npr::calib
