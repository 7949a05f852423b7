// The status page's API without the HTTP around it: the request bodies and paths it accepts
// (every decoder of outside bytes is fuzzed: tests/fuzz/fuzz_operator_body.cpp) and the
// Prometheus text made from the status.
#pragma once

#include "operator/operator_board.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

namespace npr::op {

/// Request bodies are small JSON objects; larger ones are refused before they are read.
inline constexpr size_t kMaxBody = 16 * 1024;

/// A tile in a path: its id (0..1023) or "all" (kAllTiles when `allowAll`).
bool parseTile(std::string_view text, bool allowAll, int& tile, std::string& error);
/// The body of a request that changes something, into `request` (its action and tile set):
/// Pattern needs {"pattern": "grid" | "white" | "ramps" | "gray:N" | "off"}, Clear needs
/// {"confirm": true} and takes "history"; the others take an empty body or {}. Unknown keys
/// are refused, so a misspelt one does not silently do the default.
bool parseBody(std::string_view body, Request& request, std::string& error);

/// The status (OperatorBoard::publish's) as Prometheus text: `# HELP` and `# TYPE` lines,
/// names starting with npr_.
std::string metricsText(const nlohmann::json& status);

} // namespace npr::op
