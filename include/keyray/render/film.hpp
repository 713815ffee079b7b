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
    glm::vec3 radiance{0};
    float samples = 0;   ///< finite samples taken
    float coverage = 0;  ///< samples whose camera ray hit a surface
    float depth = 0;     ///< sum of camera-space depth over covering samples
    glm::vec3 normal{0}, albedo{0};
};

class Film {
public:
    Film(int width, int height) : width_(width), height_(height), pixels_(std::size_t(width) * std::size_t(height)) {}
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
