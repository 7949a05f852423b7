// Half-precision cells: the instantaneous buffers (erase and motion) keep IEEE binary16, half
// the bytes the step reads from them every time they are marked.
#pragma once

#include <glm/vec2.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>

namespace npr {

/// The float a binary16 holds, exactly (every half is a float): a normal half's exponent and
/// mantissa moved into a float's places and rebiased, a subnormal one's mantissa times 2^-24
/// (no float subnormal on the way, so a CPU that treats those as zero reads the same),
/// infinities and NaNs by their exponent. Branch-free, so sampler loops that read halves
/// vectorise; the same bits as the CPU's vcvtph2ps for everything a Half stores.
inline float halfToFloat(uint16_t h) {
    const uint32_t magnitude = uint32_t(h & 0x7fffu) << 13;
    const uint32_t sign = uint32_t(h & 0x8000u) << 16;
    const uint32_t normal = magnitude + (112u << 23);
    const uint32_t subnormal = std::bit_cast<uint32_t>(float(h & 0x3ffu) * 0x1p-24f);
    // Masks, not selects (which GCC may leave as control flow in a loop).
    const uint32_t special = 0u - uint32_t(magnitude >= (0x7c00u << 13)); // inf, NaN
    const uint32_t isNormal = 0u - uint32_t(magnitude >= (0x0400u << 13));
    const uint32_t finite = (normal & isNormal) | (subnormal & ~isNormal);
    return std::bit_cast<float>((finite & ~special) | ((magnitude | 0x7f800000u) & special) | sign);
}

/// The binary16 nearest v, ties to even; beyond the largest half, infinity; every NaN becomes
/// the one quiet NaN 0x7e00, so no reader can tell payloads apart (vcvtph2ps quiets a
/// signalling one). Branch-free, so the tools' row conversions vectorise: normal halves by
/// rebiasing the exponent and rounding the mantissa in integers, subnormal ones by letting a
/// float addition round (0.5 puts the half's last mantissa bit at the float's last; the
/// project never changes the rounding mode from nearest).
inline uint16_t floatToHalf(float v) {
    const uint32_t bits = std::bit_cast<uint32_t>(v);
    const uint32_t sign = (bits >> 16) & 0x8000u;
    const uint32_t f = bits & 0x7fffffffu;
    const uint32_t normal = (f + 0xc8000fffu + ((f >> 13) & 1u)) >> 13; // 0xc8000000: -112 << 23
    const uint32_t subnormal =
        std::bit_cast<uint32_t>(std::bit_cast<float>(f) + 0.5f) - 0x3f000000u;
    // Masks, not branches or selects (which GCC leaves as control flow in a loop).
    const uint32_t isNormal = 0u - uint32_t(f >= 0x38800000u); // 2^-14, the least normal half
    const uint32_t isHuge = 0u - uint32_t(f >= 0x47800000u);   // 2^16 and up, and infinity
    const uint32_t isNan = 0u - uint32_t(f > 0x7f800000u);
    const uint32_t finite = (normal & isNormal) | (subnormal & ~isNormal);
    const uint32_t magnitude = (0x7c00u & isHuge) | (finite & ~isHuge);
    return uint16_t((0x7e00u & isNan) | ((magnitude | sign) & ~isNan));
}

/// One cell of a half buffer: written as a float (rounded once, to nearest), read as a float.
struct Half {
    uint16_t bits = 0;
    Half() = default;
    Half(float v) : bits(floatToHalf(v)) {}
    operator float() const { return halfToFloat(bits); }
};
static_assert(sizeof(Half) == 2);

/// Two halves: a cell of the motion buffer, converted to and from glm::vec2.
struct HalfVec2 {
    Half x, y;
    HalfVec2() = default;
    explicit HalfVec2(float v) : x(v), y(v) {}
    HalfVec2(glm::vec2 v) : x(v.x), y(v.y) {}
    operator glm::vec2() const { return {float(x), float(y)}; }
};
static_assert(sizeof(HalfVec2) == 4 && offsetof(HalfVec2, y) == 2); // read as bits, x then y

/// A half buffer's cells as their bits (for the samplers' loads and the tools' row conversions).
inline const uint16_t* halfBits(const Half* cells) {
    return &cells->bits;
}
inline const uint16_t* halfBits(const HalfVec2* cells) {
    return &cells->x.bits;
}
inline uint16_t* halfBits(Half* cells) {
    return &cells->bits;
}
inline uint16_t* halfBits(HalfVec2* cells) {
    return &cells->x.bits;
}

/// n halves into floats, and n floats rounded into halves: a row of a tool's cells. With the
/// CPU's conversions where it has them (F16C), the same bits as halfToFloat and floatToHalf.
void halvesToFloats(const uint16_t* in, float* out, std::size_t n);
void floatsToHalves(const float* in, uint16_t* out, std::size_t n);
/// Whether this CPU converts halves itself (F16C, with AVX2's registers).
bool halfConversionsInHardware();

/// What tools compute a cell of buffer type T in: T itself, or float and glm::vec2 for halves.
template <class T> struct CellValue { using type = T; };
template <> struct CellValue<Half> { using type = float; };
template <> struct CellValue<HalfVec2> { using type = glm::vec2; };

} // namespace npr
