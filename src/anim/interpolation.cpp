#include <keyray/anim/interpolation.hpp>
#include <keyray/core/check.hpp>

#include <array>
#include <cmath>
#include <utility>

namespace keyray::anim {
namespace {

/// The scene-file names of an enumeration's values, entry i naming value i.
template <typename Enum>
using NameTable = std::array<std::pair<Enum, std::string_view>, std::size_t(Enum::kCount)>;

constexpr NameTable<Interpolation> kInterpolationNames{{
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

constexpr NameTable<Extrapolation> kExtrapolationNames{{
    {Extrapolation::Hold, "hold"},
    {Extrapolation::Linear, "linear"},
    {Extrapolation::Cycle, "cycle"},
    {Extrapolation::CycleOffset, "cycle-offset"},
    {Extrapolation::PingPong, "pingpong"},
}};

/// True when every entry i of \p table is value i with a name. A table has one entry per value before
/// kCount: one more name than values does not compile, and a value without a name leaves an empty entry
/// (value-initialised) at the end, which this rejects.
template <typename Enum>
constexpr bool namesEveryValueInOrder(const NameTable<Enum>& table) {
    for (std::size_t i = 0; i < table.size(); ++i)
        if (table[i].first != Enum(i) || table[i].second.empty()) return false;
    return true;
}

static_assert(namesEveryValueInOrder(kInterpolationNames), "every interpolation needs a name, in declaration order");
static_assert(namesEveryValueInOrder(kExtrapolationNames), "every extrapolation needs a name, in declaration order");

template <typename Enum>
std::string_view nameOf(const NameTable<Enum>& table, Enum value) {
    const auto index = std::size_t(value);
    return index < table.size() ? table[index].second : "?";
}

template <typename Enum>
std::optional<Enum> parse(const NameTable<Enum>& table, std::string_view text) {
    for (const auto& [e, name] : table)
        if (name == text) return e;
    return std::nullopt;
}

template <typename Enum>
std::vector<Enum> valuesOf(const NameTable<Enum>& table) {
    std::vector<Enum> values;
    values.reserve(table.size());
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
