// readCanvasConfig.
#include "canvas/canvas_json.h"

#include "core/json_keys.h"

#include <nlohmann/json.hpp>

namespace npr {

void readCanvasConfig(const nlohmann::json& j, CanvasConfig& c, std::vector<std::string>& errors,
                      const std::string& where) {
    if (!j.is_object()) {
        errors.push_back(where + " must be an object");
        return;
    }
    reportUnknownKeys(j, where + ".", {"width", "height", "bufferScale", "seed", "lineSpacing"},
                      errors);
    auto dim = [&](const char* key, int& out) {
        if (!j.contains(key))
            return;
        if (j[key].is_number_unsigned() && j[key].get<uint64_t>() >= 1 &&
            j[key].get<uint64_t>() <= 65536)
            out = j[key].get<int>();
        else
            errors.push_back(where + "." + key + " must be an integer in 1..65536");
    };
    dim("width", c.width);
    dim("height", c.height);
    if (j.contains("bufferScale")) {
        const float v = j["bufferScale"].is_number() ? j["bufferScale"].get<float>() : -1.0f;
        if (v == 1.0f || v == 0.5f || v == 0.25f)
            c.bufferScale = v;
        else
            errors.push_back(where + ".bufferScale must be 1, 0.5 or 0.25");
    }
    if (j.contains("seed")) {
        if (j["seed"].is_number_unsigned())
            c.seed = j["seed"].get<uint64_t>();
        else
            errors.push_back(where + ".seed must be an unsigned integer");
    }
    if (j.contains("lineSpacing")) {
        if (j["lineSpacing"].is_number())
            c.lineSpacing = j["lineSpacing"].get<float>();
        else
            errors.push_back(where + ".lineSpacing must be a number of canvas pixels");
    }
    if (const std::string problem = validateCanvasConfig(c); !problem.empty())
        errors.push_back(where + ": " + problem);
}

} // namespace npr
