#include <keyray/render/film.hpp>

#include <keyray/core/color.hpp>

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

OIIO::ImageBuf Film::displayImage(double exposure) const {
    OIIO::ImageBuf image = linearImage();
    const float scale = float(std::exp2(exposure));
    for (OIIO::ImageBuf::Iterator<float> p(image); !p.done(); ++p)
        for (int c = 0; c < 3; ++c) p[c] = linearToSrgb(p[c] * scale);
    image.specmod().attribute("oiio:ColorSpace", "sRGB");
    return image;
}

std::vector<OIIO::TypeDesc> Film::exrChannelFormats(bool aovs) {
    std::vector<OIIO::TypeDesc> formats(aovs ? 11 : 4, OIIO::TypeDesc::HALF);
    if (aovs) formats[4] = OIIO::TypeDesc::FLOAT;  // depth needs more than half's 65504 and 11 bits
    return formats;
}

OIIO::ImageBuf Film::exrImage(bool aovs) const {
    const int channels = aovs ? 11 : 4;
    OIIO::ImageSpec spec(width_, height_, channels, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    if (aovs) {
        for (const char* name : {"Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"}) spec.channelnames.push_back(name);
        spec.z_channel = 4;
    }
    spec.attribute("oiio:ColorSpace", "Linear");
    OIIO::ImageBuf image(spec);
    std::vector<float> values(static_cast<std::size_t>(channels));
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            const Pixel& p = at(x, y);
            const float n = p.samples > 0 ? float(p.samples) : 1;
            const glm::vec3 mean = p.meanRadiance();
            // A half float holds at most 65504: brighter values are stored as that, never as infinity
            // (which made `keyray compare f.exr f.exr` fail)
            values[0] = std::min(mean.x, kHalfMax);
            values[1] = std::min(mean.y, kHalfMax);
            values[2] = std::min(mean.z, kHalfMax);
            values[3] = float(p.coverage) / n;
            if (aovs) {
                values[4] = p.coverage > 0 ? p.meanDepth() : kMissDepth;
                const glm::vec3 normal = p.meanNormal(), albedo = p.meanAlbedo();
                for (int i = 0; i < 3; ++i) {
                    values[std::size_t(5 + i)] = normal[i];
                    values[std::size_t(8 + i)] = albedo[i];
                }
            }
            image.setpixel(x, y, values.data());
        }
    return image;
}

}  // namespace keyray::render
