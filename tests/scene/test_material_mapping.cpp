// The pbr material from the scene file, and what glTF and OBJ/.mtl materials become.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

/// A fresh folder for one test's files, removed afterwards.
class TempDir {
public:
    explicit TempDir(const std::string& name) : path_(fs::temp_directory_path() / ("keyray-" + name + "-" + std::to_string(getpid()))) {
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    const fs::path& path() const { return path_; }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }

private:
    fs::path path_;
};

const materials::Pbr& pbrOf(const ObjectDesc& o) {
    const auto* p = o.material.as<materials::Pbr>();
    if (!p) throw std::runtime_error(o.name + " has no pbr material");
    return *p;
}

TEST(PbrMaterial, ParsesEveryParameterAndTheObjectColourOverridesTheBaseColour) {
    const SceneDesc s = parseScene(R"(keyray: 1
materials:
  gold: {type: pbr, base_color: [1, 0.8, 0.3], metallic: 1, roughness: {keys: [[1, 0.2], [3, 0.6]]}, emission: [1, 0.5, 0],
         emission_strength: 3, transmission: 0.25, ior: 1.33, double_sided: 0}
objects:
  - {name: a, material: gold}
  - {name: b, material: gold, color: [0.1, 0.2, 0.3]}
  - {name: c, material: {type: pbr}}
)",
                                   "scene.yaml", ".");
    const materials::Pbr::State a = std::get<materials::Pbr::State>(evaluate(s, 2).objects[0].material);  // frame 2
    EXPECT_EQ(a.baseColor, glm::dvec3(1, 0.8, 0.3));
    EXPECT_EQ(a.metallic, 1);
    EXPECT_GT(a.roughness, 0.2);
    EXPECT_LT(a.roughness, 0.6);
    EXPECT_EQ(a.emission(), glm::dvec3(3, 1.5, 0));
    EXPECT_EQ(a.transmission, 0.25);
    EXPECT_EQ(a.ior, 1.33);
    EXPECT_FALSE(a.emitsBothSides());
    EXPECT_EQ(pbrOf(s.objects[1]).evaluate(1).baseColor, glm::dvec3(0.1, 0.2, 0.3));
    // The YAML defaults: a white dielectric of roughness 0.5
    const materials::Pbr::State c = pbrOf(s.objects[2]).evaluate(1);
    EXPECT_EQ(c.baseColor, glm::dvec3(1));
    EXPECT_EQ(c.metallic, 0);
    EXPECT_EQ(c.roughness, 0.5);
    EXPECT_EQ(c.emission(), glm::dvec3(0));
    EXPECT_EQ(c.ior, 1.5);
    EXPECT_TRUE(c.emitsBothSides());
}

TEST(PbrMaterial, OutOfRangeValuesAreLocatedErrors) {
    try {
        parseScene("keyray: 1\nmaterials:\n  m: {type: pbr, metallic: 1.5}\n", "scene.yaml", ".");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "scene.yaml:3:28: materials.m.metallic: expected a metallic factor in [0, 1], got 1.5");
        EXPECT_EQ(e.kind(), ErrorKind::Data);
    }
    try {
        parseScene("keyray: 1\nmaterials:\n  m: {type: pbr, ior: 0.5}\n", "scene.yaml", ".");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "scene.yaml:3:23: materials.m.ior: expected an index of refraction in [1, 10], got 0.5");
    }
}

}  // namespace
}  // namespace keyray::scene
