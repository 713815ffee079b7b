// The kinds' reference tables: docs/scene-format.md holds exactly the generated text, every kind is in
// it, and every kind and parameter has its description.

#include <keyray/lights/registry.hpp>
#include <keyray/materials/registry.hpp>
#include <keyray/scene/reference.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace keyray::scene {
namespace {

const std::string kDocsPath = std::string(KEYRAY_SOURCE_DIR) + "/docs/scene-format.md";
const std::string kRegenerate = "regenerate it with scripts/update-docs.sh (builds keyray_reference and rewrites the marked blocks)";

std::vector<std::string> docsLines() {
    std::ifstream in(kDocsPath);
    EXPECT_TRUE(in) << "cannot read " << kDocsPath;
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// The text between a family's marker lines (each line with its newline), or nullopt when the docs do
/// not have exactly one such block.
std::optional<std::string> markedBlock(const std::vector<std::string>& lines, std::string_view family, std::string& problem) {
    const std::string begin = referenceBeginMarker(family);
    std::optional<std::string> block;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (lines[i] != begin) continue;
        if (block) {
            problem = "two blocks marked '" + begin + "'";
            return std::nullopt;
        }
        std::string text;
        std::size_t j = i + 1;
        for (; j < lines.size() && lines[j] != kReferenceEndMarker; ++j) text += lines[j] + "\n";
        if (j == lines.size()) {
            problem = "'" + begin + "' has no '" + std::string(kReferenceEndMarker) + "' after it";
            return std::nullopt;
        }
        block = text;
        i = j;
    }
    if (!block) problem = "no block marked '" + begin + "'";
    return block;
}

TEST(Reference, DocsBlocksAreTheGeneratedText) {
    const auto lines = docsLines();
    for (const std::string_view family : kReferenceFamilies) {
        std::string problem;
        const auto block = markedBlock(lines, family, problem);
        ASSERT_TRUE(block) << kDocsPath << ": " << problem << "; " << kRegenerate;
        EXPECT_EQ(*block, parameterReference(family))
            << kDocsPath << ": the " << family << " reference differs from the kinds' parameter lists; " << kRegenerate;
    }
}

TEST(Reference, DocsHaveNoBlockOfAnUnknownFamily) {
    const std::string prefix = "<!-- BEGIN generated: keyray help kinds";
    std::set<std::string> known;
    for (const std::string_view family : kReferenceFamilies) known.insert(referenceBeginMarker(family));
    for (const std::string& line : docsLines()) {
        if (line.rfind(prefix, 0) == 0) {
            EXPECT_TRUE(known.count(line)) << kDocsPath << ": unknown marker '" << line << "'";
        }
    }
}

TEST(Reference, AllFamiliesInOrder) {
    std::string all;
    for (const std::string_view family : kReferenceFamilies) all += (all.empty() ? "" : "\n") + parameterReference(family);
    EXPECT_EQ(parameterReference(), all);
    EXPECT_THROW(parameterReference("textures"), std::invalid_argument);
}

/// Checks every kind of \p Variant: described, each parameter named once and described, its range
/// sensible, and the kind and each parameter in the docs' block for \p family.
template <typename Variant>
void checkFamily(std::string_view family) {
    std::string problem;
    const std::string block = markedBlock(docsLines(), family, problem).value_or("");
    EXPECT_TRUE(problem.empty()) << problem << "; " << kRegenerate;
    std::set<std::string_view> kindNames;
    forEachAlternative<Variant>([&](auto tag) {
        using K = typename decltype(tag)::type;
        SCOPED_TRACE(std::string(family) + " kind '" + std::string(K::kName) + "'");
        EXPECT_FALSE(K::kName.empty());
        EXPECT_TRUE(kindNames.insert(K::kName).second) << "two kinds named " << K::kName;
        EXPECT_FALSE(K::kDoc.empty()) << "the kind has no kDoc";
        const std::string kind = "`" + std::string(K::kName) + "`";
        EXPECT_NE(block.find("- " + kind + ": "), std::string::npos) << "the kind is missing from " << kDocsPath << "; " << kRegenerate;
        std::set<std::string_view> paramNames;
        forEachParam<K>([&](const auto& param) {
            SCOPED_TRACE("parameter '" + std::string(param.name) + "'");
            EXPECT_FALSE(param.name.empty());
            EXPECT_TRUE(paramNames.insert(param.name).second) << "two parameters named " << param.name;
            EXPECT_FALSE(param.doc.empty()) << "the parameter has no doc string";
            if (param.range) {
                EXPECT_LE(param.range->min, param.range->max);
                EXPECT_FALSE(param.range->expected.empty()) << "the range has no 'expected' text";
            }
            EXPECT_NE(block.find("| " + kind + " | `" + std::string(param.name) + "` |"), std::string::npos)
                << "the parameter is missing from " << kDocsPath << "; " << kRegenerate;
        });
    });
}

TEST(Reference, EveryMaterialKindAndParameterIsDescribedAndInTheDocs) {
    checkFamily<materials::MaterialKinds::Desc>("materials");
}

TEST(Reference, EveryLightKindAndParameterIsDescribedAndInTheDocs) {
    checkFamily<lights::LightKinds::Desc>("lights");
}

TEST(Reference, RowsShowTypeDefaultAndRangeAsTheSceneFileSpellsThem) {
    const std::string materials = parameterReference("materials"), lights = parameterReference("lights");
    EXPECT_EQ(materials.rfind("### Material kinds\n\n- `diffuse`: Lambertian diffuse reflection.\n", 0), 0u) << materials;
    EXPECT_NE(materials.find("\n| kind | parameter | type | default | range | meaning |\n|---|---|---|---|---|---|\n"), std::string::npos);
    EXPECT_NE(materials.find("\n| `diffuse` | `color` | colour | `[0.8, 0.8, 0.8]` |  | albedo |\n"), std::string::npos) << materials;
    EXPECT_NE(materials.find("\n| `metal` | `roughness` | number | `0.2` | `[0, 1]` | GGX alpha = roughness^2 |\n"), std::string::npos)
        << materials;
    EXPECT_NE(lights.find("\n| `spot` | `target` | point | unset |  | a point to aim at, instead of direction |\n"), std::string::npos)
        << lights;
    EXPECT_NE(lights.find("\n| `spot` | `direction` | direction | `[0, -1, 0]` |  |"), std::string::npos) << lights;
    EXPECT_NE(lights.find("\n| `spot` | `blend` | number | `0.15` | `[0, 1]` |"), std::string::npos) << lights;
    EXPECT_NE(lights.find("\n| `point` | `position` | `[x, y, z]` | `[0, 5, 0]` |  |"), std::string::npos) << lights;
    EXPECT_NE(lights.find("\n| `point` | `intensity` | number | `1` | `[0, 1e12]` |"), std::string::npos) << lights;
    EXPECT_NE(lights.find("\n| `quad` | `size` | `[width, height]` | `[1, 1]` | `[1e-9, 1e9]` |"), std::string::npos) << lights;
    EXPECT_EQ(lights.back(), '\n');
}

}  // namespace
}  // namespace keyray::scene
