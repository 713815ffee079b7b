#include <keyray/io/image_file.hpp>

#include <keyray/core/color.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/io/atomic_file.hpp>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>

namespace keyray::io {

namespace fs = std::filesystem;

void createParentFolder(const std::string& path) {
    checkWrite(path);
    const fs::path folder = fs::path(path).parent_path();
    if (folder.empty()) return;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder))
        throw Error(ErrorKind::CannotCreate, path + ": cannot create folder " + folder.string() + ": " +
                                                 (ec ? ec.message() : "a file is in the way"));
}

void writeImageAtomically(const OIIO::ImageBuf& image, const std::string& path, OIIO::TypeDesc pixelType,
                          const std::vector<OIIO::TypeDesc>& channelFormats, const std::map<std::string, std::string>& metadata) {
    createParentFolder(path);
    // Encode into memory, then write the bytes ourselves. OpenImageIO's PNG writer does not report a
    // failed write reliably (a full disk gave a truncated file and success), and checking afterwards
    // (stat, re-reading) would only detect what we can prevent: with the bytes in hand every write(2),
    // the fsync and the rename are checked, and the temporary file is ours to create and remove.
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(ErrorKind::Usage, path + ": no image format for this extension (use .png or .exr)");
    if (!out->supports("ioproxy")) throw Error(ErrorKind::Internal, path + ": OpenImageIO cannot encode this format into memory");
    OIIO::ImageSpec spec = image.spec();
    spec.set_format(pixelType);
    if (!channelFormats.empty()) spec.channelformats = channelFormats;
    for (const auto& [name, value] : metadata) spec.attribute(name, value);
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    const bool encoded = out->set_ioproxy(&memory) && out->open(path, spec) && out->write_image(image.spec().format, image.localpixels()) &&
                         out->close() && !out->has_error();
    if (!encoded) throw Error(ErrorKind::Internal, path + ": encoding the image failed: " + out->geterror());
    writeFileAtomically(path, bytes.data(), bytes.size());
}

OIIO::ImageBuf displayImage(const OIIO::ImageBuf& linear, const ViewSettings& view) {
    const int width = linear.spec().width, height = linear.spec().height;
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    OIIO::ImageBuf image(spec);
    auto* bytes = static_cast<unsigned char*>(image.localpixels());
    float rgb[3];
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            linear.getpixel(x, y, rgb, 3);
            const glm::vec3 encoded = toDisplay(glm::vec3(rgb[0], rgb[1], rgb[2]), view);
            unsigned char* out = bytes + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
            for (int c = 0; c < 3; ++c) out[c] = quantiseDithered(encoded[c], std::uint32_t(x), std::uint32_t(y), std::uint32_t(c));
        }
    return image;
}

OIIO::ImageBuf rgbImage(const std::vector<glm::vec3>& rgb, int width, int height) {
    OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    auto* values = static_cast<float*>(image.localpixels());
    for (std::size_t i = 0; i < rgb.size() && i < std::size_t(width) * std::size_t(height); ++i)
        for (int c = 0; c < 3; ++c) values[3 * i + std::size_t(c)] = rgb[i][c];
    return image;
}

namespace {

/// Whether \p path is a PNG file (by its signature) whose last 12 bytes are not the IEND chunk.
bool pngLacksItsEnd(const std::string& path, std::size_t size) {
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static constexpr unsigned char kEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    std::ifstream file(path, std::ios::binary);
    unsigned char head[8] = {}, tail[12] = {};
    if (!file.read(reinterpret_cast<char*>(head), 8) || std::memcmp(head, kSignature, 8) != 0) return false;
    if (size < 8 + 12) return true;
    if (!file.seekg(std::streamoff(size - 12)) || !file.read(reinterpret_cast<char*>(tail), 12)) return true;
    return std::memcmp(tail, kEnd, 12) != 0;
}

}  // namespace

bool isTruncatedPng(const std::string& path) {
    struct stat info {};
    return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && pngLacksItsEnd(path, std::size_t(info.st_size));
}

ExistingImage inspectImage(const std::string& path, const std::string& attribute, bool decode) {
    checkRead(path);
    ExistingImage result;
    struct stat info {};
    if (::lstat(path.c_str(), &info) != 0) return result;  // Missing
    if (!S_ISREG(info.st_mode)) {
        result.state = ExistingImage::State::NotAFile;
        result.what = S_ISDIR(info.st_mode)   ? "a folder"
                      : S_ISLNK(info.st_mode) ? "a symbolic link"
                                              : "not a regular file";
        return result;
    }
    result.state = ExistingImage::State::Unreadable;
    if (info.st_size == 0) {
        result.what = "it is empty (0 bytes)";
        return result;
    }
    if (decode && pngLacksItsEnd(path, std::size_t(info.st_size))) {
        // A cut-short PNG is the usual unfinished frame; telling it by its missing end chunk also keeps
        // it away from libpng, whose error path (a longjmp through OpenImageIO) leaks
        result.what = "it is truncated (a PNG without its IEND end chunk)";
        return result;
    }
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        result.what = OIIO::geterror();
        return result;
    }
    if (decode) {
        const OIIO::ImageSpec& spec = in->spec();
        std::vector<float> pixels(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
        if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()) || in->has_error()) {
            result.what = in->geterror();
            return result;
        }
    }
    result.state = ExistingImage::State::Image;
    result.attribute = in->spec().get_string_attribute(attribute);
    return result;
}

FloatImage readFloatRgb(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error(ErrorKind::MissingInput, path + ": no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read as an image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels < 1)
        throw Error(ErrorKind::MissingInput, path + ": not a 2-D image");
    FloatImage image;
    image.width = spec.width;
    image.height = spec.height;
    const std::size_t pixels = std::size_t(spec.width) * std::size_t(spec.height);
    // Only the channels kept are decoded: an 8k x 4k RGBA map never exists as floats with its alpha
    const int channels = spec.nchannels >= 3 ? 3 : 1;
    image.rgb.resize(pixels * 3);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, image.rgb.data()) || in->has_error())
        throw Error(ErrorKind::MissingInput, path + ": cannot be decoded: " + in->geterror());
    if (channels == 1)
        for (std::size_t i = pixels; i-- > 0;) image.rgb[3 * i] = image.rgb[3 * i + 1] = image.rgb[3 * i + 2] = image.rgb[i];
    const bool integer = spec.format.basetype != OIIO::TypeDesc::FLOAT && spec.format.basetype != OIIO::TypeDesc::HALF &&
                         spec.format.basetype != OIIO::TypeDesc::DOUBLE;
    const std::string space = spec.get_string_attribute("oiio:ColorSpace");
    if (integer && space != "Linear" && space != "linear")
        for (float& c : image.rgb) c = srgbToLinear(c);
    return image;
}

}  // namespace keyray::io
