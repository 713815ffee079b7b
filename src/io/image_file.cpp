#include <keyray/io/image_file.hpp>

#include <keyray/core/error.hpp>

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <filesystem>
#include <unistd.h>

namespace keyray::io {

namespace fs = std::filesystem;

void createParentFolder(const std::string& path) {
    const fs::path folder = fs::path(path).parent_path();
    if (folder.empty()) return;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder))
        throw Error(ErrorKind::CannotCreate, path + ": cannot create folder " + folder.string() + ": " +
                                                 (ec ? ec.message() : "a file is in the way"));
}

void writeImageAtomically(const OIIO::ImageBuf& image, const std::string& path, OIIO::TypeDesc pixelType,
                          const std::vector<OIIO::TypeDesc>& channelFormats) {
    createParentFolder(path);
    // The temporary name keeps the extension, which tells OpenImageIO the format
    static std::atomic<unsigned> counter{0};
    const fs::path target(path);
    const std::string temporary = (target.parent_path() / ("." + target.stem().string() + ".tmp" +
                                                           std::to_string(getpid()) + "-" + std::to_string(counter++) +
                                                           target.extension().string()))
                                      .string();
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(ErrorKind::Usage, path + ": no image format for this extension (use .png or .exr)");
    OIIO::ImageSpec spec = image.spec();
    spec.set_format(pixelType);
    if (!channelFormats.empty()) spec.channelformats = channelFormats;
    if (!out->open(temporary, spec)) {
        const std::string message = out->geterror();
        throw Error(ErrorKind::CannotCreate, path + ": cannot create: " + message);
    }
    const bool written = out->write_image(image.spec().format, image.localpixels()) && out->close();
    if (!written) {
        const std::string message = out->geterror();
        std::error_code ec;
        fs::remove(temporary, ec);
        throw Error(ErrorKind::Io, path + ": write failed: " + message);
    }
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw Error(ErrorKind::CannotCreate, path + ": cannot rename the finished image into place: " + ec.message());
    }
}

}  // namespace keyray::io
