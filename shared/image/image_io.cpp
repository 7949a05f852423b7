// OpenImageIO behind the project's small Image type.
#include "image/image_io.h"

#include "core/error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>

namespace npr {

namespace OIIO = OIIO_NAMESPACE;

namespace {

OIIO::ImageBuf toBuf(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, image.pixels.data());
    return buf;
}

Image fromBuf(const OIIO::ImageBuf& buf, const Image& like) {
    Image out;
    out.width = buf.spec().width;
    out.height = buf.spec().height;
    out.channels = buf.spec().nchannels;
    out.channelNames = like.channelNames;
    out.pixels.resize(size_t(out.width) * size_t(out.height) * size_t(out.channels));
    buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.pixels.data());
    return out;
}

} // namespace

namespace {

/// Checks an opened image's header and decodes it to float (files and memory alike).
Image readOpened(OIIO::ImageInput& in, const std::string& name, size_t maxPixels) {
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
        throw InputError(name, "unsupported image dimensions");
    if (size_t(spec.width) * size_t(spec.height) > maxPixels)
        throw InputError(name, "image too large (" + std::to_string(spec.width) + "x" +
                                   std::to_string(spec.height) + ")");
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    image.channels = spec.nchannels;
    image.channelNames = spec.channelnames;
    image.pixels.resize(size_t(image.width) * size_t(image.height) * size_t(image.channels));
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw InputError(name, "cannot decode image: " + in.geterror());
    in.close();
    return image;
}

} // namespace

bool isPictureFile(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    if (ext.size() < 2)
        return false;
    ext = ext.substr(1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    // "format:ext,ext;format:ext,..." for every format the library was built with.
    static const std::string list = OIIO::get_string_attribute("extension_list");
    size_t at = 0;
    while ((at = list.find(ext, at)) != std::string::npos) {
        const bool startOk = at > 0 && (list[at - 1] == ':' || list[at - 1] == ',');
        const size_t end = at + ext.size();
        const bool endOk = end == list.size() || list[end] == ',' || list[end] == ';';
        if (startOk && endOk)
            return true;
        at = end;
    }
    return false;
}

Image readImage(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(file, "no such image file");
    auto in = OIIO::ImageInput::open(file.string());
    if (!in)
        throw InputError(file, "cannot read image: " + OIIO::geterror());
    return readOpened(*in, file.string(), size_t(1) << 28);
}

void readImageSize(const std::filesystem::path& file, int& width, int& height, int& channels) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw InputError(file, "no such image file");
    auto in = OIIO::ImageInput::open(file.string());
    if (!in)
        throw InputError(file, "cannot read image: " + OIIO::geterror());
    width = in->spec().width;
    height = in->spec().height;
    channels = in->spec().nchannels;
}

void writeImage(const std::filesystem::path& file, const Image& image) {
    auto out = OIIO::ImageOutput::create(file.string());
    if (!out)
        throw InputError(file, "no image writer for this extension: " + OIIO::geterror());
    const bool exr = file.extension() == ".exr";
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (!image.channelNames.empty())
        spec.channelnames = image.channelNames;
    if (exr)
        spec.attribute("compression", "zip");
    if (!out->open(file.string(), spec))
        throw InputError(file, "cannot open for writing: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw InputError(file, "cannot write image: " + out->geterror());
    if (!out->close())
        throw InputError(file, "cannot finish writing: " + out->geterror());
}

struct ImageRowWriter::Impl {
    std::unique_ptr<OIIO::ImageOutput> out;
};

ImageRowWriter::ImageRowWriter(const std::filesystem::path& file, int width, int height,
                               int channels)
    : impl_(new Impl), file_(file), width_(width), height_(height), channels_(channels) {
    impl_->out = OIIO::ImageOutput::create(file.string());
    if (!impl_->out) {
        delete impl_;
        throw InputError(file, "no image writer for this extension: " + OIIO::geterror());
    }
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    if (file.extension() == ".tif" || file.extension() == ".tiff")
        spec.attribute("compression", "lzw");
    if (!impl_->out->open(file.string(), spec)) {
        const std::string error = impl_->out->geterror();
        delete impl_;
        throw InputError(file, "cannot open for writing: " + error);
    }
}

ImageRowWriter::~ImageRowWriter() {
    if (impl_->out)
        impl_->out->close();
    delete impl_;
}

void ImageRowWriter::write(int rows, const uint8_t* pixels) {
    if (rows <= 0 || next_ + rows > height_)
        throw InputError(file_, "rows past the image's end");
    if (!impl_->out->write_scanlines(next_, next_ + rows, 0, OIIO::TypeDesc::UINT8, pixels))
        throw InputError(file_, "cannot write rows " + std::to_string(next_) + ".." +
                                    std::to_string(next_ + rows) + ": " + impl_->out->geterror());
    next_ += rows;
}

void ImageRowWriter::close() {
    if (!impl_->out)
        return;
    const bool ok = impl_->out->close();
    const std::string error = ok ? "" : impl_->out->geterror();
    impl_->out.reset();
    if (!ok)
        throw InputError(file_, "cannot finish writing: " + error);
    if (next_ != height_)
        throw InputError(file_, "only " + std::to_string(next_) + " of " + std::to_string(height_) +
                                    " rows written");
}

Image decodeImage(std::span<const uint8_t> bytes, const std::string& name, int* bitsPerSample,
                  size_t maxPixels) {
    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::create(name, false, nullptr, &reader);
    OIIO::ImageSpec opened;
    if (!in || !in->set_ioproxy(&reader) || !in->open(name, opened))
        throw InputError(name, "cannot read image: " + (in ? in->geterror() : OIIO::geterror()));
    if (in->spec().nchannels > 4)
        throw InputError(name, "unsupported image dimensions");
    if (bitsPerSample)
        *bitsPerSample =
            in->spec().get_int_attribute("oiio:BitsPerSample", int(in->spec().format.size() * 8));
    return readOpened(*in, name, maxPixels);
}

std::vector<uint8_t> encodeImage(const Image& image, const std::string& name, int bits) {
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput writer(bytes);
    auto out = OIIO::ImageOutput::create(name);
    if (!out)
        throw InputError(name, "no image writer for this extension: " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
    if (!out->set_ioproxy(&writer) || !out->open(name, spec))
        throw InputError(name, "cannot encode: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw InputError(name, "cannot encode: " + out->geterror());
    if (!out->close())
        throw InputError(name, "cannot finish encoding: " + out->geterror());
    return {bytes.begin(), bytes.end()};
}

Image resizeImage(const Image& image, int width, int height) {
    if (width == image.width && height == image.height)
        return image;
    OIIO::ImageBuf src = toBuf(image);
    OIIO::ImageSpec spec(width, height, image.channels, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf dst(spec);
    OIIO::ImageBufAlgo::resize(dst, src);
    return fromBuf(dst, image);
}

Image blurImage(const Image& image, float sigma) {
    if (!(sigma > 0.0f))
        return image;
    // OpenImageIO's gaussian filter of full width w has a standard deviation of w / 4.
    const float width = std::max(3.0f, 4.0f * sigma);
    OIIO::ImageBuf kernel = OIIO::ImageBufAlgo::make_kernel("gaussian", width, width);
    OIIO::ImageBuf src = toBuf(image);
    OIIO::ImageBuf dst = OIIO::ImageBufAlgo::convolve(src, kernel);
    return fromBuf(dst, image);
}

ImageDifference compareImages(const Image& a, const Image& b, float threshold) {
    ImageDifference d;
    if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
        d.sizeMismatch = true;
        return d;
    }
    const auto result = OIIO::ImageBufAlgo::compare(toBuf(a), toBuf(b), threshold, threshold);
    d.maxError = result.maxerror;
    d.meanError = result.meanerror;
    d.pixelsOver = size_t(result.nfail);
    return d;
}

Image differenceImage(const Image& a, const Image& b, float gain) {
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(toBuf(a), toBuf(b));
    diff = OIIO::ImageBufAlgo::mul(diff, gain);
    return fromBuf(diff, a);
}

} // namespace npr
