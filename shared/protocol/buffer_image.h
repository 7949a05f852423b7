// The buffer made visible on the wall: render nodes hold no buffers, so the master sends a
// buffer of the active layer as a small picture (drawn on the CPU, master/canvas/buffer_view.h),
// compressed, and only when the picture changes. A tile whose config says
// "show": "buffer:orientation" shows it in place of the canvas; with the palette's view on,
// every canvas tile shows it (its own rectangle of it) in place of the primitives.
#pragma once

#include "protocol/message.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// The buffers a view can show, in the order of master/canvas/buffer_view.h's BufferView.
inline constexpr const char* kBufferViewNames[] = {"colour", "size", "orientation", "shape",
                                                   "motion"};
inline constexpr int kBufferViewNameCount = 5;
/// The index of `name` ("color" too), or nothing.
std::optional<int> bufferViewIndex(const std::string& name);

struct BufferImageMessage {
    static constexpr int kMaxSide = 2048;
    uint8_t view = 0;     ///< index into kBufferViewNames
    bool overlay = false; ///< the palette's view for canvas tiles (else for "show" tiles)
    uint32_t layer = 0;   ///< the layer whose buffer it is
    uint64_t frame = 0;   ///< the master's frame it was drawn at
    /// The picture of the whole canvas, RGB8 rows top first; 0x0 with `overlay`: the view is
    /// off again, the canvas tiles show the canvas.
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;
};

/// Encodes (zstd) into one framed message.
std::vector<uint8_t> encode(const BufferImageMessage& m);
/// Decodes a whole framed message; false (with why) for anything malformed: a view out of
/// range, a side over kMaxSide, a body that does not decompress to width * height * 3 bytes.
bool decode(std::span<const uint8_t> bytes, BufferImageMessage& out, std::string& error);

} // namespace npr
