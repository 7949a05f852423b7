// Building GL shader programs: compile, link, and a GlError with the driver's log on failure.
#pragma once

#include <initializer_list>
#include <string>
#include <utility>

namespace npr {

/// (shader type, source) pairs -> a linked program id. Throws GlError naming `what`.
unsigned buildProgram(const std::string& what,
                      std::initializer_list<std::pair<unsigned, std::string>> stages);

} // namespace npr
