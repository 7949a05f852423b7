// The status page's token: a bare secret on one line of a file only its user can read. Every
// request to the API must carry it (Authorization: Bearer TOKEN).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace npr::op {

/// $XDG_CONFIG_HOME/npr-wall/operator.token, else ~/.config/npr-wall/operator.token.
std::filesystem::path defaultTokenFile();

/// The token in `file` (its first line, without surrounding blanks). Without the file a new
/// random one is written there (mode 0600, its folder created) and `created` is set.
/// InputError naming the file when it cannot be read or written, or holds no usable token
/// (shorter than 16 characters, or blanks or control characters inside).
std::string loadOrCreateToken(const std::filesystem::path& file, bool& created);

/// Compares in time independent of where they differ.
bool tokenMatches(std::string_view given, std::string_view token);

} // namespace npr::op
