// Fuzz target: the status page's messages between the master and a tile
// (shared/protocol/operator_messages.h). What decodes re-encodes to the same bytes and stays
// inside its bounds.
#include "protocol/operator_messages.h"

#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::span<const uint8_t> bytes(data, size);
    std::string error;
    npr::OperatorMessage request;
    if (npr::decode(bytes, request, error)) {
        if (request.pattern.size() > npr::OperatorMessage::kMaxPattern ||
            npr::encode(request) != std::vector<uint8_t>(data, data + size))
            std::abort();
    }
    npr::ThumbnailMessage thumbnail;
    if (npr::decode(bytes, thumbnail, error)) {
        if (thumbnail.width > npr::ThumbnailMessage::kMaxSide ||
            thumbnail.height > npr::ThumbnailMessage::kMaxSide ||
            thumbnail.rgb.size() != size_t(thumbnail.width) * thumbnail.height * 3 ||
            npr::encode(thumbnail) != std::vector<uint8_t>(data, data + size))
            std::abort();
    }
    return 0;
}
