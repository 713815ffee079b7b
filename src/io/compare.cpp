#include <keyray/core/check.hpp>
#include <keyray/core/color.hpp>
#include <keyray/io/compare.hpp>
#include <keyray/io/flip.hpp>

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

namespace keyray::io {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

/// The iterators here read pixels as float (ConstIterator<float> takes the buffer to hold floats):
/// images reach this file read with conversion to float or built in memory as float
void checkFloatPixels(const OIIO::ImageBuf& image) {
    KEYRAY_DCHECK_MSG(image.spec().format == OIIO::TypeDesc::FLOAT,
                      std::string("pixels are ") + image.spec().format.c_str() + ", not float");
}

std::size_t countNonFinite(const OIIO::ImageBuf& image) {
    checkFloatPixels(image);
    std::size_t count = 0;
    const int channels = image.nchannels();
    for (OIIO::ImageBuf::ConstIterator<float> p(image); !p.done(); ++p) {
        bool bad = false;
        for (int c = 0; c < channels; ++c) bad |= !std::isfinite(p[c]);
        count += bad;
    }
    return count;
}

/// Whether the values are linear (float in the file), as opposed to display-encoded (8 or 16 bits).
/// The file's format, not the buffer's: `keyray compare` reads every image as float, and a PNG read so
/// is still sRGB-encoded (encoding it again made mean FLIP 64-93 % of the reference tool's).
bool isLinear(const OIIO::ImageBuf& image) {
    const OIIO::TypeDesc format = image.nativespec().format;
    return format == OIIO::TypeDesc::HALF || format == OIIO::TypeDesc::FLOAT || format == OIIO::TypeDesc::DOUBLE;
}

}  // namespace

const char* toString(Verdict verdict) {
    switch (verdict) {
        case Verdict::Pass: return "PASS";
        case Verdict::Warn: return "WARN";
        case Verdict::Fail: return "FAIL";
    }
    return "?";
}

ComparisonResult compareImages(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, const Thresholds& t, bool flip) {
    ComparisonResult r;
    const OIIO::ImageSpec &a = test.spec(), &b = reference.spec();
    if (a.width != b.width || a.height != b.height || a.nchannels != b.nchannels) {
        r.verdict = Verdict::Fail;
        r.problem = "size mismatch: " + std::to_string(a.width) + "x" + std::to_string(a.height) + "x" + std::to_string(a.nchannels) +
                    " against " + std::to_string(b.width) + "x" + std::to_string(b.height) + "x" + std::to_string(b.nchannels);
        return r;
    }
    r.pixels = std::size_t(a.width) * std::size_t(a.height);
    r.nonFiniteTest = countNonFinite(test);
    r.nonFiniteReference = countNonFinite(reference);

    const double warn = t.warn >= 0 ? t.warn : t.fail;
    const double warnPercent = t.warnPercent >= 0 ? t.warnPercent : (t.warn >= 0 ? 0 : t.failPercent);
    // OpenImageIO's comparison: per pixel, a pixel fails (warns) when any channel does, where a value
    // fails when |a - b| > fail and |a - b| / mean(|a|, |b|) > failrelative. It never counts a NaN
    // (every comparison with one is false): those are counted above and fail the image below.
    // (Its `error` flag only says that some value exceeded the fail threshold: the verdict below is ours.)
    const OIIO::ImageBufAlgo::CompareResults cr =
        IBA::compare(test, reference, float(t.fail), float(warn), float(t.failRelative), float(t.warnRelative));
    r.meanError = cr.meanerror;
    r.rmsError = cr.rms_error;
    r.psnr = r.rmsError > 0 ? cr.PSNR : std::numeric_limits<double>::infinity();
    r.maxError = cr.maxerror;
    r.maxX = cr.maxx;
    r.maxY = cr.maxy;
    r.maxChannel = cr.maxc >= 0 && cr.maxc < int(a.channelnames.size()) ? a.channelnames[std::size_t(cr.maxc)] : std::to_string(cr.maxc);
    r.failing = std::size_t(cr.nfail);
    r.warning = std::size_t(cr.nwarn);

    if (flip) r.meanFlip = meanFlip(displayVersion(test), displayVersion(reference));

    const double pixels = double(r.pixels);
    if (r.nonFiniteTest || r.nonFiniteReference) {
        r.verdict = Verdict::Fail;
        r.problem = std::to_string(r.nonFiniteTest) + " NaN or infinite pixels in the test image, " +
                    std::to_string(r.nonFiniteReference) + " in the reference";
    } else if (double(r.failing) > t.failPercent / 100 * pixels || r.maxError > t.hardFail ||
               (flip && r.meanFlip > t.flipFail)) {
        r.verdict = Verdict::Fail;
    } else if (double(r.warning) > warnPercent / 100 * pixels || r.maxError > t.hardWarn) {
        r.verdict = Verdict::Warn;
    }
    return r;
}

OIIO::ImageBuf differenceImage(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference) {
    checkFloatPixels(test);
    checkFloatPixels(reference);
    OIIO::ImageBuf difference = IBA::absdiff(test, reference);
    const int channels = std::min(3, difference.nchannels());
    OIIO::ImageBuf rgb = IBA::channels(difference, channels == 1 ? 3 : channels, channels == 1 ? std::vector<int>{0, 0, 0} : std::vector<int>{});
    float largest = 0;
    for (OIIO::ImageBuf::ConstIterator<float> p(rgb); !p.done(); ++p)
        for (int c = 0; c < rgb.nchannels(); ++c)
            if (std::isfinite(p[c])) largest = std::max(largest, p[c]);
    const float scale = largest > 0 ? 1 / largest : 1;
    for (OIIO::ImageBuf::Iterator<float> p(rgb); !p.done(); ++p)
        for (int c = 0; c < rgb.nchannels(); ++c) p[c] = std::isfinite(p[c]) ? std::sqrt(std::min(1.0f, p[c] * scale)) : 1.0f;
    return rgb;
}

OIIO::ImageBuf displayVersion(const OIIO::ImageBuf& image) {
    checkFloatPixels(image);
    const int n = image.nchannels();
    OIIO::ImageBuf rgb = IBA::channels(image, 3, n >= 3 ? std::vector<int>{0, 1, 2} : std::vector<int>{0, 0, 0});
    const bool linear = isLinear(image);
    for (OIIO::ImageBuf::Iterator<float> p(rgb); !p.done(); ++p)
        for (int c = 0; c < 3; ++c) {
            float v = std::isfinite(p[c]) ? std::clamp(float(p[c]), 0.0f, 1.0f) : 1.0f;
            if (linear) v = linearToSrgb(v);
            p[c] = v;
        }
    return rgb;
}

}  // namespace keyray::io
