// The image comparison (thresholds, the NaN scan and FLIP) on two small images made of the input: a
// header byte each for width, height and channel count, then the two images' floats (NaN and infinity
// included), then a few threshold bytes.
#include "fuzz_common.hpp"

#include <keyray/io/compare.hpp>

#include <OpenImageIO/imagebuf.h>

#include <cstring>
#include <vector>

namespace {

OIIO::ImageBuf image(int width, int height, int channels, const std::uint8_t*& data, std::size_t& size) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::FLOAT));
    std::vector<float> pixels(std::size_t(width * height * channels), 0.0f);
    const std::size_t bytes = std::min(size, pixels.size() * sizeof(float));
    std::memcpy(pixels.data(), data, bytes);
    data += bytes;
    size -= bytes;
    buffer.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, pixels.data());
    return buffer;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 4) return 0;
    const int width = 1 + data[0] % 48, height = 1 + data[1] % 48;
    const int testChannels = 1 + data[2] % 4, referenceChannels = 1 + (data[2] / 4) % 4;
    const bool flip = data[3] & 1, sameSize = data[3] & 2;
    data += 4;
    size -= 4;
    const OIIO::ImageBuf test = image(width, height, testChannels, data, size);
    const OIIO::ImageBuf reference = sameSize ? image(width, height, referenceChannels, data, size)
                                              : image(height, width, referenceChannels, data, size);
    keyray::io::Thresholds thresholds;
    if (size >= 2) {
        thresholds.fail = data[0] / 255.0;
        thresholds.failRelative = data[1] / 255.0;
    }
    keyray::fuzz::expectAnswer([&] {
        (void)keyray::io::compareImages(test, reference, thresholds, flip);
        (void)keyray::io::differenceImage(test, reference);
    });
    return 0;
}
