// Errors about outside input: they always name the file (or source) and the problem.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace npr {

/// Thrown when a file, message or config cannot be read. what() reads "<source>: <problem>".
class InputError : public std::runtime_error {
  public:
    InputError(std::string source, std::string problem)
        : std::runtime_error(source + ": " + problem), source_(std::move(source)),
          problem_(std::move(problem)) {}
    InputError(const std::filesystem::path& file, std::string problem)
        : InputError(file.string(), std::move(problem)) {}

    const std::string& source() const { return source_; }
    const std::string& problem() const { return problem_; }

  private:
    std::string source_;
    std::string problem_;
};

/// Throws one InputError listing every problem (configs and sessions report all at once);
/// does nothing when there are none.
inline void throwIfProblems(const std::filesystem::path& file,
                            const std::vector<std::string>& problems) {
    if (problems.empty())
        return;
    std::string all;
    for (const auto& p : problems)
        all += "\n  " + p;
    throw InputError(file, std::to_string(problems.size()) + " problem(s):" + all);
}

} // namespace npr
