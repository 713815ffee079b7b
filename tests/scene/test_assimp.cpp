// Models through Assimp: PLY and STL written as text here, FBX and Collada written by Assimp's own
// exporters (tests/scene/assimp_scene.hpp); hierarchy, node animation sampled against the written keys,
// materials, the file's up axis and unit, `up:` on an object, textures kept inside the model's folder.

#include "assimp_scene.hpp"

#include <keyray/core/error.hpp>
#include <keyray/scene/assimp_import.hpp>
#include <keyray/scene/deform.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <unistd.h>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

class AssimpTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("keyray-assimp-" + std::to_string(getpid()) + "-" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string file(const std::string& name) const { return (dir / name).string(); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(dir / name, std::ios::binary) << text;
        return file(name);
    }
    SceneDesc scene(const std::string& objects) const { return parseScene("keyray: 1\nrender: {fps: 4}\nobjects:\n" + objects, "scene.yaml", dir.string()); }
    /// The message and kind of the error \p f throws
    template <typename F>
    static std::string errorOf(F f, ErrorKind* kind = nullptr) {
        try {
            f();
        } catch (const Error& e) {
            if (kind) *kind = e.kind();
            return e.what();
        }
        return "no error";
    }
    fs::path dir;
};

int indexOf(const SceneDesc& s, const std::string& name) {
    for (std::size_t i = 0; i < s.objects.size(); ++i)
        if (s.objects[i].name == name) return int(i);
    return -1;
}

void expectNear(const glm::dvec3& got, const glm::dvec3& want, double tolerance, const std::string& what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << " component " << c;
}

const char* const kPly = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float nx
property float ny
property float nz
property uchar red
property uchar green
property uchar blue
element face 1
property list uchar int vertex_indices
end_header
0 0 0 0 0 1 255 0 0
2 0 0 0 0 1 0 255 0
2 1 0 0 0 1 0 0 255
0 1 0 0 0 1 255 255 255
4 0 1 2 3
)";

TEST_F(AssimpTest, PlyQuadIsTwoTrianglesWithItsNormalsAndColours) {
    const auto mesh = loadAssimpMesh(write("quad.ply", kPly));
    EXPECT_EQ(mesh->triangleCount(), 2u);
    ASSERT_EQ(mesh->positions.size(), 4u);
    ASSERT_EQ(mesh->normals.size(), 4u);
    ASSERT_EQ(mesh->attributes.colors.size(), 4u);
    for (std::size_t v = 0; v < 4; ++v) {
        EXPECT_EQ(mesh->normals[v], glm::vec3(0, 0, 1));
        EXPECT_EQ(mesh->positions[v].z, 0.0f);
    }
    EXPECT_EQ(mesh->attributes.colors[0], glm::vec4(1, 0, 0, 1));
    EXPECT_FALSE(mesh->material);  // PLY has no materials: the object keeps its own
    EXPECT_FALSE(mesh->defaultColor);
    // In a scene, as a mesh shape, with `up: z` turning Z to Y
    const SceneDesc s = scene("  - {name: q, shape: {type: mesh, file: quad.ply}, up: z}\n");
    const auto turned = s.objects[0].shape.mesh();
    ASSERT_EQ(turned->positions.size(), 4u);
    for (std::size_t v = 0; v < 4; ++v) {
        EXPECT_EQ(turned->normals[v], glm::vec3(0, 1, 0));  // the file's +Z is up
        EXPECT_EQ(turned->positions[v], glm::vec3(mesh->positions[v].x, mesh->positions[v].z, -mesh->positions[v].y));
    }
}

const char* const kStl = R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 3
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 3
  vertex 0 1 0
 endloop
endfacet
facet normal 0.9 0.3 0.3
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 3
 endloop
endfacet
endsolid tetra
)";

TEST_F(AssimpTest, StlTetrahedronAndItsUpAxis) {
    write("tetra.stl", kStl);
    const SceneDesc s = scene("  - {name: as_is, shape: {type: mesh, file: tetra.stl}}\n  - {name: upright, shape: {type: mesh, file: tetra.stl}, up: z}\n");
    const auto asIs = s.objects[0].shape.mesh(), upright = s.objects[1].shape.mesh();
    EXPECT_EQ(asIs->triangleCount(), 4u);
    float topY = 0, topZ = 0, uprightY = 0;
    for (const glm::vec3& p : asIs->positions) topY = std::max(topY, p.y), topZ = std::max(topZ, p.z);
    for (const glm::vec3& p : upright->positions) uprightY = std::max(uprightY, p.y);
    EXPECT_EQ(topY, 1.0f);
    EXPECT_EQ(topZ, 3.0f);
    EXPECT_EQ(uprightY, 3.0f);  // the tip, at z = 3 in the file, is up
    // One turned copy per file and axis, shared by the objects that ask for it
    const SceneDesc twice = scene("  - {name: a, shape: {type: mesh, file: tetra.stl}, up: z}\n  - {name: b, shape: {type: mesh, file: tetra.stl}, up: z}\n");
    EXPECT_EQ(twice.objects[0].shape.mesh(), twice.objects[1].shape.mesh());
}

TEST_F(AssimpTest, UpKeyErrors) {
    write("tetra.stl", kStl);
    EXPECT_EQ(errorOf([&] { scene("  - {name: a, shape: {type: mesh, file: tetra.stl}, up: w}\n"); }),
              "scene.yaml:4:57: objects[0].up: expected x, y, z, -x, -y or -z, got 'w'");
    EXPECT_EQ(errorOf([&] { scene("  - {name: a, shape: {type: box}, up: z}\n"); }),
              "scene.yaml:4:39: objects[0].up: only an object with a mesh shape has a model to turn upright");
}

/// Samples the mover's world transform against the written keys under base (0, 5, 0) and the importing
/// object, \p keyrayFromFile the file's axes and unit as keyray should apply them
void expectMoverAnimated(const SceneDesc& s, const std::string& prefix, const glm::dmat4& keyrayFromFile, double tolerance) {
    const int mover = indexOf(s, prefix + "/mover");
    ASSERT_GE(mover, 0);
    ASSERT_GE(indexOf(s, prefix + "/mover#mesh"), 0);
    EXPECT_EQ(s.objects[std::size_t(indexOf(s, prefix + "/mover#mesh"))].parent, mover);
    EXPECT_EQ(s.objects[std::size_t(mover)].parent, indexOf(s, prefix + "/base"));
    for (double t : {0.0, 0.25, 0.5, 1.0, 1.6, 2.0, 3.0}) {
        const std::vector<glm::dmat4> world = worldTransforms(s, t);
        const glm::dmat4 expected = keyrayFromFile * glm::translate(glm::dmat4(1), glm::dvec3(0, 5, 0)) * test::moverAt(t);
        for (const glm::dvec3 corner : {glm::dvec3(0), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0)})
            expectNear(glm::dvec3(world[std::size_t(mover)] * glm::dvec4(corner, 1)), glm::dvec3(expected * glm::dvec4(corner, 1)), tolerance,
                       "t=" + std::to_string(t));
    }
}

TEST_F(AssimpTest, FbxHierarchyAndNodeAnimation) {
    for (const char* format : {"fbxa"}) {  // Assimp 5.2 cannot read back its own binary FBX ("block offset is out of range")
        test::writeAnimatedScene(file("wave.fbx"), format);
        const SceneDesc s = scene("  - {name: thing, model: wave.fbx}\n");
        expectMoverAnimated(s, "thing", glm::dmat4(0.01), 1e-5);  // Assimp writes UnitScaleFactor 1: centimetres
        const ObjectDesc& part = s.objects[std::size_t(indexOf(s, "thing/mover#mesh"))];
        EXPECT_EQ(part.shape.mesh()->triangleCount(), 1u);
        // The classic material on pbr: Kd the base colour, Ks 0.5 ior 1.5, shininess 10 roughness 0.64
        const auto* pbr = part.material.as<materials::Pbr>();
        ASSERT_TRUE(pbr) << format;
        expectNear(pbr->baseColor.value(0), glm::dvec3(0.2, 0.4, 0.6), 1e-6, "base colour");
        EXPECT_NEAR(pbr->ior.value(0), 1.5, 1e-6);
        EXPECT_NEAR(pbr->roughness.value(0), roughnessOfShininess(10), 1e-6);
        const auto clips = assimpClips(file("wave.fbx"));
        ASSERT_EQ(clips.size(), 1u);
        EXPECT_NEAR(clips[0].seconds, 2, 1e-6);
    }
}

TEST_F(AssimpTest, FbxUpAxisAndUnitScaleFactor) {
    // Blender's Z-up axes (up +Z, front -Y, right +X) in metres (UnitScaleFactor 100)
    test::writeAnimatedScene(file("ascii.fbx"), "fbxa");
    std::ifstream in(file("ascii.fbx"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto set = [&](const std::string& key, const std::string& value) {
        const std::regex property("(P: \"" + key + "\", \"[a-z]+\", \"[A-Za-z]+\", \"\",) *[-0-9.]+");
        ASSERT_TRUE(std::regex_search(text, property)) << key;
        text = std::regex_replace(text, property, "$1 " + value);
    };
    set("UpAxis", "2");
    set("FrontAxis", "1");
    set("FrontAxisSign", "-1");
    set("UnitScaleFactor", "100");
    write("zup.fbx", text);
    const SceneDesc s = scene("  - {name: z, model: {file: zup.fbx, animation: Wave}}\n");
    // keyray's Y is the file's Z, keyray's Z the file's -Y: a turn of -90 degrees about X
    const glm::dmat4 keyrayFromFile = glm::rotate(glm::dmat4(1), glm::radians(-90.0), glm::dvec3(1, 0, 0));
    expectMoverAnimated(s, "z", keyrayFromFile, 1e-5);
    // The whole file as one mesh: the same axes, at rest
    const auto mesh = loadAssimpMesh(file("zup.fbx"));
    ASSERT_EQ(mesh->positions.size(), 3u);
    expectNear(glm::dvec3(mesh->positions[0]), glm::dvec3(keyrayFromFile * glm::dvec4(0, 5, 0, 1)), 1e-5, "rest");
}

TEST_F(AssimpTest, ColladaUnitAndUpAxisAndAnimation) {
    test::writeAnimatedScene(file("wave.dae"), "collada");
    std::ifstream in(file("wave.dae"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = std::regex_replace(text, std::regex("<unit [^>]*/>"), "<unit name=\"centimeter\" meter=\"0.01\" />");
    text = std::regex_replace(text, std::regex("<up_axis>[A-Z_]+</up_axis>"), "<up_axis>Z_UP</up_axis>");
    write("zup.dae", text);
    const SceneDesc s = scene("  - {name: d, model: zup.dae}\n");
    const glm::dmat4 keyrayFromFile = glm::scale(glm::rotate(glm::dmat4(1), glm::radians(-90.0), glm::dvec3(1, 0, 0)), glm::dvec3(0.01));
    expectMoverAnimated(s, "d", keyrayFromFile, 1e-5);
}

TEST_F(AssimpTest, ClipSelection) {
    test::writeAnimatedScene(file("wave.fbx"), "fbxa");
    const SceneDesc still = scene("  - {name: thing, model: {file: wave.fbx, animation: none}}\n");
    const int mover = indexOf(still, "thing/mover");
    EXPECT_EQ(worldTransforms(still, 0.0)[std::size_t(mover)], worldTransforms(still, 2.0)[std::size_t(mover)]);
    ErrorKind kind{};
    EXPECT_EQ(errorOf([&] { scene("  - {name: thing, model: {file: wave.fbx, animation: Run}}\n"); }, &kind),
              "scene.yaml:4:54: objects[0].model.animation: " + file("wave.fbx") + ": has no animation 'Run' (it has 'Wave')");
    EXPECT_EQ(kind, ErrorKind::Data);
    // By index as by name, alone and in a list (the docs promise both)
    const SceneDesc byName = scene("  - {name: thing, model: {file: wave.fbx, animation: Wave}}\n");
    for (const char* animation : {"0", "[{clip: 0}]"}) {
        const SceneDesc byIndex = scene(std::string("  - {name: thing, model: {file: wave.fbx, animation: ") + animation + "}}\n");
        for (double t : {0.5, 1.5})
            EXPECT_EQ(worldTransforms(byIndex, t)[std::size_t(mover)], worldTransforms(byName, t)[std::size_t(mover)]) << animation << " at " << t;
    }
    EXPECT_NE(worldTransforms(byName, 0.5)[std::size_t(mover)], worldTransforms(still, 0.5)[std::size_t(mover)]);
}

TEST_F(AssimpTest, TexturesStayInsideTheModelsFolder) {
    fs::create_directories(dir / "model");
    write("model/wood.png", "not really a png: only its place is checked here");
    test::writeAnimatedScene(file("model/in.fbx"), "fbxa", "wood.png");
    const SceneDesc s = scene("  - {name: t, model: model/in.fbx}\n");
    const auto& textures = s.objects[std::size_t(indexOf(s, "t/mover#mesh"))].material.textures.params;
    ASSERT_EQ(textures.size(), 1u);
    EXPECT_EQ(textures[0].param, "base_color");
    EXPECT_EQ(fs::path(textures[0].texture.path).filename(), "wood.png");

    write("outside.png", "x");
    test::writeAnimatedScene(file("model/out.fbx"), "fbxa", "../outside.png");
    ErrorKind kind{};
    EXPECT_EQ(errorOf([&] { scene("  - {name: t, model: model/out.fbx}\n"); }, &kind),
              "scene.yaml:4:5: objects[0].model: " + file("model/out.fbx") +
                  ": material 'painted' diffuse texture '../outside.png' is outside the model's folder (references stay inside it)");
    EXPECT_EQ(kind, ErrorKind::Data);
}

TEST_F(AssimpTest, BrokenFilesAreDataErrors) {
    ErrorKind kind{};
    const std::string truncated = write("cut.ply", std::string(kPly).substr(0, 300));
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(truncated); }, &kind), truncated + ": its header declares 5 elements, but only 2 lines follow it: cut short?");
    EXPECT_EQ(kind, ErrorKind::Data);
    const std::string cutStl = write("cut.stl", std::string(kStl).substr(0, 200));
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(cutStl); }), cutStl + ": an ASCII STL file without 'endsolid': cut short?");
    const std::string garbage = write("garbage.fbx", "Kaydara FBX Binary  \x00\x1a\x00garbage");
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(garbage); }).rfind(garbage + ": cannot be read: '", 0), 0u);
    const std::string empty = write("empty.stl", "");
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(empty); }), empty + ": is empty (0 bytes)");
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(file("none.fbx")); }, &kind), file("none.fbx") + ": no such file");
    EXPECT_EQ(kind, ErrorKind::MissingInput);
    const std::string nan = write("nan.stl", std::regex_replace(kStl, std::regex("vertex 1 0 0"), "vertex nan 0 0"));
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(nan); }, &kind).rfind(nan + ": ", 0), 0u);
    EXPECT_EQ(kind, ErrorKind::Data);
}

TEST_F(AssimpTest, SkinnedVerticesFollowTheirBones) {
    test::writeSkinnedScene(file("bend.dae"), "collada");
    const SceneDesc s = scene("  - {name: leg, model: bend.dae, position: [10, 0, 0]}\n");
    const int body = indexOf(s, "leg/body#mesh");
    ASSERT_GE(body, 0);
    const auto& deformer = s.objects[std::size_t(body)].deformer;
    ASSERT_TRUE(deformer && deformer->skin);
    EXPECT_EQ(deformer->skin->joints.size(), 2u);
    EXPECT_EQ(deformer->space, 0);  // the importing object
    const auto base = deformer->base;
    for (double t : {0.0, 0.25, 0.5, 0.8, 1.0}) {
        const std::vector<glm::dmat4> world = worldTransforms(s, t);
        const DeformedMesh deformed = deformMesh(*deformer, world, t);
        ASSERT_EQ(deformed.positions.size(), base->positions.size());
        for (std::size_t v = 0; v < base->positions.size(); ++v) {
            // Which of the written vertices this is (Assimp may reorder them)
            int written = 0;
            for (int k = 0; k < 4; ++k)
                if (glm::length(glm::dvec3(base->positions[v]) - test::kSkinVertices[k]) < 1e-6) written = k;
            const glm::dvec3 inWorld = glm::dvec3(world[0] * glm::dvec4(glm::dvec3(deformed.positions[v]), 1));
            expectNear(inWorld, test::skinnedVertexAt(written, t) + glm::dvec3(10, 0, 0), 1e-5, "vertex " + std::to_string(written) + " t=" + std::to_string(t));
        }
    }
}

TEST(AssimpFormats, WhichExtensionsGoToAssimp) {
    for (const char* f : {"a.fbx", "a.FBX", "a.dae", "a.ply", "a.stl", "a.3ds", "a.blend", "a.x"}) EXPECT_TRUE(isAssimpFormat(f)) << f;
    for (const char* f : {"a.obj", "a.bpt", "a.gltf", "a.glb", "a.yaml", "a"}) EXPECT_FALSE(isAssimpFormat(f)) << f;
}

// Assimp parses in a child process first: its crash (a SIGBUS in its PLY reader, found by fuzz_assimp)
// ends the child, and this process gets the file's error
TEST_F(AssimpTest, ImporterCrashIsAnErrorOfTheFileNotOfTheProcess) {
    std::ifstream in(std::string(KEYRAY_SOURCE_DIR) + "/tests/bad/assimp/crash-ply.ply", std::ios::binary);
    const std::string path = write("crash.ply", std::string(std::istreambuf_iterator<char>(in), {}));
    ErrorKind kind = ErrorKind::Internal;
    EXPECT_EQ(errorOf([&] { loadAssimpMesh(path); }, &kind), path + ": cannot be read: the importer crashed (SIGBUS) on this file");
    EXPECT_EQ(kind, ErrorKind::Data);
    // The same bytes parse again for a file that does not crash
    EXPECT_EQ(loadAssimpMesh(write("tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"))
                  ->indices.size(),
              3u);
}

}  // namespace
}  // namespace keyray::scene
