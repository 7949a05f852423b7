// Wire messages between the master and render nodes: a checked header around each payload,
// and the small fixed messages (hello, ready, swap, heartbeat). Delta frames and snapshots
// build on the same framing (issue 4).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace npr {

inline constexpr uint8_t kWireMagic = 0xe0;  ///< the high nibble of the first byte
inline constexpr uint8_t kWireVersion = 4;   ///< 4: lines; 3: frames in region parts; 2: overlay
inline constexpr size_t kWireHeaderSize = 6; ///< every part of every frame carries one
inline constexpr size_t kWireMaxPayload = size_t(256) << 20;

enum class MessageType : uint16_t {
    Hello = 1,
    SnapshotRequest = 2,
    Snapshot = 3,
    Delta = 4,
    Ready = 5,
    Swap = 6,
    Heartbeat = 7,
    Stats = 8,
    Bye = 9,             ///< the master is stopping: nodes write what they were asked to and exit
    Pattern = 10,        ///< npr-calibrate capture: show a structured-light pattern (READY answers)
    Input = 11,          ///< a node's window: the pointer, in canvas pixels, for the master's tools
    Operator = 12,       ///< the status page's request to a tile (protocol/operator_messages.h)
    Thumbnail = 13,      ///< a tile's last presented frame, small, for the status page
    TextureRequest = 14, ///< a node asks for textures it lacks, by hash (texture_messages.h)
    Texture = 15,        ///< a texture's bytes, checked against their hash on arrival
    BufferImage = 16,    ///< a buffer of the active layer as a picture (buffer_image.h)
};
const char* toString(MessageType type);

/// Header: magic and version u8 (0xe0 | version), type u8, XXH32 of the payload u32
/// (little-endian); then the payload, to the end of the ZeroMQ message (whose framing carries
/// the length). Six bytes: a wall sends one with every part to every tile.
std::vector<uint8_t> frameMessage(MessageType type, std::span<const uint8_t> payload);
/// Writes the header into the first kWireHeaderSize bytes of `message`, whose payload follows
/// them (for encoders that write the payload in place).
void sealMessage(MessageType type, std::span<uint8_t> message);

struct Message {
    MessageType type{};
    std::span<const uint8_t> payload; ///< points into the decoded bytes
};
/// Checks everything (size, magic, version, known type, payload size, checksum); on failure
/// returns false and says why, so the receiver can log the reason and drop the message.
bool decodeMessage(std::span<const uint8_t> bytes, Message& out, std::string& error);
/// decodeMessage, and the message must be of `type` ("expected a ... message, got ...").
bool decodeMessageOf(std::span<const uint8_t> bytes, MessageType type, Message& out,
                     std::string& error);

/// A node's canvas rectangle: the master works out the regions it holds from it.
struct NodeRect {
    float x = 0, y = 0, width = 0, height = 0;
};
struct HelloMessage {
    uint32_t node = 0;
    uint16_t protocol = kWireVersion;
    NodeRect rect;
};
struct ReadyMessage {
    uint64_t frame = 0;
    uint32_t node = 0;
};
/// Sent to the tiles that drew the frame (on their own topics, or on the global one when every
/// tile did): varints, since a wall sends one per tile and frame.
struct SwapMessage {
    uint64_t frame = 0;
    /// When the oldest input event first shown by this frame was read (master's monotonic
    /// clock, microseconds; 0: no new input).
    uint64_t inputMicros = 0;
};
struct HeartbeatMessage {
    uint32_t node = 0;
    uint64_t microseconds = 0; ///< sender's monotonic clock
};

/// A node's report to the master (and npr-wall --stats): JSON text.
struct StatsMessage {
    uint32_t node = 0;
    std::string json;
};
struct ByeMessage {
    uint64_t frame = 0; ///< the last frame the master swapped
};
/// Structured-light capture: tile `tile` (kAllTiles: every tile) shows pattern `index` of the
/// sequence for its output (period and shifts as given), kPatternBlack shows black,
/// kPatternEnd goes back to the canvas. Each node answers READY with frame = sequence.
struct PatternMessage {
    static constexpr uint32_t kAllTiles = 0xffffffffu;
    static constexpr int32_t kPatternBlack = -1, kPatternEnd = -2;
    uint64_t sequence = 0;
    uint32_t tile = kAllTiles;
    int32_t index = kPatternBlack;
    uint16_t period = 16, shifts = 8;
};
std::vector<uint8_t> encode(const PatternMessage& m);
bool decode(std::span<const uint8_t> bytes, PatternMessage& out, std::string& error);

/// The mouse (or the desktop's pointer emulation of a touch) in a tile's window, mapped to
/// canvas pixels through the tile's rectangle and calibration.
struct InputMessage {
    enum class State : uint8_t { Down = 0, Move = 1, Up = 2 };
    uint32_t node = 0;
    uint32_t contact = 0; ///< a new number for every press
    State state = State::Move;
    float x = 0, y = 0;
};
std::vector<uint8_t> encode(const InputMessage& m);
bool decode(std::span<const uint8_t> bytes, InputMessage& out, std::string& error);

/// The regions around `rect` (the master's grid), the node known by its connection; the
/// digest of the grid it has (the snapshot leaves the grid out when it is the master's).
struct SnapshotRequestMessage {
    uint32_t node = 0;
    NodeRect rect;
    uint64_t gridDigest = 0;
};

std::vector<uint8_t> encode(const StatsMessage& m);
std::vector<uint8_t> encode(const ByeMessage& m);
std::vector<uint8_t> encode(const SnapshotRequestMessage& m);
bool decode(std::span<const uint8_t> bytes, StatsMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, ByeMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, SnapshotRequestMessage& out, std::string& error);
std::vector<uint8_t> encode(const HelloMessage& m);
std::vector<uint8_t> encode(const ReadyMessage& m);
std::vector<uint8_t> encode(const SwapMessage& m);
std::vector<uint8_t> encode(const HeartbeatMessage& m);
/// Each decodes a whole framed message of its type; false (with the reason) otherwise.
bool decode(std::span<const uint8_t> bytes, HelloMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, ReadyMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, SwapMessage& out, std::string& error);
bool decode(std::span<const uint8_t> bytes, HeartbeatMessage& out, std::string& error);

} // namespace npr
