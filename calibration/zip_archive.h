// Zip containers through libzip: an MPCDI file is one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace npr::calib {

/// A zip archive read from memory. Throws InputError naming `source` when the bytes are not
/// a zip archive.
class ZipReader {
  public:
    ZipReader(std::vector<uint8_t> bytes, std::string source);
    ~ZipReader();
    ZipReader(const ZipReader&) = delete;
    ZipReader& operator=(const ZipReader&) = delete;

    const std::vector<std::string>& names() const { return names_; }
    bool contains(const std::string& name) const;
    /// A member's bytes; InputError when it is missing, larger than `maxBytes` or damaged.
    std::vector<uint8_t> read(const std::string& name, size_t maxBytes = size_t(256) << 20) const;

  private:
    std::vector<uint8_t> bytes_;
    std::string source_;
    void* archive_ = nullptr;
    std::vector<std::string> names_;
};

/// Collects members, then writes the archive to a temporary file beside `file` and renames it
/// over (a crash never leaves half an archive). Throws InputError naming the file.
class ZipWriter {
  public:
    void add(const std::string& name, std::vector<uint8_t> bytes);
    void write(const std::filesystem::path& file) const;

  private:
    std::vector<std::pair<std::string, std::vector<uint8_t>>> members_;
};

/// The whole file; InputError naming it when it cannot be read.
std::vector<uint8_t> readFileBytes(const std::filesystem::path& file, size_t maxBytes = size_t(1)
                                                                                        << 30);

} // namespace npr::calib
