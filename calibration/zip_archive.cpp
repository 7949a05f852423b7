// libzip wrappers.
#include "calibration/zip_archive.h"

#include "core/error.h"

#include <zip.h>

#include <fstream>

namespace npr::calib {

ZipReader::ZipReader(std::vector<uint8_t> bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
    zip_error_t error;
    zip_error_init(&error);
    zip_source_t* src = zip_source_buffer_create(bytes_.data(), bytes_.size(), 0, &error);
    if (!src) {
        const std::string why = zip_error_strerror(&error);
        zip_error_fini(&error);
        throw InputError(source_, "cannot read as a zip archive: " + why);
    }
    zip_t* archive = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &error);
    if (!archive) {
        const std::string why = zip_error_strerror(&error);
        zip_source_free(src);
        zip_error_fini(&error);
        throw InputError(source_, "not a zip archive (an MPCDI file is one): " + why);
    }
    zip_error_fini(&error);
    archive_ = archive;
    const zip_int64_t n = zip_get_num_entries(archive, 0);
    for (zip_int64_t i = 0; i < n; ++i)
        if (const char* name = zip_get_name(archive, zip_uint64_t(i), 0))
            names_.emplace_back(name);
}

ZipReader::~ZipReader() {
    if (archive_)
        zip_discard(static_cast<zip_t*>(archive_));
}

bool ZipReader::contains(const std::string& name) const {
    for (const auto& n : names_)
        if (n == name)
            return true;
    return false;
}

std::vector<uint8_t> ZipReader::read(const std::string& name, size_t maxBytes) const {
    auto* archive = static_cast<zip_t*>(archive_);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat(archive, name.c_str(), 0, &st) != 0)
        throw InputError(source_, "has no member \"" + name + "\"");
    if (!(st.valid & ZIP_STAT_SIZE) || st.size > maxBytes)
        throw InputError(source_, "member \"" + name + "\" is larger than allowed");
    zip_file_t* f = zip_fopen(archive, name.c_str(), 0);
    if (!f)
        throw InputError(source_, "cannot open member \"" + name + "\": " + zip_strerror(archive));
    std::vector<uint8_t> out(size_t(st.size));
    const zip_int64_t got = zip_fread(f, out.data(), out.size());
    std::string why = got < 0 ? zip_file_strerror(f) : "";
    // A member whose bytes do not match its recorded CRC shows up at the end of the read.
    uint8_t extra;
    if (got == zip_int64_t(out.size()) && zip_fread(f, &extra, 1) < 0)
        why = zip_file_strerror(f);
    zip_fclose(f);
    if (!why.empty())
        throw InputError(source_, "member \"" + name + "\" is damaged: " + why);
    if (got != zip_int64_t(out.size()))
        throw InputError(source_, "member \"" + name + "\" is truncated");
    return out;
}

void ZipWriter::add(const std::string& name, std::vector<uint8_t> bytes) {
    members_.emplace_back(name, std::move(bytes));
}

void ZipWriter::write(const std::filesystem::path& file) const {
    const std::filesystem::path tmp = file.string() + ".partial";
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    int code = 0;
    zip_t* archive = zip_open(tmp.string().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
    if (!archive) {
        zip_error_t error;
        zip_error_init_with_code(&error, code);
        const std::string why = zip_error_strerror(&error);
        zip_error_fini(&error);
        throw InputError(file, "cannot create: " + why);
    }
    for (const auto& [name, bytes] : members_) {
        zip_source_t* src = zip_source_buffer(archive, bytes.data(), bytes.size(), 0);
        if (!src ||
            zip_file_add(archive, name.c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
            if (src)
                zip_source_free(src);
            const std::string why = zip_strerror(archive);
            zip_discard(archive);
            throw InputError(file, "cannot add \"" + name + "\": " + why);
        }
    }
    if (zip_close(archive) != 0) {
        const std::string why = zip_strerror(archive);
        zip_discard(archive);
        std::filesystem::remove(tmp, ec);
        throw InputError(file, "cannot write: " + why);
    }
    std::filesystem::rename(tmp, file, ec);
    if (ec)
        throw InputError(file, "cannot replace: " + ec.message());
}

std::vector<uint8_t> readFileBytes(const std::filesystem::path& file, size_t maxBytes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(file, "no such file");
    const auto size = std::filesystem::file_size(file, ec);
    if (ec || size > maxBytes)
        throw InputError(file, "cannot read (too large or unreadable)");
    std::ifstream in(file, std::ios::binary);
    std::vector<uint8_t> out(size);
    if (!in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size)))
        throw InputError(file, "cannot read");
    return out;
}

} // namespace npr::calib
