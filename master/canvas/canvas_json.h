// The "canvas" object of sessions and configs: size, buffer scale, seed; validated.
#pragma once

#include "canvas/canvas.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace npr {

/// Reads the fields present over `config`, adding every problem to `errors` as "where.key ...".
void readCanvasConfig(const nlohmann::json& j, CanvasConfig& config,
                      std::vector<std::string>& errors, const std::string& where = "canvas");

} // namespace npr
