// Rows of binary16 cells to and from floats: with the CPU's F16C conversions where it has them,
// else halfToFloat and floatToHalf lane by lane (the same bits either way).
#include "canvas/half.h"

#include <cpuid.h>
#include <immintrin.h>

namespace npr {
namespace {

void halvesToFloatsPortable(const uint16_t* __restrict in, float* __restrict out, size_t n) {
    for (size_t i = 0; i < n; ++i)
        out[i] = halfToFloat(in[i]);
}

void floatsToHalvesPortable(const float* __restrict in, uint16_t* __restrict out, size_t n) {
    for (size_t i = 0; i < n; ++i)
        out[i] = floatToHalf(in[i]);
}

__attribute__((target("avx2,f16c"))) void halvesToFloatsF16c(const uint16_t* __restrict in,
                                                             float* __restrict out, size_t n) {
    size_t i = 0;
    for (; i + 8 <= n; i += 8)
        _mm256_storeu_ps(
            out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
    for (; i < n; ++i)
        out[i] = halfToFloat(in[i]);
}

/// vcvtps2ph rounds to nearest even as floatToHalf does; its NaNs keep their sign and payload,
/// so they are made the one quiet NaN floatToHalf gives.
__attribute__((target("avx2,f16c"))) void floatsToHalvesF16c(const float* __restrict in,
                                                             uint16_t* __restrict out, size_t n) {
    const __m128i magnitude = _mm_set1_epi16(0x7fff), infinity = _mm_set1_epi16(0x7c00),
                  quietNan = _mm_set1_epi16(0x7e00);
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m128i h =
            _mm256_cvtps_ph(_mm256_loadu_ps(in + i), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
        const __m128i nan = _mm_cmpgt_epi16(_mm_and_si128(h, magnitude), infinity);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i),
                         _mm_or_si128(_mm_and_si128(nan, quietNan), _mm_andnot_si128(nan, h)));
    }
    for (; i < n; ++i)
        out[i] = floatToHalf(in[i]);
}

} // namespace

bool halfConversionsInHardware() {
    // F16C from cpuid (clang 14, the fuzz builds' compiler, knows no "f16c" for
    // __builtin_cpu_supports); AVX2 says the OS keeps the vector registers it needs.
    static const bool has = [] {
        unsigned a = 0, b = 0, c = 0, d = 0;
        return __get_cpuid(1, &a, &b, &c, &d) && (c & bit_F16C) != 0 &&
               __builtin_cpu_supports("avx2");
    }();
    return has;
}

void halvesToFloats(const uint16_t* in, float* out, size_t n) {
    if (halfConversionsInHardware())
        halvesToFloatsF16c(in, out, n);
    else
        halvesToFloatsPortable(in, out, n);
}

void floatsToHalves(const float* in, uint16_t* out, size_t n) {
    if (halfConversionsInHardware())
        floatsToHalvesF16c(in, out, n);
    else
        floatsToHalvesPortable(in, out, n);
}

} // namespace npr
