#include <keyray/anim/interpolation.hpp>
#include <keyray/core/check.hpp>

#include <array>
#include <cmath>
#include <utility>

namespace keyray::anim {
namespace {

constexpr std::array<std::pair<Interpolation, std::string_view>, 10> kInterpolationNames{{
    {Interpolation::Step, "step"},
    {Interpolation::Linear, "linear"},
    {Interpolation::Ease, "ease"},
    {Interpolation::Natural, "natural"},
    {Interpolation::Hermite, "hermite"},
    {Interpolation::FiniteDifference, "finite-difference"},
    {Interpolation::CatmullRom, "catmull-rom"},
    {Interpolation::BSpline, "bspline"},
    {Interpolation::Bezier, "bezier"},
    {Interpolation::Monotone, "monotone"},
}};

constexpr std::array<std::pair<Extrapolation, std::string_view>, 5> kExtrapolationNames{{
    {Extrapolation::Hold, "hold"},
    {Extrapolation::Linear, "linear"},
    {Extrapolation::Cycle, "cycle"},
    {Extrapolation::CycleOffset, "cycle-offset"},
    {Extrapolation::PingPong, "pingpong"},
}};

template <typename Enum, std::size_t N>
std::string_view nameOf(const std::array<std::pair<Enum, std::string_view>, N>& table, Enum value) {
    for (const auto& [e, name] : table)
        if (e == value) return name;
    return "?";
}

template <typename Enum, std::size_t N>
std::optional<Enum> parse(const std::array<std::pair<Enum, std::string_view>, N>& table,
                          std::string_view text) {
    for (const auto& [e, name] : table)
        if (name == text) return e;
    return std::nullopt;
}

template <typename Enum, std::size_t N>
std::vector<Enum> valuesOf(const std::array<std::pair<Enum, std::string_view>, N>& table) {
    std::vector<Enum> values;
    values.reserve(N);
    for (const auto& entry : table) values.push_back(entry.first);
    return values;
}

}  // namespace

std::string_view toString(Interpolation interpolation) { return nameOf(kInterpolationNames, interpolation); }
std::string_view toString(Extrapolation extrapolation) { return nameOf(kExtrapolationNames, extrapolation); }
std::optional<Interpolation> parseInterpolation(std::string_view name) { return parse(kInterpolationNames, name); }
std::optional<Extrapolation> parseExtrapolation(std::string_view name) { return parse(kExtrapolationNames, name); }

const std::vector<Interpolation>& allInterpolations() {
    static const std::vector<Interpolation> values = valuesOf(kInterpolationNames);
    return values;
}

const std::vector<Extrapolation>& allExtrapolations() {
    static const std::vector<Extrapolation> values = valuesOf(kExtrapolationNames);
    return values;
}

MappedTime mapPeriodic(double t, double first, double last, Extrapolation mode) {
    KEYRAY_DCHECK(std::isfinite(t) && last > first);
    const double period = last - first;
    const double cycles = std::floor((t - first) / period);
    double offset = (t - first) - cycles * period;  // in [0, period)
    if (offset < 0) offset = 0;
    if (offset > period) offset = period;
    MappedTime mapped;
    mapped.cycles = cycles;
    if (mode == Extrapolation::PingPong && std::fmod(std::fabs(cycles), 2.0) == 1.0) {
        mapped.time = last - offset;
        mapped.direction = -1;
    } else {
        mapped.time = first + offset;
    }
    KEYRAY_DCHECK(mapped.time >= first && mapped.time <= last);
    return mapped;
}

}  // namespace keyray::anim
