#pragma once
/// \file
/// The reference tables of the kinds (materials, lights, environments, shapes) as Markdown, generated from the kinds' own
/// parameter lists: the blocks of docs/scene-format.md between the marker lines below are this text,
/// and a test checks that they still are. `scripts/update-docs.sh` rewrites them.

#include <string>
#include <string_view>

namespace keyray::scene {

/// The families of kinds that have a reference table, in the order the docs show them.
inline constexpr std::string_view kReferenceFamilies[] = {"materials", "lights", "environments", "shapes"};

/// The marker lines around a family's generated block in the docs.
std::string referenceBeginMarker(std::string_view family);
inline constexpr std::string_view kReferenceEndMarker = "<!-- END generated -->";

/// The reference of one family ("materials" or "lights"): a heading line, the kinds with their
/// descriptions, and one table (kind | parameter | type | default | range | meaning). Ends with a
/// newline. Throws std::invalid_argument for another family.
std::string parameterReference(std::string_view family);

/// The reference of every family, separated by a blank line.
std::string parameterReference();

}  // namespace keyray::scene
