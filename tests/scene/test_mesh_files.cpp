// Model files: OBJ and Bézier patches, good and bad, and the teapot's tessellation.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>

namespace keyray::scene {
namespace {

const std::string kData = std::string(KEYRAY_SOURCE_DIR) + "/tests/scene/data/";
const std::string kTeapot = std::string(KEYRAY_SOURCE_DIR) + "/scenes/teapot.bpt";

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(Obj, QuadsFannedWithFileNormalsAndMaterialColour) {
    const auto mesh = loadObj(kData + "cube.obj");
    EXPECT_EQ(mesh->triangleCount(), 12u);
    EXPECT_EQ(mesh->positions.size(), 24u);  // a vertex per (position, normal)
    ASSERT_TRUE(mesh->defaultColor);
    EXPECT_EQ(*mesh->defaultColor, glm::dvec3(0.9f, 0.5f, 0.1f));
    for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
        // the file's normals point out, and the winding agrees with them
        const glm::vec3 a = mesh->positions[mesh->indices[3 * t]], b = mesh->positions[mesh->indices[3 * t + 1]],
                        c = mesh->positions[mesh->indices[3 * t + 2]];
        const glm::vec3 n = mesh->normals[mesh->indices[3 * t]];
        EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0);
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0);
    }
}

TEST(Obj, SmoothingGroupsGiveSmoothNormalsAndDegenerateTrianglesAreDropped) {
    const auto mesh = loadObj(kData + "smooth.obj");
    EXPECT_EQ(mesh->triangleCount(), 8u);
    EXPECT_EQ(mesh->droppedTriangles, 1u);
    EXPECT_EQ(mesh->positions.size(), 6u);  // shared: one smooth normal per vertex
    for (std::size_t v = 0; v < mesh->positions.size(); ++v)
        EXPECT_NEAR(glm::dot(mesh->normals[v], glm::normalize(mesh->positions[v])), 1, 1e-6);
}

TEST(Obj, BadFilesGiveExactErrors) {
    EXPECT_EQ(errorOf([] { loadObj(kData + "bad-index.obj"); }),
              kData + "bad-index.obj: triangle 1: vertex index 9 is out of range (the file has 3 vertices)");
    EXPECT_EQ(errorOf([] { loadObj(kData + "nan.obj"); }), kData + "nan.obj:2: expected a finite number, got 'nan'");
    const std::string negative = errorOf([] { loadObj(kData + "negative-index.obj"); });
    EXPECT_EQ(negative.rfind(kData + "negative-index.obj: triangle 1: vertex index ", 0), 0u) << negative;
    EXPECT_NE(negative.find("is out of range (the file has 3 vertices)"), std::string::npos) << negative;
    EXPECT_EQ(errorOf([] { loadObj(kData + "missing.obj"); }), kData + "missing.obj: no such file");
}

TEST(BezierPatches, BadFilesGiveExactErrors) {
    EXPECT_EQ(errorOf([] { readBezierPatches(kData + "short.bpt"); }), kData + "short.bpt:5: unexpected end of file");
    EXPECT_EQ(errorOf([] { readBezierPatches(kData + "degree.bpt"); }),
              kData + "degree.bpt:2: only bicubic patches are supported (degrees 3 3), got 2 3");
    EXPECT_EQ(errorOf([] { readBezierPatches(kData + "word.bpt"); }), kData + "word.bpt:4: expected a number, got 'x'");
}

TEST(BezierPatches, TeapotTessellationIsWatertightAlongSharedEdges) {
    const auto patches = readBezierPatches(kTeapot);
    ASSERT_EQ(patches.size(), 32u);
    const int n = 8;
    const auto mesh = tessellate(patches, n);
    const std::size_t perPatch = std::size_t((n + 1) * (n + 1));
    ASSERT_EQ(mesh->positions.size(), perPatch * 32);
    // The four boundary curves of a patch, as control-point indices (u = 0, u = 1, v = 0, v = 1)
    const int edges[4][4] = {{0, 1, 2, 3}, {12, 13, 14, 15}, {0, 4, 8, 12}, {3, 7, 11, 15}};
    auto vertex = [&](std::size_t patch, int edge, int k) {
        // k-th tessellated vertex along the edge, in the edge's control-point order
        const int i = edge == 0 ? 0 : edge == 1 ? n : k, j = edge == 0 || edge == 1 ? k : edge == 2 ? 0 : n;
        return mesh->positions[patch * perPatch + std::size_t(i * (n + 1) + j)];
    };
    int shared = 0;
    for (std::size_t a = 0; a < patches.size(); ++a)
        for (std::size_t b = a + 1; b < patches.size(); ++b)
            for (int ea = 0; ea < 4; ++ea)
                for (int eb = 0; eb < 4; ++eb)
                    for (bool reversed : {false, true}) {
                        bool same = true;
                        for (int k = 0; k < 4 && same; ++k)
                            same = glm::length(patches[a][std::size_t(edges[ea][k])] - patches[b][std::size_t(edges[eb][reversed ? 3 - k : k])]) < 1e-9;
                        if (!same) continue;
                        ++shared;
                        for (int k = 0; k <= n; ++k)
                            EXPECT_LT(glm::length(vertex(a, ea, k) - vertex(b, eb, reversed ? n - k : k)), 1e-5f) << a << " " << b;
                    }
    EXPECT_GE(shared, 40);  // the body, rim, lid, bottom, handle and spout seams
}

TEST(BezierPatches, TeapotNormalsPointOutwardAndArePoleSafe) {
    const auto mesh = tessellate(readBezierPatches(kTeapot), 12);
    double volume = 0;
    for (std::size_t t = 0; t < mesh->indices.size(); t += 3) {
        const glm::dvec3 a = mesh->positions[mesh->indices[t]], b = mesh->positions[mesh->indices[t + 1]], c = mesh->positions[mesh->indices[t + 2]];
        volume += glm::dot(a, glm::cross(b, c)) / 6;
    }
    EXPECT_GT(volume, 10);  // about 6.4 x 4 x 3.15 in its bounds
    std::size_t body = 0, outward = 0;
    for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
        const glm::vec3 p = mesh->positions[v], nrm = mesh->normals[v];
        ASSERT_NEAR(glm::length(nrm), 1, 1e-5) << v;
        // The body's sides (away from the handle and spout plane, between bottom and rim) face away from the axis
        if (std::fabs(p.y) > 0.9f && p.z > 0.3f && p.z < 2.3f) {
            ++body;
            outward += glm::dot(nrm, glm::vec3(p.x, p.y, 0)) > 0;
        }
        // The poles: the lid's knob top and the bottom's centre
        if (std::fabs(p.x) < 1e-6f && std::fabs(p.y) < 1e-6f) {
            if (p.z > 3) {
                EXPECT_GT(nrm.z, 0.999f);
            }
            if (p.z < 1e-6f) {
                EXPECT_LT(nrm.z, -0.999f);
            }
        }
    }
    EXPECT_GT(body, 100u);
    EXPECT_EQ(outward, body);
}

TEST(Loader, MeshShapesAreLoadedOnceAndNamedFilesChecked) {
    const std::string yaml = "keyray: 1\nobjects:\n"
                             "  - {name: a, shape: {type: mesh, file: cube.obj}}\n"
                             "  - {name: b, shape: {type: mesh, file: cube.obj}, material: {color: [1, 1, 1]}}\n"
                             "  - {name: c, shape: {type: bezier_patches, file: ../../../scenes/teapot.bpt, tessellation: 4}}\n";
    const SceneDesc s = parseScene(yaml, "scene.yaml", kData);
    EXPECT_EQ(s.objects[0].shape.mesh(), s.objects[1].shape.mesh());  // one load, one prototype
    EXPECT_EQ(s.objects[0].material.color()->value(0), glm::dvec3(0.9f, 0.5f, 0.1f));  // the .mtl colour
    EXPECT_EQ(s.objects[1].material.color()->value(0), glm::dvec3(1));
    EXPECT_EQ(s.objects[2].shape.mesh()->positions.size(), 32u * 25u);
    try {
        parseScene("keyray: 1\nobjects:\n  - {shape: {type: mesh, file: nope.obj}}\n", "scene.yaml", kData);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "scene.yaml:3:32: objects[0].shape.file: " + kData + "nope.obj: no such file");
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
    }
    try {
        parseScene("keyray: 1\nobjects:\n  - {shape: {type: mesh, file: bad-index.obj}}\n", "scene.yaml", kData);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "scene.yaml:3:32: objects[0].shape.file: " + kData +
                                             "bad-index.obj: triangle 1: vertex index 9 is out of range (the file has 3 vertices)");
        EXPECT_EQ(e.kind(), ErrorKind::Data);
    }
}

}  // namespace
}  // namespace keyray::scene
