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
    glm::vec3 radiance{0};     ///< sum of the samples since the last flush into radianceFlushed
    std::uint32_t samples = 0;   ///< finite samples taken (a float counter stopped at 2^24)
    std::uint32_t coverage = 0;  ///< samples whose camera ray hit a surface
    float depth = 0;     ///< sum of camera-space depth over covering samples
    glm::vec3 normal{0}, albedo{0};
    glm::vec3 radianceSquared{0};  ///< sum of the squared samples: the variance estimate the denoiser needs
    /// Every kFlush samples the float sum moves here, so that millions of samples still add up (a float
    /// sum of 20 M samples of 0.3 came out 0.37)
    glm::dvec3 radianceFlushed{0};
    static constexpr std::uint32_t kFlush = 4096;

    void addRadiance(const glm::vec3& l) {
        radiance += l;
        radianceSquared += l * l;
        if (++samples % kFlush == 0) {
            radianceFlushed += glm::dvec3(radiance);
            radiance = glm::vec3(0);
        }
    }
    /// The mean radiance: below kFlush samples exactly the float mean it always was
    glm::vec3 meanRadiance() const {
        if (samples == 0) return glm::vec3(0);
        if (samples < kFlush) return radiance / float(samples);
        return glm::vec3((radianceFlushed + glm::dvec3(radiance)) / double(samples));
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
        return std::size_t(width) * std::size_t(height) * (sizeof(Pixel) + images);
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
