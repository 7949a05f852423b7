// Unknown keys are problems: a typo in a config, session or document ("colour" for "color",
// "into" on an op that has no such field) must be reported with the others, never ignored.
#pragma once

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace npr {

/// Adds "<where><key> is not a setting (known: a, b, c)" to `problems` for every key of
/// `object` that is not in `known`. `where` is the path with its trailing dot ("wall.",
/// "events[3]."), empty at the top. Does nothing when `object` is not an object.
inline void reportUnknownKeys(const nlohmann::json& object, const std::string& where,
                              std::initializer_list<std::string_view> known,
                              std::vector<std::string>& problems) {
    if (!object.is_object())
        return;
    for (auto it = object.begin(); it != object.end(); ++it) {
        bool found = false;
        for (std::string_view k : known)
            found = found || it.key() == k;
        if (found)
            continue;
        std::string list;
        for (std::string_view k : known)
            list += (list.empty() ? "" : ", ") + std::string(k);
        problems.push_back(where + it.key() + " is not a setting (known: " + list + ")");
    }
}

} // namespace npr
