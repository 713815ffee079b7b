#pragma once
/// \file
/// LDR-FLIP (Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström, Fairchild: "FLIP: A Difference
/// Evaluator for Alternating Images", HPG 2020): a perceptual difference in [0, 1] per pixel, for
/// images on a display (sRGB-encoded values in [0, 1]).

#include <keyray/core/math.hpp>

#include <OpenImageIO/imagebuf.h>

namespace keyray::io {

/// Pixels per degree of visual angle of the paper's default viewing setup: a 0.7 m wide, 3840-pixel
/// monitor seen from 0.7 m.
constexpr double kFlipDefaultPpd = 0.7 * (3840 / 0.7) * pi<double> / 180;

/// The FLIP error map (one channel) of \p test against \p reference, both sRGB-encoded RGB in [0, 1].
OIIO::ImageBuf flipMap(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, double ppd = kFlipDefaultPpd);

/// The mean of the FLIP error map.
double meanFlip(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, double ppd = kFlipDefaultPpd);

}  // namespace keyray::io
