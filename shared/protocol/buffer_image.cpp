// The buffer image message: a header of varints, then the picture's bytes as one zstd frame.
#include "protocol/buffer_image.h"

#include "core/bytes.h"

#include <zstd.h>

#include <stdexcept>

namespace npr {

std::optional<int> bufferViewIndex(const std::string& name) {
    if (name == "color")
        return 0;
    for (int i = 0; i < kBufferViewNameCount; ++i)
        if (name == kBufferViewNames[i])
            return i;
    return std::nullopt;
}

std::vector<uint8_t> encode(const BufferImageMessage& m) {
    std::vector<uint8_t> payload;
    ByteWriter w(payload);
    w.u8(m.view);
    w.u8(m.overlay ? 1 : 0);
    w.varint(m.layer);
    w.varint(m.frame);
    w.varint(uint64_t(m.width));
    w.varint(uint64_t(m.height));
    const size_t head = payload.size();
    payload.resize(head + ZSTD_compressBound(m.rgb.size()));
    const size_t packed =
        ZSTD_compress(payload.data() + head, payload.size() - head, m.rgb.data(), m.rgb.size(), 3);
    if (ZSTD_isError(packed))
        throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(packed));
    payload.resize(head + packed);
    return frameMessage(MessageType::BufferImage, payload);
}

bool decode(std::span<const uint8_t> bytes, BufferImageMessage& out, std::string& error) {
    Message m;
    if (!decodeMessageOf(bytes, MessageType::BufferImage, m, error))
        return false;
    ByteReader r(m.payload);
    BufferImageMessage b;
    b.view = r.u8();
    const uint8_t overlay = r.u8();
    const uint64_t layer = r.varint(), frame = r.varint(), w = r.varint(), h = r.varint();
    if (!r.ok())
        return error = "buffer image: truncated header", false;
    if (b.view >= kBufferViewNameCount || overlay > 1 || layer > UINT32_MAX)
        return error = "buffer image: view, overlay or layer out of range", false;
    if (w > uint64_t(BufferImageMessage::kMaxSide) || h > uint64_t(BufferImageMessage::kMaxSide) ||
        (w == 0) != (h == 0) || (w == 0 && !overlay))
        return error = "buffer image: " + std::to_string(w) + "x" + std::to_string(h) +
                       " is not a picture of at most 2048 a side",
               false;
    b.overlay = overlay != 0, b.layer = uint32_t(layer), b.frame = frame;
    b.width = int(w), b.height = int(h);
    const size_t size = size_t(w * h * 3);
    const auto body = m.payload.subspan(r.position());
    if (ZSTD_getFrameContentSize(body.data(), body.size()) != size)
        return error = "buffer image: the body does not declare " + std::to_string(size) + " bytes",
               false;
    b.rgb.resize(size);
    const size_t got = ZSTD_decompress(b.rgb.data(), b.rgb.size(), body.data(), body.size());
    if (ZSTD_isError(got) || got != size)
        return error = std::string("buffer image: ") +
                       (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short body"),
               false;
    out = std::move(b);
    return true;
}

} // namespace npr
