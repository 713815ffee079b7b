#pragma once
/// \file
/// The film: per-pixel sums of radiance samples and of the first-hit AOVs, and their conversion to the
/// images keyray writes (8-bit sRGB PNG, half-float linear EXR).

#include <OpenImageIO/imagebuf.h>

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace keyray::render {

struct Pixel {
    // Float sums since the last flush; every kFlush samples they move into the double sums below, so
    // that millions of samples still add up (a float sum of 20 M samples of 0.3 came out 0.37)
    glm::vec3 radiance{0};       ///< sum of the samples
    glm::vec3 radianceOdd{0};    ///< sum of the odd-numbered samples (1st, 3rd, ... are even): adaptive sampling's half buffer
    std::uint32_t samples = 0;   ///< finite samples taken (a float counter stopped at 2^24)
    std::uint32_t coverage = 0;  ///< samples whose camera ray hit a surface
    float depth = 0;             ///< sum of camera-space depth over covering samples
    glm::vec3 normal{0}, albedo{0};  ///< sums over covering samples
    glm::dvec3 radianceFlushed{0}, radianceOddFlushed{0};
    // The AOVs' flushed sums are floats (a float sum of at most 2^18 block sums, 1e9 samples, is good to
    // about 1e-2 relative, to 1e-5 at a million samples): a frame's film stays 144 bytes a pixel
    glm::vec3 normalFlushed{0}, albedoFlushed{0};
    float depthFlushed = 0;
    static constexpr std::uint32_t kFlush = 4096;

    /// One sample's radiance; with \p covered, also its first hit's depth, normal and albedo.
    void addSample(const glm::vec3& l, bool covered = false, float hitDepth = 0, const glm::vec3& hitNormal = glm::vec3(0),
                   const glm::vec3& hitAlbedo = glm::vec3(0)) {
        radiance += l;
        if (samples & 1u) radianceOdd += l;
        if (covered) {
            ++coverage;
            depth += hitDepth;
            normal += hitNormal;
            albedo += hitAlbedo;
        }
        if (++samples % kFlush == 0) flush();
    }
    void addRadiance(const glm::vec3& l) { addSample(l); }
    /// The mean radiance: below kFlush samples exactly the float mean it always was
    glm::vec3 meanRadiance() const { return samples == 0 ? glm::vec3(0) : mean(radiance, radianceFlushed, samples); }
    /// Sums of all samples and of the odd-numbered ones, exact past kFlush (adaptive sampling's error).
    glm::dvec3 radianceSum() const { return radianceFlushed + glm::dvec3(radiance); }
    glm::dvec3 radianceOddSum() const { return radianceOddFlushed + glm::dvec3(radianceOdd); }
    /// Means over the covering samples (0 without any).
    float meanDepth() const { return coverage == 0 ? 0.0f : samples < kFlush ? depth / float(coverage) : float((double(depthFlushed) + double(depth)) / double(coverage)); }
    glm::vec3 meanNormal() const { return coverage == 0 ? glm::vec3(0) : mean(normal, normalFlushed, coverage); }
    glm::vec3 meanAlbedo() const { return coverage == 0 ? glm::vec3(0) : mean(albedo, albedoFlushed, coverage); }

private:
    void flush() {
        radianceFlushed += glm::dvec3(radiance);
        radianceOddFlushed += glm::dvec3(radianceOdd);
        normalFlushed += normal;
        albedoFlushed += albedo;
        depthFlushed += depth;
        radiance = radianceOdd = normal = albedo = glm::vec3(0);
        depth = 0;
    }
    /// Below kFlush samples (nothing flushed yet) the plain float mean, bit for bit as before
    template <typename Flushed>
    glm::vec3 mean(const glm::vec3& sum, const Flushed& flushed, std::uint32_t n) const {
        if (samples < kFlush) return sum / float(n);
        return glm::vec3((glm::dvec3(flushed) + glm::dvec3(sum)) / double(n));
    }
};

class Film {
public:
    Film(int width, int height) : width_(width), height_(height), pixels_(std::size_t(width) * std::size_t(height)) {}
    /// About the most memory a frame of this size takes at once: the film, and the float images made
    /// from it to write a PNG or EXR.
    static std::size_t bytesNeeded(int width, int height, bool aovs) {
        const std::size_t images = (aovs ? 11 : 4) * sizeof(float) + 2 * 3 * sizeof(float);
        return std::size_t(width) * std::size_t(height) * (sizeof(Pixel) + images + 1);  // + 1: the renderer's active-pixel mask
    }
    int width() const { return width_; }
    int height() const { return height_; }
    Pixel& at(int x, int y) { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    const Pixel& at(int x, int y) const { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }

    /// Mean linear radiance, RGB float.
    OIIO::ImageBuf linearImage() const;
    /// 8-bit-ready display image: radiance x 2^exposure, then the sRGB transfer curve, clipped to [0, 1].
    OIIO::ImageBuf displayImage(double exposure) const;
    /// R, G, B, A (coverage) and, with aovs, Z (camera depth; kMissDepth where nothing was hit), N.X N.Y
    /// N.Z (world normal) and albedo.R/G/B, all linear.
    OIIO::ImageBuf exrImage(bool aovs) const;
    /// The file formats of exrImage's channels: half floats, but a 32-bit float depth.
    static std::vector<OIIO::TypeDesc> exrChannelFormats(bool aovs);
    /// The depth of a pixel where nothing was hit: finite (Blender's convention), so that comparisons,
    /// which fail on infinities, still work.
    static constexpr float kMissDepth = 1e10f;

private:
    int width_, height_;
    std::vector<Pixel> pixels_;
};

}  // namespace keyray::render
