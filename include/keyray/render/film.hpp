#pragma once
/// \file
/// The film: per-pixel sums of radiance samples and of the first-hit AOVs, and their conversion to the
/// images keyray writes (8-bit sRGB PNG, half-float linear EXR).

#include <OpenImageIO/imagebuf.h>

#include <keyray/core/view_transform.hpp>

#include <glm/vec2.hpp>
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
    glm::vec3 radianceSquared{0}, radianceSquaredFlushed{0};  ///< sums of the squared samples: the variance the denoiser needs
    static constexpr std::uint32_t kFlush = 4096;

    /// One sample's radiance; with \p covered, also its first hit's depth, normal and albedo.
    void addSample(const glm::vec3& l, bool covered = false, float hitDepth = 0, const glm::vec3& hitNormal = glm::vec3(0),
                   const glm::vec3& hitAlbedo = glm::vec3(0)) {
        radiance += l;
        radianceSquared += l * l;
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
    /// The mean of the squared samples (the denoiser's variance estimate).
    glm::vec3 meanSquaredRadiance() const { return samples == 0 ? glm::vec3(0) : mean(radianceSquared, radianceSquaredFlushed, samples); }

private:
    void flush() {
        radianceFlushed += glm::dvec3(radiance);
        radianceOddFlushed += glm::dvec3(radianceOdd);
        normalFlushed += normal;
        albedoFlushed += albedo;
        depthFlushed += depth;
        radianceSquaredFlushed += radianceSquared;
        radiance = radianceOdd = normal = albedo = radianceSquared = glm::vec3(0);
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
    /// With \p motionVectors, the film also keeps each pixel's sum of screen motion (the AOVs' motion.X/Y).
    Film(int width, int height, bool motionVectors = false)
        : width_(width), height_(height), pixels_(std::size_t(width) * std::size_t(height)),
          motion_(motionVectors ? pixels_.size() : 0) {}
    /// About the most memory a frame of this size takes at once: the film, and the float images made
    /// from it to write a PNG or EXR.
    static std::size_t bytesNeeded(int width, int height, bool aovs) {
        const std::size_t images = std::size_t(aovs ? kAovChannels : 4) * sizeof(float) + 2 * 3 * sizeof(float) + (aovs ? sizeof(glm::vec2) : 0);
        return std::size_t(width) * std::size_t(height) * (sizeof(Pixel) + images + 1);  // + 1: the renderer's active-pixel mask
    }
    int width() const { return width_; }
    int height() const { return height_; }
    Pixel& at(int x, int y) { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    const Pixel& at(int x, int y) const { return pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    /// The sum over a pixel's covering samples of screen motion (pixels per frame), or null when the film
    /// keeps no motion vectors.
    glm::vec2* motionAt(int x, int y) { return motion_.empty() ? nullptr : &motion_[std::size_t(y) * std::size_t(width_) + std::size_t(x)]; }
    const glm::vec2* motionAt(int x, int y) const { return const_cast<Film*>(this)->motionAt(x, y); }

    /// Mean linear radiance, RGB float.
    OIIO::ImageBuf linearImage() const;
    /// The 8-bit display image: the mean radiance (or \p denoised, width x height linear RGB) through the
    /// view transform, dithered (io::displayImage).
    OIIO::ImageBuf displayImage(const ViewSettings& view, const std::vector<glm::vec3>* denoised = nullptr) const;
    /// R, G, B, A (coverage) and, with aovs, Z (camera depth; kMissDepth where nothing was hit), N.X N.Y
    /// N.Z (world normal), albedo.R/G/B, variance.R/G/B (of the mean radiance) and motion.X/Y (where the
    /// surface moves on screen, pixels per frame, x right and y down: its position half a frame later
    /// minus half a frame earlier), all linear. With \p denoised, R, G, B are those values and the mean
    /// radiance follows as noisy.R/G/B.
    OIIO::ImageBuf exrImage(bool aovs, const std::vector<glm::vec3>* denoised = nullptr) const;
    /// The file formats of exrImage's channels: half floats, but a 32-bit float depth.
    static std::vector<OIIO::TypeDesc> exrChannelFormats(bool aovs, bool denoised = false);
    /// The variance of a pixel's mean radiance, per channel, from its samples (0 below two samples).
    glm::vec3 meanVariance(int x, int y) const;
    /// The depth of a pixel where nothing was hit: finite (Blender's convention), so that comparisons,
    /// which fail on infinities, still work.
    static constexpr float kMissDepth = 1e10f;
    /// Channels of an EXR with AOVs.
    static constexpr int kAovChannels = 16;

private:
    int width_, height_;
    std::vector<Pixel> pixels_;
    std::vector<glm::vec2> motion_;
};

}  // namespace keyray::render
