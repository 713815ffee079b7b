#pragma once
/// \file
/// Comparing two images, idiff's way (thresholds on the absolute difference of any channel of a
/// pixel) with its traps removed: a NaN or infinite value in either image is always a failure, a
/// missing warning threshold is the failure threshold (so --fail alone cannot turn a pass into a
/// warning), and a size or channel mismatch is its own failure.

#include <OpenImageIO/imagebuf.h>

#include <limits>
#include <string>

namespace keyray::io {

struct Thresholds {
    double fail = 0.004;          ///< a pixel fails when a channel differs by more than this
    double failPercent = 0.02;    ///< percentage of pixels allowed to fail
    /// Any one pixel over this fails the image, however few pixels fail: OpenImageIO's own test suite's
    /// hard limit, so that a small object that vanishes (a few pixels far off) fails a regression test.
    double hardFail = 0.012;
    double failRelative = 0;      ///< and the difference exceeds this fraction of the mean of |a| and |b|
    double warn = -1;             ///< < 0: the same as fail
    double warnPercent = -1;      ///< < 0: the same as failPercent (when warn is unset) or 0
    double hardWarn = std::numeric_limits<double>::infinity();
    double warnRelative = 0;
    /// FLIP: the image fails when its mean FLIP exceeds this (only with the FLIP metric).
    double flipFail = 0.05;
};

enum class Verdict { Pass, Warn, Fail };
const char* toString(Verdict verdict);

struct ComparisonResult {
    Verdict verdict = Verdict::Pass;
    std::string problem;  ///< why it failed when no numbers apply (size mismatch, NaN, unreadable)
    double meanError = 0, rmsError = 0, psnr = 0, maxError = 0;
    int maxX = 0, maxY = 0;
    std::string maxChannel;
    std::size_t failing = 0, warning = 0, pixels = 0;
    std::size_t nonFiniteTest = 0, nonFiniteReference = 0;
    double meanFlip = -1;  ///< >= 0 when FLIP was computed
    double failingPercent() const { return pixels ? 100.0 * double(failing) / double(pixels) : 0; }
};

/// Compares \p test against \p reference. With \p flip, also computes mean FLIP (LDR-FLIP on the
/// display-encoded images; images whose file holds floats are encoded with the sRGB curve first, 8- and
/// 16-bit ones are taken as sRGB-encoded already) and fails on flipFail.
ComparisonResult compareImages(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, const Thresholds& thresholds,
                               bool flip = false);

/// |test - reference| scaled so that the largest difference is white: small errors become visible.
OIIO::ImageBuf differenceImage(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference);

/// An 8-bit-ready display version of any image: RGB, linear images (float in the file: EXR, HDR, float
/// TIFF) sRGB-encoded, clipped.
OIIO::ImageBuf displayVersion(const OIIO::ImageBuf& image);

}  // namespace keyray::io
