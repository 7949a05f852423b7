// The binary line table of a saved layer: little-endian line records behind a checked header.
#pragma once

#include "primitives/line.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// Layout: "NPRLINES", u32 version (1), u32 point size (24), u64 count, then per line: u32 id,
/// u16 texture, u8 point count (1..64), u8 zero, and that many points (x y size angle shape:
/// f32; rgba: u32); then the XXH3-64 of every byte before it. Lines are stored in z order (ids
/// increase).
std::vector<uint8_t> encodeLineTable(std::span<const Line> lines);

/// Decodes a table into alive lines. On failure returns false, leaves `out` empty and says why
/// in `error`. Checks: size, magic, version, checksum, point counts, finite values, increasing
/// ids.
bool decodeLineTable(std::span<const uint8_t> bytes, std::vector<Line>& out, std::string& error);

} // namespace npr
