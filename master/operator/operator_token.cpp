// The status page's token file.
#include "operator/operator_token.h"

#include "core/error.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

namespace npr::op {

namespace fs = std::filesystem;

fs::path defaultTokenFile() {
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
        return fs::path(xdg) / "npr-wall" / "operator.token";
    const char* home = std::getenv("HOME");
    return fs::path(home && *home ? home : "/tmp") / ".config" / "npr-wall" / "operator.token";
}

namespace {

std::string newToken() {
    std::random_device random; // getrandom(2) on Linux
    static const char* hex = "0123456789abcdef";
    std::string token;
    for (int i = 0; i < 8; ++i) {
        const uint32_t v = random();
        for (int b = 0; b < 8; ++b)
            token.push_back(hex[(v >> (4 * b)) & 15]);
    }
    return token;
}

void writeToken(const fs::path& file, const std::string& token) {
    std::error_code ec;
    if (file.has_parent_path())
        fs::create_directories(file.parent_path(), ec);
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0)
        throw InputError(file, std::string("cannot write the status page's token: ") +
                                   std::strerror(errno));
    const std::string line = token + "\n";
    const bool ok = ::write(fd, line.data(), line.size()) == ssize_t(line.size());
    ::close(fd);
    if (!ok)
        throw InputError(file, "cannot write the status page's token");
}

} // namespace

std::string loadOrCreateToken(const fs::path& file, bool& created) {
    created = false;
    std::error_code ec;
    if (!fs::exists(file, ec)) {
        const std::string token = newToken();
        writeToken(file, token);
        created = true;
        return token;
    }
    std::ifstream in(file);
    std::string line;
    if (!in || !std::getline(in, line))
        throw InputError(file, "cannot read the status page's token (an empty file?)");
    const size_t first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
    const std::string token =
        first == std::string::npos ? std::string() : line.substr(first, last - first + 1);
    if (token.size() < 16)
        throw InputError(file, "the status page's token must be at least 16 characters on the "
                               "file's first line");
    for (const char c : token)
        if (static_cast<unsigned char>(c) <= ' ' || c == 127)
            throw InputError(file, "the status page's token holds a blank or control character");
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && (st.st_mode & 0077))
        throw InputError(file, "the status page's token is readable by others: chmod 600 it");
    return token;
}

bool tokenMatches(std::string_view given, std::string_view token) {
    unsigned char diff = given.size() == token.size() ? 0 : 1;
    for (size_t i = 0; i < given.size(); ++i)
        diff |=
            static_cast<unsigned char>(given[i] ^ token[i % (token.empty() ? 1 : token.size())]);
    return diff == 0 && !token.empty();
}

} // namespace npr::op
