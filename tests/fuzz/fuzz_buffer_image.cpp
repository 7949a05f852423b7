// Fuzz target: the buffer image decoder (a picture of a buffer the master sends render nodes),
// reached past the checksum by sealing the input as the message; what decodes must encode and
// decode to the same picture.
#include "protocol/buffer_image.h"

#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> m(npr::kWireHeaderSize + size);
    if (size)
        std::memcpy(m.data() + npr::kWireHeaderSize, data, size);
    npr::sealMessage(npr::MessageType::BufferImage, m);
    std::string error;
    npr::BufferImageMessage image, again;
    if (npr::decode(m, image, error)) {
        if (image.rgb.size() != size_t(image.width) * size_t(image.height) * 3)
            std::abort();
        if (!npr::decode(npr::encode(image), again, error) || again.rgb != image.rgb ||
            again.view != image.view || again.overlay != image.overlay ||
            again.width != image.width || again.layer != image.layer || again.frame != image.frame)
            std::abort();
    } else if (error.empty()) {
        std::abort(); // every refusal says why
    }
    return 0;
}
