// Source image -> a buffer: OpenImageIO resize and blur, then RGB -> RYB per cell, or the
// structure tensor's orientation, detail or coherence.
#include "tools/source_image.h"

#include "color/ryb.h"
#include "image/image_io.h"
#include "tools/image_guides.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace npr {

namespace {

/// The largest centred crop of the image with the given width / height.
Image cropToAspect(const Image& image, float aspect) {
    int w = image.width, h = image.height;
    if (float(w) / float(h) > aspect)
        w = std::max(1, int(std::lround(float(h) * aspect)));
    else
        h = std::max(1, int(std::lround(float(w) / aspect)));
    if (w == image.width && h == image.height)
        return image;
    Image out;
    out.width = w;
    out.height = h;
    out.channels = image.channels;
    out.channelNames = image.channelNames;
    out.pixels.resize(size_t(w) * size_t(h) * size_t(image.channels));
    const int x0 = (image.width - w) / 2, y0 = (image.height - h) / 2;
    for (int y = 0; y < h; ++y)
        std::copy_n(image.row(y0 + y) + size_t(x0) * size_t(image.channels),
                    size_t(w) * size_t(image.channels), out.row(y));
    return out;
}

void writeColour(const Image& image, float strength, BufferStack& stack) {
    const BufferGeometry& g = stack.geometry();
    static const RgbToRybTable table;
    const int channels = image.channels;
    stack.colour.beforeWrite(0, 0, g.width - 1, g.height - 1); // the whole buffer, for undo
    auto cells = stack.colour.cells();
#pragma omp parallel for schedule(static)
    for (int y = 0; y < g.height; ++y) {
        const float* row = image.row(y);
        for (int x = 0; x < g.width; ++x) {
            const float* px = row + size_t(x) * size_t(channels);
            // Grey images repeat their one channel; alpha is ignored.
            const glm::vec3 rgb = channels >= 3 ? glm::vec3(px[0], px[1], px[2]) : glm::vec3(px[0]);
            glm::vec3& cell = cells[size_t(y) * size_t(g.width) + size_t(x)];
            mixInto(cell, table.convert(glm::clamp(rgb, 0.0f, 1.0f)), strength);
        }
    }
    stack.colour.markAllDirty();
}

/// Rec. 709 luminance, one channel (a grey picture as it is).
Image luminance(const Image& image) {
    if (image.channels < 3)
        return image;
    Image grey;
    grey.width = image.width, grey.height = image.height, grey.channels = 1;
    grey.pixels.resize(size_t(image.width) * size_t(image.height));
    for (size_t i = 0; i < grey.pixels.size(); ++i) {
        const float* p = &image.pixels[i * size_t(image.channels)];
        grey.pixels[i] = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
    }
    return grey;
}

/// Each k x k block of pixels averaged into one (the remainder at the right and bottom left
/// out); the image itself for k = 1.
Image boxReduce(const Image& grey, int k) {
    if (k <= 1)
        return grey;
    Image out;
    out.width = grey.width / k, out.height = grey.height / k, out.channels = 1;
    out.pixels.resize(size_t(out.width) * size_t(out.height));
    const float scale = 1.0f / float(k * k);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            float sum = 0;
            for (int dy = 0; dy < k; ++dy) {
                const float* row = grey.row(y * k + dy) + size_t(x * k);
                for (int dx = 0; dx < k; ++dx)
                    sum += row[dx];
            }
            out.pixels[size_t(y) * size_t(out.width) + size_t(x)] = sum * scale;
        }
    return out;
}

} // namespace

const char* toString(ImageTarget target) {
    switch (target) {
    case ImageTarget::Colour:
        return "colour";
    case ImageTarget::Orientation:
        return "orientation";
    case ImageTarget::Size:
        return "size";
    case ImageTarget::Shape:
        return "shape";
    }
    return "colour";
}

bool imageTargetFrom(const std::string& name, ImageTarget& out) {
    for (int i = 0; i < kImageTargetCount; ++i)
        if (name == toString(ImageTarget(i)))
            return out = ImageTarget(i), true;
    if (name == "color")
        return out = ImageTarget::Colour, true;
    return false;
}

void loadSourceImage(const std::filesystem::path& file, BufferStack& stack,
                     const SourceImageOptions& options) {
    const BufferGeometry& g = stack.geometry();
    Image image = readImage(file);
    if (options.fit == SourceImageFit::Cover)
        image = cropToAspect(image, float(g.canvasWidth) / float(g.canvasHeight));
    // Blur at the source's own resolution: the same sigma in canvas pixels costs far less there.
    image = blurImage(image, options.blurSigma * float(image.width) / float(g.canvasWidth));
    const float strength = std::clamp(options.strength, 0.0f, 1.0f);
    if (options.into == ImageTarget::Colour) {
        writeColour(resizeImage(image, g.width, g.height), strength, stack);
    } else {
        // The tensor on the picture's own grid: a small photograph is not enlarged first (the
        // smoothed tensor is sampled for each cell), a large one is reduced by whole pixels to
        // about the buffer's resolution (a box: the tensor is smoothed after anyway).
        Image grey =
            boxReduce(luminance(image),
                      std::max(1, std::min(image.width / g.width, image.height / g.height)));
        const float sigma = options.tensorScale * float(grey.width) / float(g.canvasWidth);
        const ImageStructure s = imageStructure(grey, sigma);
        if (options.into == ImageTarget::Orientation)
            writeOrientation(s, strength, stack.orientation);
        else if (options.into == ImageTarget::Size)
            writeSize(s, strength, options.sizeRange, stack.size);
        else
            writeShape(s, strength, stack.shape);
    }
    spdlog::info("loaded source image {} into the {} buffer ({}x{} cells, strength {})",
                 file.string(), toString(options.into), g.width, g.height, strength);
}

} // namespace npr
