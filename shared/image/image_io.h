// Image files through OpenImageIO: read and write float images, multi-channel EXR, resampling.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace npr {

/// A float image, channels interleaved, rows top to bottom.
struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;
    std::vector<std::string> channelNames; ///< filled by reads; used by EXR writes when set

    float* row(int y) { return pixels.data() + size_t(y) * size_t(width) * size_t(channels); }
    const float* row(int y) const {
        return pixels.data() + size_t(y) * size_t(width) * size_t(channels);
    }
};

/// Reads any file OpenImageIO reads, converted to float. Throws InputError naming the file.
Image readImage(const std::filesystem::path& file);

/// Whether the file's extension is one OpenImageIO reads (.png, .jpg, .exr, .tif, ...): what a
/// watched folder takes for a picture.
bool isPictureFile(const std::filesystem::path& file);

/// Width, height and channels from the file's header, without reading its pixels.
/// Throws InputError naming the file when it cannot be opened.
void readImageSize(const std::filesystem::path& file, int& width, int& height, int& channels);

/// Writes an image; the format follows the extension (.png, .exr, ...). For EXR the pixels are
/// written as 32-bit float with lossless ZIP compression, so a read gives back the same bits.
/// Throws InputError naming the file when it cannot be written.
void writeImage(const std::filesystem::path& file, const Image& image);

/// Writes an image too big to hold as floats a band of rows at a time (exports for print):
/// 8 bits per sample (16 for TIFF and PNG would need the caller's floats; not offered).
/// Rows must come top to bottom, every row once. Throws InputError naming the file.
class ImageRowWriter {
  public:
    ImageRowWriter(const std::filesystem::path& file, int width, int height, int channels);
    ~ImageRowWriter();
    ImageRowWriter(const ImageRowWriter&) = delete;
    ImageRowWriter& operator=(const ImageRowWriter&) = delete;
    /// `rows` rows of width * channels bytes each, starting at the next unwritten row.
    void write(int rows, const uint8_t* pixels);
    void close(); ///< finishes the file (the destructor does, without reporting errors)
    int rowsWritten() const { return next_; }

  private:
    struct Impl;
    Impl* impl_;
    std::filesystem::path file_;
    int width_, height_, channels_, next_ = 0;
};

/// Decodes an image held in memory (a member of an archive); `name` picks the format by its
/// extension and names the source in errors. `bitsPerSample`, when given, receives the
/// file's sample depth (8, 16, 32). Refuses images over `maxPixels` before decoding them.
Image decodeImage(std::span<const uint8_t> bytes, const std::string& name,
                  int* bitsPerSample = nullptr, size_t maxPixels = size_t(1) << 26);
/// Encodes an image into memory in the format of `name`'s extension with `bits` per sample
/// (8 or 16 for PNG). Throws InputError naming `name`.
std::vector<uint8_t> encodeImage(const Image& image, const std::string& name, int bits = 8);

/// Resizes with a Lanczos-style filter (OpenImageIO's ImageBufAlgo::resize).
Image resizeImage(const Image& image, int width, int height);

/// Gaussian blur with standard deviation sigma pixels (ImageBufAlgo::convolve); sigma <= 0
/// returns the image unchanged.
Image blurImage(const Image& image, float sigma);

/// How two images of the same size differ (OpenImageIO's ImageBufAlgo::compare).
struct ImageDifference {
    double maxError = 0; ///< largest channel difference, 0..1
    double meanError = 0;
    size_t pixelsOver = 0; ///< pixels with a channel differing by more than the threshold
    bool sizeMismatch = false;
};
ImageDifference compareImages(const Image& a, const Image& b, float threshold);
/// |a - b| per channel, scaled by `gain` so small differences show.
Image differenceImage(const Image& a, const Image& b, float gain = 8.0f);

} // namespace npr
