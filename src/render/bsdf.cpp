#include <keyray/render/bsdf.hpp>

#include <optional>
#include <utility>

namespace keyray::render {
namespace {

/// The alternative of \p To with the same index as \p from's, built from it: a kind's State becomes
/// that kind's BSDF.
template <typename To, typename From, std::size_t... I>
To convertByIndex(const From& from, std::index_sequence<I...>) {
    std::optional<To> out;
    ((from.index() == I ? (void)out.emplace(std::in_place_index<I>, std::get<I>(from)) : void()), ...);
    return std::move(*out);
}

}  // namespace

Bsdf::Bsdf(const scene::MaterialState& material)
    : bsdf_(convertByIndex<decltype(bsdf_)>(material, std::make_index_sequence<std::variant_size_v<scene::MaterialState>>{})) {}

}  // namespace keyray::render
