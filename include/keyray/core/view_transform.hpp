#pragma once
/// \file
/// View transforms: scene-linear radiance to display-encoded sRGB values in [0, 1] for 8-bit output
/// (PNG frames and the videos made from them), and the dither that quantises them to 8 bits. EXR
/// output never goes through these: it stays scene-linear.
///
/// All four are closed forms, so that keyray needs no OpenColorIO config at run time (Debian 12's
/// OpenColorIO 2.1 has no built-in configs, and Blender's config is GPL data):
/// - `standard`: exposure, then the sRGB transfer curve, clipped (Blender's Standard);
/// - `filmic`: Blender's Filmic (2.80-3.x): the "Filmic Log" shaper (log2 of the value over 16.5 stops,
///   from 0.18 x 2^-10 to 0.18 x 2^6.5) and its base-contrast curve, sampled at 33 knots joined by a
///   monotone cubic (scripts/fit-filmic.py; within 0.14/255 of Blender's LUTs). Blender's 3-D desaturation LUT
///   for bright saturated colours is left out: per channel, as Filmic's curve itself is;
/// - `agx`: Troy Sobotka's AgX as in Benjamin Wrensch's closed-form "minimal AgX" (the inset matrix,
///   log2 over [-12.47, +4.03] stops, a 6th-order polynomial fit of AgX's default contrast curve, the
///   inverse matrix); Blender 4's AgX has the same base with slightly different primaries and an outset;
/// - `khronos-neutral`: the Khronos PBR Neutral tone mapper (the published reference code), then sRGB.

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace keyray {

enum class ViewTransform { Standard, Filmic, Agx, KhronosNeutral };

/// An optional look on top of the view. `punchy` is AgX's Punchy (an ASC CDL: power 1.35, saturation
/// 1.4) applied to the display-encoded values of any view; `high-contrast` and `low-contrast` are
/// Filmic's looks of those names (their own fitted curves) and need the filmic view.
enum class Look { None, Punchy, HighContrast, LowContrast };

/// What turns a frame's radiance into display values.
struct ViewSettings {
    ViewTransform view = ViewTransform::Standard;
    Look look = Look::None;
    double exposure = 0;  ///< stops, applied to the linear radiance first
};

/// The scene-file and command-line names, in documentation order.
const std::vector<std::pair<std::string_view, ViewTransform>>& viewTransformNames();
const std::vector<std::pair<std::string_view, Look>>& lookNames();
std::string viewTransformName(ViewTransform view);
std::string lookName(Look look);
/// Whether \p look can be used with \p view (the contrast looks are Filmic's).
bool lookFitsView(Look look, ViewTransform view);

/// The Khronos PBR Neutral tone mapper: linear in, linear display out (sRGB-encode it afterwards).
glm::vec3 khronosNeutral(glm::vec3 linear);
/// AgX (minimal closed form): linear Rec.709 in, display-encoded out, with \p look (None or Punchy).
glm::vec3 agx(glm::vec3 linear, Look look);
/// Filmic's curve for one channel: linear in, display-encoded out (base contrast or a contrast look).
float filmic(float linear, Look look);

/// Scene-linear RGB to display-encoded RGB in [0, 1] through \p settings.
glm::vec3 toDisplay(glm::vec3 linear, const ViewSettings& settings);

/// The triangular dither offset of pixel (x, y), channel c, in 8-bit steps: in (-1, 1), mean 0, from a
/// hash of the position only, so it is the same for every thread count and every frame (a pattern that
/// changes every frame would only cost a video's encoder bits).
float ditherOffset(std::uint32_t x, std::uint32_t y, std::uint32_t c);
/// A display value in [0, 1] to 8 bits with that dither: at most one step from plain rounding, and 0 and
/// 1 stay exact (a black background stays black, a clipped white stays white).
std::uint8_t quantiseDithered(float encoded, std::uint32_t x, std::uint32_t y, std::uint32_t c);

}  // namespace keyray
