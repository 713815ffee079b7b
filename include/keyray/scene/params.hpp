#pragma once
/// \file
/// The parameters of a kind (a material, a light, an environment), listed once. Each kind has a static
/// `parameters()` returning a tuple of Param entries: the scene-file name, the member that holds the
/// channel, what it means, and the range its values must stay in. That one list drives the loader,
/// `validate --channels` and the reference tables of docs/scene-format.md, so the three cannot drift.
///
/// Defaults are the default member initialisers of the kind, so a default-constructed kind is the
/// kind with every parameter left out. Every parameter is a spline channel: every number animates.

#include <keyray/anim/channel.hpp>

#include <cstddef>
#include <optional>
#include <type_traits>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>

namespace keyray::scene {

using anim::ColorChannel;
using anim::ScalarChannel;
using anim::Vec2Channel;
using anim::Vec3Channel;

/// What a parameter's values are, which decides how the scene file spells them.
enum class ParamType {
    Number,     ///< one number
    Color,      ///< [r, g, b], "#rrggbb" or one grey number; linear values
    Vector,     ///< [x, y, z]
    Direction,  ///< [x, y, z], normalised when evaluated
    Target,     ///< [x, y, z]: a point to aim at; when given it replaces the kind's Direction
    Size2,      ///< [width, height]
};

/// Where a parameter's values must lie; `expected` completes "expected ..." in an error message.
struct ParamRange {
    double min, max;
    std::string_view expected;
};

/// One parameter of kind \p Owner, held in the channel member \p member.
template <typename Owner, typename ChannelT>
struct Param {
    std::string_view name;
    ParamType type;
    ChannelT Owner::*member;
    std::string_view doc;
    std::optional<ParamRange> range;
    bool required = false;  ///< the scene file must give it
};

/// \p param, marked as one the scene file must give.
template <typename Owner, typename ChannelT>
constexpr Param<Owner, ChannelT> required(Param<Owner, ChannelT> param) {
    param.required = true;
    return param;
}

template <typename T>
bool isSet(const std::optional<T>& v) { return v.has_value(); }
template <typename T>
bool isSet(const T&) { return true; }

template <typename Owner>
constexpr Param<Owner, ScalarChannel> number(std::string_view name, ScalarChannel Owner::*member, std::string_view doc,
                                             ParamRange range) {
    return {name, ParamType::Number, member, doc, range};
}
template <typename Owner>
constexpr Param<Owner, ColorChannel> color(std::string_view name, ColorChannel Owner::*member, std::string_view doc) {
    return {name, ParamType::Color, member, doc, std::nullopt};
}
template <typename Owner>
constexpr Param<Owner, Vec3Channel> vector(std::string_view name, Vec3Channel Owner::*member, std::string_view doc) {
    return {name, ParamType::Vector, member, doc, std::nullopt};
}
template <typename Owner>
constexpr Param<Owner, Vec3Channel> direction(std::string_view name, Vec3Channel Owner::*member, std::string_view doc) {
    return {name, ParamType::Direction, member, doc, std::nullopt};
}

template <typename Owner>
constexpr Param<Owner, std::optional<Vec3Channel>> target(std::string_view name, std::optional<Vec3Channel> Owner::*member,
                                                          std::string_view doc) {
    return {name, ParamType::Target, member, doc, std::nullopt};
}
template <typename Owner>
constexpr Param<Owner, Vec2Channel> size2(std::string_view name, Vec2Channel Owner::*member, std::string_view doc, ParamRange range) {
    return {name, ParamType::Size2, member, doc, range};
}

/// A member of a kind's State that an image texture may drive, by the parameter's scene-file name. A
/// kind lists them in `static constexpr auto textureSlots()`; a kind without that list takes no
/// textures. Per hit, the renderer multiplies the member by the texture's value there.
template <typename State, typename T>
struct TextureSlot {
    std::string_view name;
    T State::*member;
};
template <typename State, typename T>
constexpr TextureSlot<State, T> textureSlot(std::string_view name, T State::*member) {
    return {name, member};
}

namespace detail {
template <typename K, typename = void>
struct HasTextureSlots : std::false_type {};
template <typename K>
struct HasTextureSlots<K, std::void_t<decltype(K::textureSlots())>> : std::true_type {};
}  // namespace detail

/// Calls \p f(slot) for every texture slot of \p Kind (none for kinds without textureSlots()).
template <typename Kind, typename F>
void forEachTextureSlot(F&& f) {
    if constexpr (detail::HasTextureSlots<Kind>::value) std::apply([&](const auto&... s) { (f(s), ...); }, Kind::textureSlots());
}

/// Whether \p kind has a Target parameter that is set (it then replaces the Direction parameter).
template <typename Kind>
bool hasTarget(const Kind& kind) {
    bool set = false;
    std::apply([&](const auto&... p) { ((set = set || (p.type == ParamType::Target && isSet(kind.*p.member))), ...); }, Kind::parameters());
    return set;
}

/// Calls \p f(param) for every parameter of \p Kind, in the order listed.
template <typename Kind, typename F>
void forEachParam(F&& f) {
    std::apply([&](const auto&... p) { (f(p), ...); }, Kind::parameters());
}

namespace detail {
template <typename S, typename... K>
struct KindWithState {
    using type = void;
};
template <typename S, typename K, typename... Rest>
struct KindWithState<S, K, Rest...> {
    using type = std::conditional_t<std::is_same_v<typename K::State, S>, K, typename KindWithState<S, Rest...>::type>;
};
}  // namespace detail

/// A list of kinds, registered once: the variant of their descriptions (with channels), of their
/// per-frame states, and name lookup. `Kinds<A, B, C>` is the whole registration of a family.
template <typename... K>
struct Kinds {
    using Desc = std::variant<K...>;
    using State = std::variant<typename K::State...>;
    static constexpr std::size_t size = sizeof...(K);
    static constexpr std::string_view names[] = {K::kName...};
    /// The kind whose State is \p S.
    template <typename S>
    using KindOf = typename detail::KindWithState<S, K...>::type;
};

/// A type carried as a value: `typename decltype(tag)::type`.
template <typename T>
struct TypeTag {
    using type = T;
};

namespace detail {
template <typename Variant, typename F, std::size_t... I>
void forEachAlternative(F&& f, std::index_sequence<I...>) {
    (f(TypeTag<std::variant_alternative_t<I, Variant>>{}), ...);
}
}  // namespace detail

/// Calls \p f(TypeTag<K>{}) for every alternative K of \p Variant, in order.
template <typename Variant, typename F>
void forEachAlternative(F&& f) {
    detail::forEachAlternative<Variant>(std::forward<F>(f), std::make_index_sequence<std::variant_size_v<Variant>>{});
}

/// The kind named \p name, default-constructed, or nullopt. Kinds with an empty name are not named in
/// scene files.
template <typename Variant>
std::optional<Variant> makeKind(std::string_view name) {
    std::optional<Variant> out;
    forEachAlternative<Variant>([&](auto tag) {
        using K = typename decltype(tag)::type;
        if (!out && !K::kName.empty() && K::kName == name) out.emplace(std::in_place_type<K>);
    });
    return out;
}

/// The scene-file name of the kind \p desc holds.
template <typename Variant>
std::string_view kindName(const Variant& desc) {
    return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kName; }, desc);
}

/// For std::visit with a set of lambdas.
template <typename... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace keyray::scene
