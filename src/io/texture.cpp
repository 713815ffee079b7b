#include <keyray/io/texture.hpp>

#include <keyray/core/error.hpp>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <filesystem>
#include <mutex>

namespace keyray::io {
namespace {

OIIO::TextureOpt::Wrap oiioWrap(TextureWrap wrap) {
    switch (wrap) {
    case TextureWrap::Repeat: return OIIO::TextureOpt::WrapPeriodic;
    case TextureWrap::Clamp: return OIIO::TextureOpt::WrapClamp;
    case TextureWrap::Mirror: return OIIO::TextureOpt::WrapMirror;
    case TextureWrap::Black: return OIIO::TextureOpt::WrapBlack;
    }
    return OIIO::TextureOpt::WrapPeriodic;
}

}  // namespace

struct TextureSystem::Impl {
    OIIO::TextureSystem* system = nullptr;
    struct Image {
        OIIO::TextureSystem::TextureHandle* handle;
        int channels;
        std::shared_ptr<const std::vector<unsigned char>> bytes;  // embedded images: the encoded file
        std::unique_ptr<OIIO::Filesystem::IOMemReader> reader;   // ... and the reader over them
    };
    std::vector<Image> images;
    std::mutex mutex;  // registration only; lookups need none

    /// Registers \p name, opened already (or configured to open from memory), and checks it decodes.
    Handle add(const std::string& name, const std::string& where, Image image) {
        const OIIO::ustring key(name);
        image.handle = system->get_texture_handle(key);
        int channels = 0;
        if (!image.handle || !system->get_texture_info(image.handle, nullptr, 0, OIIO::ustring("channels"), OIIO::TypeInt, &channels) ||
            channels < 1) {
            std::string message = system->geterror();
            message = message.substr(0, message.find('\n'));
            throw Error(ErrorKind::Data, where + ": cannot be read as an image" + (message.empty() ? "" : " (" + message + ")"));
        }
        image.channels = channels;
        images.push_back(std::move(image));
        return Handle(images.size() - 1);
    }
};

struct TextureSystem::Thread {};

TextureSystem::TextureSystem(double cacheMegabytes) : impl_(std::make_unique<Impl>()) {
    impl_->system = OIIO::TextureSystem::create(false);
    if (!impl_->system) throw Error(ErrorKind::Internal, "OpenImageIO: cannot create a texture system");
    OIIO::TextureSystem& ts = *impl_->system;
    ts.attribute("max_memory_MB", float(std::max(1.0, cacheMegabytes)));
    // Untiled, unmipped files (PNG, JPEG) are cut into 64 x 64 tiles and MIP-mapped on demand, so that
    // only the tiles a lookup touches are held, within the budget above
    ts.attribute("autotile", 64);
    ts.attribute("automip", 1);
    ts.attribute("accept_untiled", 1);
    ts.attribute("accept_unmipped", 1);
    ts.attribute("max_open_files", 100);
    // glTF's base colour alpha is straight (unassociated): keep PNG's alpha as it is stored
    ts.attribute("unassociatedalpha", 1);
}

// The texture system's own (private) image cache goes with it: without teardown it leaks (LeakSanitizer)
TextureSystem::~TextureSystem() { OIIO::TextureSystem::destroy(impl_->system, true); }

TextureSystem::Handle TextureSystem::file(const std::string& path, const std::string& where) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error(ErrorKind::MissingInput, where + ": no such file");
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->add(path, where, {});
}

TextureSystem::Handle TextureSystem::memory(const std::string& name, std::shared_ptr<const std::vector<unsigned char>> bytes,
                                            const std::string& where) {
    if (!bytes || bytes->empty()) throw Error(ErrorKind::Data, where + ": an empty image");
    std::lock_guard<std::mutex> lock(impl_->mutex);
    Impl::Image image{};
    image.bytes = std::move(bytes);
    image.reader = std::make_unique<OIIO::Filesystem::IOMemReader>(image.bytes->data(), image.bytes->size());
    // The cache opens the image through the reader (it seeks to the start whenever it reopens it)
    OIIO::ImageSpec config;
    void* proxy = image.reader.get();
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    impl_->system->imagecache()->add_file(OIIO::ustring(name), nullptr, &config);
    return impl_->add(name, where, std::move(image));
}

int TextureSystem::channels(Handle handle) const { return impl_->images.at(std::size_t(handle)).channels; }

TextureSystem::Thread* TextureSystem::thread() const {
    return reinterpret_cast<Thread*>(impl_->system->get_perthread_info());
}

glm::vec4 TextureSystem::lookup(Handle handle, Thread* thread, const TextureLookup& at) const {
    const Impl::Image& image = impl_->images[std::size_t(handle)];
    OIIO::TextureOpt options;
    options.swrap = oiioWrap(at.wrapS);
    options.twrap = oiioWrap(at.wrapT);
    options.fill = 0;
    // Bilinear within a MIP level (trilinear and anisotropic across levels): a lookup at a texel's
    // centre is that texel; OpenImageIO's default bicubic B-spline would blur it with its neighbours
    options.interpmode = OIIO::TextureOpt::InterpBilinear;
    const int n = std::min(4, image.channels);
    float out[4] = {0, 0, 0, 1};
    if (!impl_->system->texture(image.handle, reinterpret_cast<OIIO::TextureSystem::Perthread*>(thread), options, at.s, at.t, at.dsdx,
                                at.dtdx, at.dsdy, at.dtdy, n, out))
        return glm::vec4(0, 0, 0, 1);
    switch (n) {
    case 1: return {out[0], out[0], out[0], 1};
    case 2: return {out[0], out[0], out[0], out[1]};
    case 3: return {out[0], out[1], out[2], 1};
    default: return {out[0], out[1], out[2], out[3]};
    }
}

TextureCacheStats TextureSystem::stats() const {
    TextureCacheStats s;
    OIIO::ImageCache* cache = impl_->system->imagecache();
    long long value = 0;
    if (cache->getattribute("stat:cache_memory_used", OIIO::TypeInt64, &value)) s.memoryUsed = value;
    if (cache->getattribute("stat:bytes_read", OIIO::TypeInt64, &value)) s.bytesRead = value;
    if (cache->getattribute("stat:image_size", OIIO::TypeInt64, &value)) s.imageBytes = value;
    int tiles = 0;
    if (cache->getattribute("stat:tiles_peak", OIIO::TypeInt, &tiles)) s.tilesPeak = tiles;
    return s;
}

}  // namespace keyray::io
