// How a projector turns a signal (0..1 in the framebuffer) into light: a gamma curve or a
// measured per-channel table. The blend is computed in light; this converts both ways.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace npr::calib {

class Response {
  public:
    /// light = signal^gamma (2.2: a typical projector in its standard mode).
    static Response gamma(double gamma = 2.2);
    /// A measured table per channel (R, G, B): light at evenly spaced signals from 0 to 1,
    /// normalised by the caller or not (each channel is scaled so its last entry is 1). Throws
    /// InputError naming `source` when a table has fewer than 2 entries, is not increasing,
    /// or holds values that are not finite.
    static Response table(std::array<std::vector<double>, 3> light, const std::string& source);
    /// Reads {"format": "npr-response", "red": [...], "green": [...], "blue": [...]} (a single
    /// "gray" list for all three is accepted).
    static Response load(const std::filesystem::path& file);

    bool isGamma() const { return table_[0].empty(); }
    double gammaValue() const { return gamma_; }

    /// Light of a signal in channel c.
    double decode(double signal, int c) const;
    /// The signal that gives this light in channel c (the inverse of decode).
    double encode(double light, int c) const;
    /// encode() sampled at n evenly spaced light values, per channel (for a GPU lookup).
    std::array<std::vector<float>, 3> encodeTable(int n) const;
    std::array<std::vector<float>, 3> decodeTable(int n) const;

  private:
    double gamma_ = 2.2;
    std::array<std::vector<double>, 3> table_;
};

} // namespace npr::calib
