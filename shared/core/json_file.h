// Reading a JSON file that names its format: the one place configs and key files are opened.
#pragma once

#include "core/error.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace npr {

/// The file's JSON object; InputError naming the file when it is missing, is not JSON, or
/// does not say `"format": format` (`what` names the kind of file in the message).
inline nlohmann::json readJsonFile(const std::filesystem::path& file, const std::string& format,
                                   const std::string& what) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(file, "no such " + what + " file");
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, false);
    if (doc.is_discarded())
        throw InputError(file, "not valid JSON");
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != format)
        throw InputError(file, "not an npr " + what + " (missing \"format\": \"" + format + "\")");
    return doc;
}

} // namespace npr
