#pragma once
/// \file
/// Image textures through OpenImageIO's TextureSystem: MIP-mapped (built on demand for files that have
/// no MIP levels), tiled (so only the tiles a frame touches are read), filtered by the caller's
/// derivatives, in a cache of bounded size. Files are read where they are; images embedded in a model
/// (GLB buffers, `data:` URIs) are read from memory, with no file written anywhere.
///
/// The interface is small: a handle per image, a lookup with derivatives, and per-thread state for the
/// cache. Lookups are deterministic: the same coordinates and derivatives give the same value whatever
/// the thread and whatever the cache held before.

#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace keyray::io {

/// What a lookup outside [0, 1] sees (glTF's sampler modes, and black).
enum class TextureWrap { Repeat, Clamp, Mirror, Black };

/// One lookup: the point (s, t), with (0, 0) the image's top-left corner and t going down, and how far
/// it moves per pixel in x and y (the footprint: the filter's width follows from it).
struct TextureLookup {
    float s = 0, t = 0;
    float dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
    TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
};

/// Cache figures, from OpenImageIO's statistics.
struct TextureCacheStats {
    std::int64_t memoryUsed = 0;    ///< bytes of tiles held now (stat:cache_memory_used)
    std::int64_t bytesRead = 0;     ///< bytes of pixels read so far (stat:bytes_read)
    std::int64_t imageBytes = 0;    ///< bytes of all the images' pixels, every MIP level (stat:image_size)
    int tilesPeak = 0;              ///< the most tiles held at once (stat:tiles_peak)
};

class TextureSystem {
public:
    /// A cache of at most \p cacheMegabytes of tiles (OpenImageIO's max_memory_MB).
    explicit TextureSystem(double cacheMegabytes);
    ~TextureSystem();
    TextureSystem(const TextureSystem&) = delete;
    TextureSystem& operator=(const TextureSystem&) = delete;

    using Handle = int;

    /// The image file at \p path. Throws keyray::Error: MissingInput when it cannot be opened,
    /// Data when it is not an image (the message starts with \p where).
    Handle file(const std::string& path, const std::string& where);
    /// An image encoded in memory (PNG, JPEG, ...), known by \p name (unique per image, e.g.
    /// "model.glb#image3"). The bytes are kept alive by the texture system. Throws keyray::Error (Data).
    Handle memory(const std::string& name, std::shared_ptr<const std::vector<unsigned char>> bytes, const std::string& where);

    /// Channels of the image behind \p handle (1 to 4 are used).
    int channels(Handle handle) const;

    /// Per-thread state of the cache (OpenImageIO's Perthread); owned by the texture system.
    struct Thread;
    /// This thread's state: look it up once per tile or path, not per lookup.
    Thread* thread() const;

    /// The filtered value: RGBA, grey images as (g, g, g, 1), grey + alpha as (g, g, g, a), RGB with
    /// alpha 1. Values as stored (no colour conversion).
    glm::vec4 lookup(Handle handle, Thread* thread, const TextureLookup& at) const;

    TextureCacheStats stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace keyray::io
