// Hashing: a counter-based random hash for deterministic dice, and a streaming state hash.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

namespace npr {

/// splitmix64's finaliser: a bijective 64-bit mixer with full avalanche.
constexpr uint64_t mix64(uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    x ^= x >> 31;
    return x;
}

/// A counter-based random number in [0, 1): the same (seed, counter, key) always gives the same
/// value, so a step can be replayed bit for bit and computed in any order or on any thread.
inline float hashUnit(uint64_t seed, uint64_t counter, uint64_t key) {
    const uint64_t h =
        mix64(mix64(seed ^ 0x9e3779b97f4a7c15ull) ^ mix64(counter + 0x632be59bd9b4e019ull) ^ key);
    return float(h >> 40) * (1.0f / 16777216.0f); // 24 bits: exactly representable
}

/// Streaming 64-bit state hash (XXH3) for "is this canvas the same as that one" checks.
class StateHasher {
  public:
    StateHasher();
    ~StateHasher();
    StateHasher(const StateHasher&) = delete;
    StateHasher& operator=(const StateHasher&) = delete;

    void bytes(const void* data, size_t size);
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void value(const T& v) { bytes(&v, sizeof v); }
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void span(std::span<const T> values) { bytes(values.data(), values.size_bytes()); }
    void string(const std::string& s) {
        value(uint64_t(s.size()));
        bytes(s.data(), s.size());
    }
    uint64_t digest() const;

  private:
    void* state_;
};

/// One-shot XXH3 of a byte range.
uint64_t hashBytes(const void* data, size_t size);

/// 16 lowercase hex digits.
std::string hexDigest(uint64_t h);

} // namespace npr
