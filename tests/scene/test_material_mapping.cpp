// The pbr material from the scene file, and what glTF and OBJ/.mtl materials become.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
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

using PbrState = materials::Pbr::State;

/// Every value of a pbr state, against the expected one (given as {base_color, metallic, roughness,
/// emission, emission_strength, transmission, ior, double_sided}).
void expectPbr(const PbrState& got, const PbrState& want) {
    EXPECT_EQ(got.baseColor, want.baseColor);
    EXPECT_EQ(got.metallic, want.metallic);
    EXPECT_EQ(got.roughness, want.roughness);
    EXPECT_EQ(got.emission(), want.emission());
    EXPECT_EQ(got.transmission, want.transmission);
    EXPECT_EQ(got.ior, want.ior);
    EXPECT_EQ(got.emitsBothSides(), want.emitsBothSides());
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
    const PbrState a = std::get<PbrState>(evaluate(s, 2).objects[0].material);  // frame 2: roughness between its keys
    EXPECT_GT(a.roughness, 0.2);
    EXPECT_LT(a.roughness, 0.6);
    expectPbr(a, {glm::dvec3(1, 0.8, 0.3), 1, a.roughness, glm::dvec3(1, 0.5, 0), 3, 0.25, 1.33, 0});
    EXPECT_EQ(pbrOf(s.objects[1]).evaluate(1).baseColor, glm::dvec3(0.1, 0.2, 0.3));
    // The YAML defaults: a white dielectric of roughness 0.5
    expectPbr(pbrOf(s.objects[2]).evaluate(1), {glm::dvec3(1), 0, 0.5, glm::dvec3(0), 1, 0, 1.5, 1});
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

// --- glTF ---

/// A glTF file of one triangle per primitive: \p materials is the JSON array, \p primitives the
/// primitives' JSON (each naming accessor 0 for positions).
std::string gltfWith(const TempDir& dir, const std::string& materials, const std::string& primitives) {
    const float triangle[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::ofstream(dir.path() / "tri.bin", std::ios::binary).write(reinterpret_cast<const char*>(triangle), sizeof triangle);
    dir.write("m.gltf", R"({"asset": {"version": "2.0"},
  "buffers": [{"uri": "tri.bin", "byteLength": 36}], "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
  "materials": )" + materials + R"(, "meshes": [{"primitives": )" + primitives + R"(}],
  "nodes": [{"name": "n", "mesh": 0}], "scenes": [{"nodes": [0]}]})");
    return "keyray: 1\nobjects:\n  - {name: m, gltf: m.gltf}\n";
}

TEST(GltfMaterials, FactorsAndExtensionsBecomePbrParameters) {
    const TempDir dir("gltf-materials");
    const std::string yaml = gltfWith(dir, R"([
      {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 0.5], "metallicFactor": 0.25, "roughnessFactor": 0.75},
       "emissiveFactor": [1, 0.5, 0.25], "doubleSided": true,
       "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 8}, "KHR_materials_transmission": {"transmissionFactor": 0.6},
                      "KHR_materials_ior": {"ior": 1.33}, "KHR_materials_made_up": {"anything": [1, 2]}}},
      {"pbrMetallicRoughness": {"metallicFactor": 3, "roughnessFactor": -1}, "emissiveFactor": [2, 0, 0],
       "extensions": {"KHR_materials_ior": {"ior": "high"}}}])",
                                      R"([{"attributes": {"POSITION": 0}, "material": 0}, {"attributes": {"POSITION": 0}, "material": 1},
                                          {"attributes": {"POSITION": 0}}])");
    const SceneDesc s = parseScene(yaml, "scene.yaml", dir.path().string());
    // m, m/n, m/n#0, m/n#1, m/n#2
    ASSERT_EQ(s.objects.size(), 5u);
    expectPbr(pbrOf(s.objects[2]).evaluate(0), {glm::dvec3(0.2, 0.4, 0.6), 0.25, 0.75, glm::dvec3(1, 0.5, 0.25), 8, 0.6, 1.33, 1});
    // Out-of-range factors are clamped into the kind's ranges, a malformed extension value ignored
    expectPbr(pbrOf(s.objects[3]).evaluate(0), {glm::dvec3(1), 1, 0, glm::dvec3(1, 0, 0), 1, 0, 1.5, 0});
    // No material: the specification's default, a rough white one-sided metal
    expectPbr(pbrOf(s.objects[4]).evaluate(0), {glm::dvec3(1), 1, 1, glm::dvec3(0), 1, 0, 1.5, 0});
}

TEST(GltfMaterials, KhronosSampleModelsKeepTheirFactors) {
    const std::string data = "/work/shared/data/gltf/";
    if (!fs::exists(data + "BoxTextured/BoxTextured.glb")) GTEST_SKIP() << "the Khronos sample models are not here";
    const TempDir dir("gltf-khronos");
    // BoxTextured: metallicFactor 0, the rest the defaults (its base colour is a texture)
    const SceneDesc box = parseScene("keyray: 1\nobjects:\n  - {name: box, gltf: " + data + "BoxTextured/BoxTextured.glb}\n", "scene.yaml", dir.path().string());
    expectPbr(pbrOf(box.objects.back()).evaluate(0), {glm::dvec3(1), 0, 1, glm::dvec3(0), 1, 0, 1.5, 0});
    // DamagedHelmet: emissiveFactor [1, 1, 1] (scaled by its emissive texture), metallic and roughness
    // factors left at 1 (scaled by its metallic-roughness texture), one-sided
    const SceneDesc helmet = parseScene("keyray: 1\nobjects:\n  - {name: helmet, gltf: " + data + "DamagedHelmet/DamagedHelmet.glb}\n", "scene.yaml", dir.path().string());
    expectPbr(pbrOf(helmet.objects.back()).evaluate(0), {glm::dvec3(1), 1, 1, glm::dvec3(1), 1, 0, 1.5, 0});
}

// --- OBJ and .mtl ---

const char* kMtl = R"(newmtl red
Kd 0.8 0.1 0.1
Ks 0.5 0.5 0.5
Ns 98
d 0.5
illum 2
newmtl mirror
Kd 0.1 0.1 0.1
Ks 0.9 0.8 0.7
illum 5
newmtl glass
Tf 0.9 1 0.95
Ni 1.33
illum 7
newmtl metal
Kd 0.2 0.3 0.4
Pr 0.35
Pm 1
Ke 2 1 0
)";

/// Four triangles, one per material of kMtl (or the first \p used of them), in that order.
std::string objWith(int used) {
    std::string obj = "mtllib m.mtl\n";
    const char* names[] = {"red", "mirror", "glass", "metal"};
    for (int t = 0; t < 4; ++t) {
        obj += "v " + std::to_string(t) + " 0 0\nv " + std::to_string(t + 1) + " 0 0\nv " + std::to_string(t) + " 1 0\n";
        obj += std::string("usemtl ") + names[t < used ? t : used - 1] + "\nf " + std::to_string(3 * t + 1) + " " +
               std::to_string(3 * t + 2) + " " + std::to_string(3 * t + 3) + "\n";
    }
    return obj;
}

TEST(ObjMaterials, EachMaterialBecomesAPartWithItsPbrNumbers) {
    const TempDir dir("obj-materials");
    dir.write("m.mtl", kMtl);
    dir.write("m.obj", objWith(4));
    const SceneDesc s = parseScene("keyray: 1\nobjects:\n  - {name: m, shape: {type: mesh, file: m.obj}, position: [0, 1, 0]}\n"
                                   "  - {name: whole, shape: {type: mesh, file: m.obj}, material: {type: diffuse}}\n",
                                   "scene.yaml", dir.path().string());
    // m keeps the first material's triangles; a child per other material, in order of first use
    ASSERT_EQ(s.objects.size(), 5u);
    EXPECT_EQ(s.objects[1].name, "m#mirror");
    EXPECT_EQ(s.objects[2].name, "m#glass");
    EXPECT_EQ(s.objects[3].name, "m#metal");
    for (int i = 0; i < 4; ++i) EXPECT_EQ(s.objects[std::size_t(i)].shape.mesh()->triangleCount(), 1u) << i;
    for (int i = 1; i < 4; ++i) EXPECT_EQ(s.objects[std::size_t(i)].parent, 0) << i;
    // Kd; Ks 0.5 -> F0 = 0.08 x 0.5 = 0.04 -> ior 1.5; Ns 98 -> alpha = sqrt(2 / 100), roughness = sqrt(alpha)
    const PbrState red = pbrOf(s.objects[0]).evaluate(0);
    EXPECT_NEAR(red.ior, 1.5, 1e-9);
    EXPECT_NEAR(red.roughness, std::sqrt(std::sqrt(0.02)), 1e-9);
    expectPbr(red, {glm::dvec3(0.8f, 0.1f, 0.1f), 0, red.roughness, glm::dvec3(0), 1, 0, red.ior, 1});
    EXPECT_EQ(s.objects[0].shape.mesh(), s.objects[4].shape.mesh()->parts[0].mesh);
    ASSERT_TRUE(s.objects[4].shape.mesh()->parts[0].material);
    EXPECT_EQ(s.objects[4].shape.mesh()->parts[0].material->opacity, 0.5);  // d, kept for cut-outs
    // illum 5: a mirror tinted by Ks
    expectPbr(pbrOf(s.objects[1]).evaluate(0), {glm::dvec3(0.9f, 0.8f, 0.7f), 1, 0, glm::dvec3(0), 1, 0, pbrOf(s.objects[1]).evaluate(0).ior, 1});
    // illum 7: glass with Ni, tinted by Tf
    expectPbr(pbrOf(s.objects[2]).evaluate(0), {glm::dvec3(0.9f, 1, 0.95f), 0, 0, glm::dvec3(0), 1, 1, 1.33f, 1});
    // The PBR extension: Pr, Pm; Ke is emission
    const PbrState metal = pbrOf(s.objects[3]).evaluate(0);
    expectPbr(metal, {glm::dvec3(0.2f, 0.3f, 0.4f), 1, 0.35f, glm::dvec3(2, 1, 0), 1, 0, metal.ior, 1});
    // A material given in the scene: one object, the whole mesh
    EXPECT_EQ(s.objects[4].name, "whole");
    EXPECT_EQ(s.objects[4].shape.mesh()->triangleCount(), 4u);
    EXPECT_TRUE(s.objects[4].material.as<materials::Diffuse>());
}

TEST(ObjMaterials, OneMaterialIsTheObjectsAndNoMtlKeepsTheDefault) {
    const TempDir dir("obj-one-material");
    dir.write("m.mtl", kMtl);
    dir.write("one.obj", objWith(1));
    dir.write("none.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const SceneDesc s = parseScene("keyray: 1\nobjects:\n  - {name: one, shape: {type: mesh, file: one.obj}}\n"
                                   "  - {name: tinted, shape: {type: mesh, file: one.obj}, color: [0, 1, 0]}\n"
                                   "  - {name: none, shape: {type: mesh, file: none.obj}}\n",
                                   "scene.yaml", dir.path().string());
    ASSERT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[0].shape.mesh()->triangleCount(), 4u);
    EXPECT_EQ(pbrOf(s.objects[0]).evaluate(0).baseColor, glm::dvec3(0.8f, 0.1f, 0.1f));
    EXPECT_EQ(pbrOf(s.objects[1]).evaluate(0).baseColor, glm::dvec3(0, 1, 0));  // the object's colour wins
    ASSERT_TRUE(s.objects[2].material.as<materials::Diffuse>());
    EXPECT_EQ(s.objects[2].material.color()->value(0), glm::dvec3(0.8));
}

}  // namespace
}  // namespace keyray::scene
