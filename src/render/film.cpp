#include <keyray/render/film.hpp>

#include <keyray/core/color.hpp>
#include <keyray/io/image_file.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::render {

namespace {
constexpr float kHalfMax = 65504.0f;
}  // namespace

OIIO::ImageBuf Film::linearImage() const {
    OIIO::ImageBuf image(OIIO::ImageSpec(width_, height_, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const Pixel& p = at(x, y);
            const glm::vec3 mean = p.meanRadiance();
            const float values[3] = {mean.x, mean.y, mean.z};
            image.setpixel(x, y, values);
        }
    return image;
}

OIIO::ImageBuf Film::displayImage(const ViewSettings& view, const std::vector<glm::vec3>* denoised) const {
    if (!denoised) return io::displayImage(linearImage(), view);
    return io::displayImage(io::rgbImage(*denoised, width_, height_), view);
}

glm::vec3 Film::meanVariance(int x, int y) const {
    const Pixel& p = at(x, y);
    if (p.samples < 2) return glm::vec3(0);
    const float n = float(p.samples);
    const glm::vec3 mean = p.meanRadiance();
    return glm::max(glm::vec3(0), (p.meanSquaredRadiance() - mean * mean) / (n - 1));
}

std::vector<OIIO::TypeDesc> Film::exrChannelFormats(bool aovs, bool denoised) {
    std::vector<OIIO::TypeDesc> formats((aovs ? kAovChannels : 4) + (denoised ? 3 : 0), OIIO::TypeDesc::HALF);
    if (aovs) {
        formats[4] = OIIO::TypeDesc::FLOAT;  // depth needs more than half's 65504 and 11 bits
        // The variance of a dim pixel's mean is far below half's smallest normal (6e-5): as half it
        // flushed to zero, and `keyray denoise` then differed from `render --denoise`
        for (int c = 13; c < 16; ++c) formats[std::size_t(c)] = OIIO::TypeDesc::FLOAT;
    }
    return formats;
}

OIIO::ImageBuf Film::exrImage(bool aovs, const std::vector<glm::vec3>* denoised) const {
    const int channels = (aovs ? kAovChannels : 4) + (denoised ? 3 : 0);
    OIIO::ImageSpec spec(width_, height_, channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    if (aovs) {
        for (const char* name : {"Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "motion.X", "motion.Y", "variance.R", "variance.G",
                                 "variance.B"})  // the order an EXR reads back in: layers alphabetical
            spec.channelnames.push_back(name);
        spec.z_channel = 4;
    }
    if (denoised)
        for (const char* name : {"noisy.R", "noisy.G", "noisy.B"}) spec.channelnames.push_back(name);
    spec.attribute("oiio:ColorSpace", "Linear");
    OIIO::ImageBuf image(spec);
    std::vector<float> values(static_cast<std::size_t>(channels));
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const Pixel& p = at(x, y);
            const float n = p.samples > 0 ? float(p.samples) : 1;
            const glm::vec3 noisy = p.meanRadiance();
            const glm::vec3 mean = denoised ? (*denoised)[std::size_t(y) * std::size_t(width_) + std::size_t(x)] : noisy;
            // A half float holds at most 65504: brighter values are stored as that, never as infinity
            // (which made `keyray compare f.exr f.exr` fail)
            values[0] = std::min(mean.x, kHalfMax);
            values[1] = std::min(mean.y, kHalfMax);
            values[2] = std::min(mean.z, kHalfMax);
            values[3] = float(p.coverage) / n;
            if (aovs) {
                values[4] = p.coverage > 0 ? p.meanDepth() : kMissDepth;
                const glm::vec3 normal = p.meanNormal(), albedo = p.meanAlbedo();
                const glm::vec3 variance = meanVariance(x, y);
                for (int i = 0; i < 3; ++i) {
                    values[std::size_t(5 + i)] = normal[i];
                    values[std::size_t(8 + i)] = albedo[i];
                    values[std::size_t(13 + i)] = std::min(variance[i], kHalfMax);
                }
                const glm::vec2 motion = motionAt(x, y) && p.coverage > 0 ? *motionAt(x, y) / float(p.coverage) : glm::vec2(0);
                values[11] = std::clamp(motion.x, -kHalfMax, kHalfMax);
                values[12] = std::clamp(motion.y, -kHalfMax, kHalfMax);
            }
            if (denoised)
                for (int i = 0; i < 3; ++i) values[std::size_t(channels - 3 + i)] = std::min(noisy[i], kHalfMax);
            image.setpixel(x, y, values.data());
        }
    return image;
}

}  // namespace keyray::render
