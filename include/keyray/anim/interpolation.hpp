#pragma once
/// \file
/// Names of the interpolation and extrapolation kinds, and the mapping of a time outside the keys
/// back into the keyed range. Shared by every channel type of the spline module.

#include <optional>
#include <string_view>
#include <vector>

namespace keyray::anim {

/// How a segment between two keys is filled in. The names are the ones used in scene files.
enum class Interpolation {
    Step,              ///< "step": hold the key's value until the next key
    Linear,            ///< "linear"
    Ease,              ///< "ease": cubic with zero slope at both ends, -2u^3 + 3u^2
    Natural,           ///< "natural": natural cubic spline through all keys (global)
    Hermite,           ///< "hermite": cubic Hermite with the keys' own tangents
    FiniteDifference,  ///< "finite-difference": average of the two one-sided slopes
    CatmullRom,        ///< "catmull-rom": (p[i+1] - p[i-1]) / (t[i+1] - t[i-1])
    BSpline,           ///< "bspline": uniform cubic B-spline, approximating (global)
    Bezier,            ///< "bezier": cubic Bezier with the keys' handles
    Monotone,          ///< "monotone": Hermite with Fritsch-Carlson limited tangents
    kCount,            ///< not a kind: how many there are, for tables indexed by kind (add kinds above)
};

/// What a channel does before its first and after its last key.
enum class Extrapolation {
    Hold,         ///< "hold": keep the end value
    Linear,       ///< "linear": continue the end slope
    Cycle,        ///< "cycle": repeat the keyed range
    CycleOffset,  ///< "cycle-offset": repeat, each repeat shifted by (last - first)
    PingPong,     ///< "pingpong": repeat forwards, then backwards
    kCount,       ///< not a mode: how many there are, for tables indexed by mode (add modes above)
};

/// The scene-file name of an interpolation ("catmull-rom", ...); "?" for kCount or a value outside the enum.
std::string_view toString(Interpolation interpolation);
/// The scene-file name of an extrapolation ("cycle-offset", ...); "?" for kCount or a value outside the enum.
std::string_view toString(Extrapolation extrapolation);
/// Parses a scene-file name; nullopt when it is not one.
std::optional<Interpolation> parseInterpolation(std::string_view name);
/// Parses a scene-file name; nullopt when it is not one.
std::optional<Extrapolation> parseExtrapolation(std::string_view name);
/// Every interpolation, in declaration order, kCount left out (for tests, benchmarks and help texts).
const std::vector<Interpolation>& allInterpolations();
/// Every extrapolation, in declaration order.
const std::vector<Extrapolation>& allExtrapolations();

/// A time outside [first, last] mapped back into it by an extrapolation mode.
struct MappedTime {
    double time = 0;       ///< the time inside [first, last] to evaluate at
    double cycles = 0;     ///< whole periods shifted (negative before the first key); for cycle-offset
    double direction = 1;  ///< -1 on a backward pingpong pass: the derivative changes sign
};

/// Maps \p t into [first, last] for the periodic modes (cycle, cycle-offset, pingpong).
/// Requires last > first.
MappedTime mapPeriodic(double t, double first, double last, Extrapolation mode);

}  // namespace keyray::anim
