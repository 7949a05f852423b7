// Lines on the wire: line records and line updates inside delta frames and snapshots.
// Internal to shared/protocol (the codecs); replicas use quantizeLine and applyLineUpdate.
//
// A record: layer (varint), id (zigzag difference from the previous record's), texture (u16),
// point count (u8, 1..64), the first point's position (2 x 24 bits) and every later point's as
// zigzag varint differences of the quantised position, then per point size, angle and shape
// (u16 each, quantised as a primitive's) and colour (u32): about 14 bytes a point.
// An update: layer, id difference, the new point count, the number of points sent, then per
// point its index (increasing), its field mask and the masked fields (position as 2 x 24 bits).
// A point appended since the last frame is sent with every field.
#pragma once

#include "primitives/line.h"
#include "protocol/wire_codec.h"

#include <string>

namespace npr {

/// The line exactly as a replica holds it: each point quantised like a primitive's fields,
/// the unused points zero, the flags alive.
Line quantizeLine(const Line& line);

/// Writes the masked fields of `update` over `record` (the replica's copy) and takes its
/// point count; false when the update adds a point without all of its fields (the replica
/// has missed something and resynchronises).
bool applyLineUpdate(Line& record, const LineUpdate& update);

namespace wire {

inline constexpr size_t kMaxLinePoint = 5 + 5 + 2 + 2 + 2 + 4;
inline constexpr size_t kMaxLineRecord = 5 + 5 + 2 + 1 + kLineMaxPoints * kMaxLinePoint;
inline constexpr size_t kMaxLineUpdate = 5 + 5 + 1 + 1 + kLineMaxPoints * (1 + 1 + 6 + 10);
inline constexpr uint8_t kLinePointFields = 0x1f; ///< position, size, angle, shape, colour

void writeLine(Writer& w, const Line& line, uint32_t layer, uint32_t& previousId);
/// False with the reason for a malformed record (the reader's `ok` covers running short).
bool readLine(Reader& r, Line& line, uint32_t& layer, uint32_t& previousId, std::string& why);
void writeLineUpdate(Writer& w, const LineUpdate& update, uint32_t& previousId);
bool readLineUpdate(Reader& r, LineUpdate& update, uint32_t& previousId, std::string& why);

} // namespace wire
} // namespace npr
