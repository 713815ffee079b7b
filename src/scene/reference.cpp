#include <keyray/scene/reference.hpp>

#include <keyray/environments/registry.hpp>
#include <keyray/lights/registry.hpp>
#include <keyray/materials/registry.hpp>
#include <keyray/shapes/registry.hpp>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace keyray::scene {
namespace {

/// Up to 6 significant digits, exponents without '+' or leading zeros: 0.15, 30, 1e12, 1e-9.
std::string compactNumber(double value) {
    if (value == 0) return "0";  // also -0
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    std::string text = buffer;
    const auto e = text.find('e');
    if (e == std::string::npos) return text;
    std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
    std::string sign;
    if (exponent[0] == '+' || exponent[0] == '-') {
        if (exponent[0] == '-') sign = "-";
        exponent.erase(0, 1);
    }
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e" + sign + exponent;
}

std::string compact(double v) { return compactNumber(v); }
std::string compact(const glm::dvec2& v) { return "[" + compactNumber(v.x) + ", " + compactNumber(v.y) + "]"; }
std::string compact(const glm::dvec3& v) {
    return "[" + compactNumber(v.x) + ", " + compactNumber(v.y) + ", " + compactNumber(v.z) + "]";
}

/// How the scene file spells a value of \p type.
std::string_view typeName(ParamType type) {
    switch (type) {
        case ParamType::Number: return "number";
        case ParamType::Color: return "colour";
        case ParamType::Vector: return "`[x, y, z]`";
        case ParamType::Direction: return "direction";
        case ParamType::Target: return "point";
        case ParamType::Size2: return "`[width, height]`";
    }
    return "value";
}

/// \p text made safe for a table cell.
std::string cell(std::string_view text) {
    std::string out;
    for (const char c : text) {
        if (c == '|') out += '\\';
        out += c;
    }
    return out;
}

template <typename T>
std::string defaultOf(const anim::Channel<T>& channel) {
    return "`" + compact(channel.value(0)) + "`";
}
template <typename T>
std::string defaultOf(const std::optional<anim::Channel<T>>& channel) {
    return channel ? defaultOf(*channel) : "unset";
}

/// The heading, the kinds with their descriptions, and the table of every kind of \p Variant.
template <typename Variant>
std::string familyReference(std::string_view heading) {
    std::string kinds, rows;
    forEachAlternative<Variant>([&](auto tag) {
        using K = typename decltype(tag)::type;
        const std::string kind = "`" + std::string(K::kName) + "`";
        kinds += "- " + kind + ": " + cell(K::kDoc) + "\n";
        const K defaults{};
        forEachParam<K>([&](const auto& param) {
            const std::string range =
                param.range ? "`[" + compactNumber(param.range->min) + ", " + compactNumber(param.range->max) + "]`" : "";
            rows += "| " + kind + " | `" + std::string(param.name) + "` | " + std::string(typeName(param.type)) + " | " +
                    (param.required ? std::string("required") : defaultOf(defaults.*param.member)) + " | " + range + " | " + cell(param.doc) + " |\n";
        });
    });
    return "### " + std::string(heading) + "\n\n" + kinds +
           "\n| kind | parameter | type | default | range | meaning |\n|---|---|---|---|---|---|\n" + rows;
}

std::string_view shapeTypeName(shapes::ShapeParamType type) {
    switch (type) {
        case shapes::ShapeParamType::Length: return "number > 0";
        case shapes::ShapeParamType::Size2: return "number or `[x, z]`, > 0";
        case shapes::ShapeParamType::Size3: return "number or `[x, y, z]`, > 0";
        case shapes::ShapeParamType::File: return "path";
        case shapes::ShapeParamType::Count: return "integer";
        case shapes::ShapeParamType::Smoothing: return "`true`, `false` or degrees";
    }
    return "value";
}

std::string shapeDefault(double v) { return "`" + compactNumber(v) + "`"; }
std::string shapeDefault(long v) { return "`" + std::to_string(v) + "`"; }
std::string shapeDefault(const glm::dvec3& v) { return "`" + compact(v) + "`"; }
std::string shapeDefault(const std::string& v) { return v.empty() ? "" : "`" + v + "`"; }
std::string shapeDefault(const shapes::Smoothing& v) { return v.on ? "`" + compactNumber(v.angle) + "`" : "`false`"; }

template <typename P, typename T>
std::string shapeDefaultOf(const P& param, const T& value) {
    if constexpr (std::is_same_v<T, glm::dvec3>)
        if (param.type == shapes::ShapeParamType::Size2) return "`[" + compactNumber(value.x) + ", " + compactNumber(value.z) + "]`";
    return shapeDefault(value);
}

/// The shape kinds: their fixed numbers, from each kind's own list (shapes are not animated).
std::string shapeReference() {
    std::string kinds, rows;
    forEachAlternative<shapes::ShapeKinds>([&](auto tag) {
        using K = typename decltype(tag)::type;
        if (K::kName.empty()) return;  // the empty: no shape
        const std::string kind = "`" + std::string(K::kName) + "`";
        kinds += "- " + kind + ": " + cell(K::kDoc) + "\n";
        const K defaults{};
        std::apply(
            [&](const auto&... param) {
                ((rows += "| " + kind + " | `" + std::string(param.name) + "` | " + std::string(shapeTypeName(param.type)) + " | " +
                          (param.required ? std::string("required") : shapeDefaultOf(param, defaults.*param.member)) + " | " +
                          (param.type == shapes::ShapeParamType::Count
                               ? "`[" + std::to_string(param.min) + ", " + std::to_string(param.max) + "]`"
                               : std::string()) +
                          " | " + cell(param.doc) + " |\n"),
                 ...);
            },
            K::parameters());
    });
    return "### Shape kinds\n\n" + kinds +
           "\n| kind | parameter | type | default | range | meaning |\n|---|---|---|---|---|---|\n" + rows;
}

}  // namespace

std::string referenceBeginMarker(std::string_view family) {
    return "<!-- BEGIN generated: keyray help kinds " + std::string(family) + " -->";
}

std::string parameterReference(std::string_view family) {
    if (family == "materials") return familyReference<materials::MaterialKinds::Desc>("Material kinds");
    if (family == "lights") return familyReference<lights::LightKinds::Desc>("Light kinds");
    if (family == "environments") return familyReference<environments::EnvironmentKinds::Desc>("Environment kinds");
    if (family == "shapes") return shapeReference();
    throw std::invalid_argument("no reference for '" + std::string(family) + "'; expected materials, lights, environments or shapes");
}

std::string parameterReference() {
    std::string out;
    for (const std::string_view family : kReferenceFamilies) {
        if (!out.empty()) out += "\n";
        out += parameterReference(family);
    }
    return out;
}

}  // namespace keyray::scene
