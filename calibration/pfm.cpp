// PFM reading and writing.
#include "calibration/pfm.h"

#include "core/error.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace npr::calib {

namespace {

bool space(uint8_t c) {
    return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

} // namespace

FloatMap readPfm(std::span<const uint8_t> bytes, const std::string& source, RowOrder order,
                 size_t maxValues) {
    size_t at = 0;
    const auto token = [&](const char* what) {
        while (at < bytes.size() && space(bytes[at]))
            ++at;
        const size_t begin = at;
        while (at < bytes.size() && !space(bytes[at]) && at - begin < 32)
            ++at;
        if (at == begin)
            throw InputError(source, std::string("PFM header ends before its ") + what);
        return std::string(reinterpret_cast<const char*>(bytes.data() + begin), at - begin);
    };
    const std::string magic = token("magic number");
    FloatMap m;
    if (magic == "PF")
        m.channels = 3;
    else if (magic == "Pf")
        m.channels = 1;
    else
        throw InputError(source, "not a PFM file (starts with \"" + magic.substr(0, 8) +
                                     "\", expected PF or Pf)");
    const auto integer = [&](const char* what) {
        const std::string t = token(what);
        if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos ||
            t == "0")
            throw InputError(source, std::string("PFM ") + what + " \"" + t +
                                         "\" is not a positive integer");
        return std::stoi(t);
    };
    m.width = integer("width");
    m.height = integer("height");
    const std::string scaleText = token("scale");
    char* end = nullptr;
    const double scale = std::strtod(scaleText.c_str(), &end);
    if (end != scaleText.c_str() + scaleText.size() || !std::isfinite(scale) || scale == 0)
        throw InputError(source, "PFM scale \"" + scaleText + "\" is not a non-zero number");
    if (at >= bytes.size() || !space(bytes[at]))
        throw InputError(source, "PFM header does not end with a whitespace");
    ++at; // exactly one whitespace character before the samples
    const size_t count = size_t(m.width) * size_t(m.height) * size_t(m.channels);
    if (count > maxValues)
        throw InputError(source, "PFM of " + std::to_string(m.width) + "x" +
                                     std::to_string(m.height) + " is larger than allowed");
    const size_t need = count * 4;
    if (bytes.size() - at < need)
        throw InputError(source, "PFM truncated: " + std::to_string(m.width) + "x" +
                                     std::to_string(m.height) + "x" + std::to_string(m.channels) +
                                     " floats need " + std::to_string(need) + " bytes, " +
                                     std::to_string(bytes.size() - at) + " follow the header");
    const bool little = scale < 0;
    m.values.resize(count);
    const size_t rowValues = size_t(m.width) * size_t(m.channels);
    for (int fileRow = 0; fileRow < m.height; ++fileRow) {
        const int row = order == RowOrder::BottomToTop ? m.height - 1 - fileRow : fileRow;
        const uint8_t* src = bytes.data() + at + size_t(fileRow) * rowValues * 4;
        float* dst = m.values.data() + size_t(row) * rowValues;
        for (size_t k = 0; k < rowValues; ++k) {
            uint32_t u;
            std::memcpy(&u, src + k * 4, 4);
            if ((std::endian::native == std::endian::little) != little)
                u = __builtin_bswap32(u);
            std::memcpy(dst + k, &u, 4);
        }
    }
    return m;
}

std::vector<uint8_t> writePfm(const FloatMap& m, RowOrder order) {
    const std::string header = std::string(m.channels == 1 ? "Pf" : "PF") + "\n" +
                               std::to_string(m.width) + " " + std::to_string(m.height) +
                               "\n-1.0\n";
    std::vector<uint8_t> out(header.begin(), header.end());
    const size_t rowValues = size_t(m.width) * size_t(m.channels);
    out.resize(header.size() + rowValues * size_t(m.height) * 4);
    for (int fileRow = 0; fileRow < m.height; ++fileRow) {
        const int row = order == RowOrder::BottomToTop ? m.height - 1 - fileRow : fileRow;
        uint8_t* dst = out.data() + header.size() + size_t(fileRow) * rowValues * 4;
        for (size_t k = 0; k < rowValues; ++k) {
            uint32_t u;
            std::memcpy(&u, m.values.data() + size_t(row) * rowValues + k, 4);
            if constexpr (std::endian::native != std::endian::little)
                u = __builtin_bswap32(u);
            std::memcpy(dst + k * 4, &u, 4);
        }
    }
    return out;
}

} // namespace npr::calib
