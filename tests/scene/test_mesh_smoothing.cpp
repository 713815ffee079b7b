// Smooth shading of OBJ meshes without normals (`smooth:`), smoothing groups, and load progress.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <sstream>

namespace keyray::scene {
namespace {

const std::string kData = std::string(KEYRAY_SOURCE_DIR) + "/tests/scene/data/";

shapes::Smoothing smooth(double angle) { return {true, angle}; }

/// Every triangle's corner normals lean the way its winding faces
void expectNormalsAgreeWithWinding(const MeshData& mesh) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                        c = mesh.positions[mesh.indices[3 * t + 2]];
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 n = mesh.normals[mesh.indices[3 * t + std::size_t(k)]];
            EXPECT_NEAR(glm::length(n), 1, 1e-5);
            EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0) << t;
        }
    }
}

TEST(ObjSmoothing, WithoutNormalsOrGroupsTheDefaultIsFlat) {
    const auto mesh = loadObj(kData + "plain-cube.obj");
    EXPECT_EQ(mesh->triangleCount(), 12u);
    EXPECT_EQ(mesh->positions.size(), 36u);  // a vertex per corner
    expectNormalsAgreeWithWinding(*mesh);
}

TEST(ObjSmoothing, TrueSmoothsAcrossEveryEdge) {
    const auto mesh = loadObj(kData + "plain-cube.obj", smooth(180));
    EXPECT_EQ(mesh->positions.size(), 8u);  // one vertex per position
    for (std::size_t v = 0; v < mesh->positions.size(); ++v)
        EXPECT_GT(glm::dot(mesh->normals[v], glm::normalize(mesh->positions[v])), 0.8f) << v;
}

TEST(ObjSmoothing, AnAngleKeepsSharperEdgesSharp) {
    // The cube's edges are at 90 degrees, the diagonals inside its faces at 0
    const auto mesh = loadObj(kData + "plain-cube.obj", smooth(30));
    EXPECT_EQ(mesh->positions.size(), 24u);  // a vertex per face corner
    expectNormalsAgreeWithWinding(*mesh);
    for (const glm::vec3& n : mesh->normals) EXPECT_NEAR(std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)}), 1, 1e-6);
    EXPECT_EQ(loadObj(kData + "plain-cube.obj", smooth(100))->positions.size(), 8u);
    EXPECT_EQ(loadObj(kData + "plain-cube.obj", smooth(0))->positions.size(), 24u);  // coplanar faces still join
}

TEST(ObjSmoothing, FileGroupsAreHonouredAndOffFacesStayFlat) {
    // Group 1 (top and +x side) shares 6 positions; the four faces that are off stay flat: 24 corners
    EXPECT_EQ(loadObj(kData + "groups-cube.obj")->positions.size(), 30u);
    EXPECT_EQ(loadObj(kData + "groups-cube.obj", smooth(180))->positions.size(), 30u);
    // 30 degrees splits group 1 along its 90 degree edge: two faces of 4
    const auto mesh = loadObj(kData + "groups-cube.obj", smooth(30));
    EXPECT_EQ(mesh->positions.size(), 32u);
    expectNormalsAgreeWithWinding(*mesh);
}

TEST(ObjSmoothing, FileNormalsAlwaysWin) {
    for (const shapes::Smoothing& s : {shapes::Smoothing{}, smooth(30), smooth(180)}) {
        const auto mesh = loadObj(kData + "cube.obj", s);
        EXPECT_EQ(mesh->positions.size(), 24u);  // a vertex per (position, file normal)
        expectNormalsAgreeWithWinding(*mesh);
    }
}

TEST(ObjSmoothing, TheLoaderReadsSmoothAndKeepsDifferentSmoothingApart) {
    const std::string yaml = "keyray: 1\nobjects:\n"
                             "  - {name: a, shape: {type: mesh, file: plain-cube.obj, smooth: 30}}\n"
                             "  - {name: b, shape: {type: mesh, file: plain-cube.obj, smooth: 30.0}}\n"
                             "  - {name: c, shape: {type: mesh, file: plain-cube.obj, smooth: true}}\n"
                             "  - {name: d, shape: {type: mesh, file: plain-cube.obj, smooth: false}}\n"
                             "  - {name: e, shape: {type: mesh, file: plain-cube.obj}}\n";
    const SceneDesc s = parseScene(yaml, "scene.yaml", kData);
    EXPECT_EQ(s.objects[0].shape.mesh(), s.objects[1].shape.mesh());
    EXPECT_EQ(s.objects[0].shape.mesh()->positions.size(), 24u);
    EXPECT_EQ(s.objects[2].shape.mesh()->positions.size(), 8u);
    EXPECT_EQ(s.objects[3].shape.mesh(), s.objects[4].shape.mesh());
    EXPECT_EQ(s.objects[3].shape.mesh()->positions.size(), 36u);
    EXPECT_FALSE(s.objects[0].shape == s.objects[2].shape);

    auto errorOf = [](const std::string& value) {
        try {
            parseScene("keyray: 1\nobjects:\n  - {shape: {type: mesh, file: plain-cube.obj, smooth: " + value + "}}\n", "scene.yaml", kData);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(errorOf("181"), "scene.yaml:3:56: objects[0].shape.smooth: expected true, false or an angle in degrees in [0, 180], got 181");
    EXPECT_EQ(errorOf("-1"), "scene.yaml:3:56: objects[0].shape.smooth: expected true, false or an angle in degrees in [0, 180], got -1");
    EXPECT_EQ(errorOf("yes"), "scene.yaml:3:56: objects[0].shape.smooth: expected true or false, got yes");
    EXPECT_EQ(errorOf("[1]").rfind("scene.yaml:3:56: objects[0].shape.smooth: expected a", 0), 0u) << errorOf("[1]");
}

TEST(ObjProgress, LinesOnlyWhenAsked) {
    std::ostringstream out;
    LoadProgress always{LoadProgress::When::Always, &out, false, 1.0};
    loadObj(kData + "plain-cube.obj", {}, always);
    const std::string text = out.str();
    EXPECT_NE(text.find("reading plain-cube.obj: 12 triangles, 100 %\n"), std::string::npos) << text;
    std::istringstream lines(text);
    std::size_t count = 0;
    for (std::string line; std::getline(lines, line); ++count) EXPECT_EQ(line.rfind("reading plain-cube.obj: 12 triangles, ", 0), 0u) << line;
    EXPECT_GE(count, 2u);
    EXPECT_LE(count, 11u);  // a line per 10 %

    // Auto: only on a terminal, and only once the load has taken more than the delay
    std::ostringstream quiet;
    loadObj(kData + "plain-cube.obj", {}, LoadProgress{LoadProgress::When::Auto, &quiet, false, 0.0});
    loadObj(kData + "plain-cube.obj", {}, LoadProgress{LoadProgress::When::Auto, &quiet, true, 60.0});
    loadObj(kData + "plain-cube.obj", {}, LoadProgress{LoadProgress::When::Never, &quiet, true, 0.0});
    EXPECT_EQ(quiet.str(), "");

    std::ostringstream terminal;
    loadObj(kData + "plain-cube.obj", {}, LoadProgress{LoadProgress::When::Auto, &terminal, true, 0.0});
    EXPECT_EQ(terminal.str().substr(0, 1), "\r");
    EXPECT_EQ(terminal.str().substr(terminal.str().size() - 4), "0 %\n");  // one line, rewritten, ended once
}

}  // namespace
}  // namespace keyray::scene
