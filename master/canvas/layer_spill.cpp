// Buffer stacks to and from OpenEXR through the shared image I/O.
#include "canvas/layer_spill.h"

#include "core/error.h"
#include "image/image_io.h"

#include <cmath>

namespace npr {

void writeBufferStack(const std::filesystem::path& file, const BufferStack& stack) {
    Image image;
    image.width = stack.geometry().width;
    image.height = stack.geometry().height;
    image.channels = BufferStack::kChannelCount;
    image.channelNames.assign(std::begin(BufferStack::kChannelNames),
                              std::end(BufferStack::kChannelNames));
    stack.toInterleaved(image.pixels);
    writeImage(file, image);
}

std::unique_ptr<BufferStack> readBufferStack(const std::filesystem::path& file,
                                             const BufferGeometry& geometry) {
    // Size and channels from the header first: a foreign picture is refused before its
    // pixels are decoded.
    int width = 0, height = 0, channels = 0;
    readImageSize(file, width, height, channels);
    if (width != geometry.width || height != geometry.height)
        throw InputError(file, "buffer stack is " + std::to_string(width) + "x" +
                                   std::to_string(height) + " cells, the canvas needs " +
                                   std::to_string(geometry.width) + "x" +
                                   std::to_string(geometry.height));
    if (channels != BufferStack::kChannelCount)
        throw InputError(file, "buffer stack has " + std::to_string(channels) +
                                   " channels, expected " +
                                   std::to_string(BufferStack::kChannelCount));
    const Image image = readImage(file);
    if (image.width != width || image.height != height || image.channels != channels)
        throw InputError(file, "buffer stack changed while it was read");
    // OpenEXR stores channels sorted by name; map them back by name, not position.
    std::vector<int> source(BufferStack::kChannelCount, -1);
    for (int c = 0; c < BufferStack::kChannelCount; ++c)
        for (int i = 0; i < image.channels && i < int(image.channelNames.size()); ++i)
            if (image.channelNames[size_t(i)] == BufferStack::kChannelNames[c])
                source[size_t(c)] = i;
    std::vector<float> interleaved(geometry.cellCount() * BufferStack::kChannelCount);
    for (int c = 0; c < BufferStack::kChannelCount; ++c) {
        if (source[size_t(c)] < 0)
            throw InputError(file, std::string("buffer stack lacks channel ") +
                                       BufferStack::kChannelNames[c]);
        for (size_t i = 0; i < geometry.cellCount(); ++i)
            interleaved[i * BufferStack::kChannelCount + size_t(c)] =
                image.pixels[i * size_t(image.channels) + size_t(source[size_t(c)])];
    }
    for (float v : interleaved)
        if (!std::isfinite(v))
            throw InputError(file, "buffer stack holds a non-finite value");
    auto stack = std::make_unique<BufferStack>(geometry);
    stack->fromInterleaved(interleaved);
    return stack;
}

} // namespace npr
