// Render-side texturing: UVs and their derivatives at hits, the camera footprint, UV derivatives by
// least squares, sRGB decoding and the UV transform in lookups, a textured material end to end, and
// determinism across thread counts with the texture cache.

#include "../cli/cli_runner.hpp"

#include <keyray/core/color.hpp>
#include <keyray/core/math.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/texturing.hpp>
#include <keyray/scene/loader.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>

namespace keyray::render {
namespace {

using cli::testing::runCli;
using cli::testing::TempFolder;

/// A W x H RGB image whose pixel (x, y) is (x / W, y / H, 0.5), written as \p path (8-bit for PNG).
void writeRamp(const std::string& path, int width, int height) {
    OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float v[3] = {float(x) / float(width), float(y) / float(height), 0.5f};
            image.setpixel(x, y, v, 3);
        }
    ASSERT_TRUE(image.write(path, OIIO::TypeDesc::UINT8)) << image.geterror();
}

TEST(Texturing, UvsAndTheirDerivativesAreInterpolatedAtHits) {
    scene::SceneDesc s;
    scene::ObjectDesc plane;
    plane.shape.kind = shapes::Plane{glm::dvec3(4, 1, 2)};
    plane.scale = anim::Vec3Channel(glm::dvec3(2, 1, 1));  // world x is twice object x
    s.objects.push_back(plane);
    EmbreeDevice device;
    RenderScene rs(s, device);
    rs.update(scene::evaluate(s, 1));
    SurfaceHit hit;
    // Object point (1, 0, 0.5) of the 4 x 2 plane: u = 1/4 + 1/2, v = 1/4 + 1/2
    ASSERT_TRUE(rs.intersect({2, 1, 0.5f}, {0, -1, 0}, 10, hit));
    EXPECT_NEAR(hit.uv[0].x, 0.75f, 1e-5f);
    EXPECT_NEAR(hit.uv[0].y, 0.75f, 1e-5f);
    EXPECT_EQ(hit.uv[1], glm::vec2(0));     // no second set
    EXPECT_EQ(hit.color, glm::vec4(1));     // no vertex colours
    // dp/du: the plane's 4 units along x, doubled by the scale; dp/dv: its 2 units along z
    EXPECT_NEAR(glm::distance(hit.dpdu, glm::vec3(8, 0, 0)), 0, 1e-4f);
    EXPECT_NEAR(glm::distance(hit.dpdv, glm::vec3(0, 0, 2)), 0, 1e-4f);
}

TEST(Texturing, SphereUvsRunRoundAndDown) {
    scene::SceneDesc s;
    scene::ObjectDesc ball;
    ball.shape.kind = shapes::Sphere{1.0};
    s.objects.push_back(ball);
    EmbreeDevice device;
    RenderScene rs(s, device);
    rs.update(scene::evaluate(s, 1));
    SurfaceHit hit;
    ASSERT_TRUE(rs.intersect({5, 0, 0}, {-1, 0, 0}, 10, hit));  // +X on the equator
    EXPECT_NEAR(hit.uv[0].x, 0, 1e-4f);
    EXPECT_NEAR(hit.uv[0].y, 0.5f, 1e-4f);
    ASSERT_TRUE(rs.intersect({0, 0, -5}, {0, 0, 1}, 10, hit));  // -Z: a quarter turn
    EXPECT_NEAR(hit.uv[0].x, 0.25f, 1e-4f);
    // dp/du runs round the equator: 2 pi long, towards -Z from +X's side... here from -Z towards -X
    EXPECT_NEAR(glm::distance(hit.dpdu, glm::vec3(-2 * kPi, 0, 0)), 0, 1e-3f);
    EXPECT_NEAR(glm::distance(hit.dpdv, glm::vec3(0, -kPi, 0)), 0, 1e-3f);
}

TEST(Texturing, TriangleDerivativesOfAMirroredTriangleFlipDpdu) {
    const glm::vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0, 1, 0);
    const TriangleDerivatives d = triangleDerivatives(p0, p1, p2, {0, 0}, {1, 0}, {0, 1});
    EXPECT_EQ(d.dpdu, glm::vec3(1, 0, 0));
    EXPECT_EQ(d.dpdv, glm::vec3(0, 1, 0));
    const TriangleDerivatives mirrored = triangleDerivatives(p0, p1, p2, {1, 0}, {0, 0}, {1, 1});
    EXPECT_EQ(mirrored.dpdu, glm::vec3(-1, 0, 0));
    EXPECT_EQ(mirrored.dpdv, glm::vec3(0, 1, 0));
    // Degenerate UVs: no derivatives (the finest level), never NaN
    const TriangleDerivatives flat = triangleDerivatives(p0, p1, p2, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f});
    EXPECT_EQ(flat.dpdu, glm::vec3(0));
}

/// A mesh of quads in the XY plane facing +Z, as two triangles each, from corner positions and UVs.
shapes::TriangleMesh quads(const std::vector<glm::vec3>& positions, const std::vector<glm::vec2>& uvs, const std::vector<unsigned>& corners) {
    shapes::TriangleMesh m;
    m.positions = positions;
    m.normals.assign(positions.size(), glm::vec3(0, 0, 1));
    m.attributes.uv[0] = uvs;
    for (std::size_t q = 0; q < corners.size(); q += 4)
        for (unsigned i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(corners[q + i]);
    return m;
}

TEST(Texturing, GeneratedTangentsFollowUAndTheirBitangentPointsUpTheImage) {
    // glTF UVs: v runs down the image, so the image's top (v = 0) is at y = 1
    shapes::TriangleMesh m = quads({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1}, {1, 1}, {1, 0}, {0, 0}}, {0, 1, 2, 3});
    generateTangents(m);
    ASSERT_EQ(m.attributes.tangents.size(), 4u);
    for (const glm::vec4& t : m.attributes.tangents) {
        EXPECT_NEAR(glm::distance(glm::vec3(t), glm::vec3(1, 0, 0)), 0, 1e-6f);
        EXPECT_EQ(t.w, 1.0f);
        EXPECT_NEAR(glm::distance(t.w * glm::cross(glm::vec3(0, 0, 1), glm::vec3(t)), glm::vec3(0, 1, 0)), 0, 1e-6f);  // up the image
    }
}

TEST(Texturing, MirroredUvsSplitTheSharedVerticesAndFlipTheHandedness) {
    // Two quads sharing the edge x = 1; the right one's u mirrors the left's (u = 2 - x)
    shapes::TriangleMesh m = quads({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}},
                                   {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}, {0, 0}}, {0, 1, 2, 3, 1, 4, 5, 2});
    generateTangents(m);
    EXPECT_EQ(m.positions.size(), 8u);  // the two vertices on the shared edge, once per side
    ASSERT_EQ(m.attributes.tangents.size(), 8u);
    ASSERT_EQ(m.attributes.uv[0].size(), 8u);
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const bool right = t >= 2;
        for (int k = 0; k < 3; ++k) {
            const glm::vec4 tangent = m.attributes.tangents[m.indices[3 * t + std::size_t(k)]];
            EXPECT_NEAR(glm::distance(glm::vec3(tangent), glm::vec3(right ? -1 : 1, 0, 0)), 0, 1e-6f) << t;
            EXPECT_EQ(tangent.w, right ? -1.0f : 1.0f) << t;
            // Both sides agree on which way is up the image
            EXPECT_NEAR(glm::distance(tangent.w * glm::cross(glm::vec3(0, 0, 1), glm::vec3(tangent)), glm::vec3(0, 1, 0)), 0, 1e-6f);
        }
    }
}

TEST(Texturing, ANormalMapBendsTheShadingNormalInTheTangentFrame) {
    TempFolder dir("texturing-normal");
    // A constant tangent-space normal 45 degrees towards +tangent: rgb = (n + 1) / 2
    const float s = std::sqrt(0.5f);
    OIIO::ImageBuf image(OIIO::ImageSpec(4, 4, 3, OIIO::TypeDesc::FLOAT));
    const float value[3] = {(s + 1) / 2, 0.5f, (s + 1) / 2};
    OIIO::ImageBufAlgo::fill(image, value);
    ASSERT_TRUE(image.write(dir.file("bent.exr")));
    scene::SceneDesc desc;
    scene::ObjectDesc plane;
    plane.shape.kind = shapes::Plane{glm::dvec3(2, 1, 2)};
    scene::NormalMap map;
    map.texture.path = dir.file("bent.exr");
    map.texture.where = "bent.exr";
    map.texture.colorSpace = scene::TextureColorSpace::Linear;
    plane.material.textures.normalMap = map;
    desc.objects.push_back(plane);
    EmbreeDevice device;
    RenderScene rs(desc, device);
    const scene::FrameSnapshot frame = scene::evaluate(desc, 1);
    rs.update(frame);
    SceneTextures textures(desc, true, 8);
    SurfaceHit hit;
    ASSERT_TRUE(rs.intersect({0.2f, 1, 0.3f}, {0, -1, 0}, 10, hit));
    // The plane's u runs along +X: the tangent; its normal is +Y
    EXPECT_NEAR(glm::distance(glm::vec3(hit.tangent), glm::vec3(1, 0, 0)), 0, 1e-5f);
    scene::MaterialState material = frame.objects[0].material;
    ASSERT_TRUE(textures.textured(0));
    textures.apply(0, hit, {}, material);
    EXPECT_NEAR(glm::distance(hit.shadingNormal, glm::vec3(s, s, 0)), 0, 1e-4f);
    // Scale 0 flattens the map's x and y: the surface normal again
    desc.objects[0].material.textures.normalMap->scale = 0;
    SceneTextures flat(desc, true, 8);
    ASSERT_TRUE(rs.intersect({0.2f, 1, 0.3f}, {0, -1, 0}, 10, hit));
    flat.apply(0, hit, {}, material);
    EXPECT_NEAR(glm::distance(hit.shadingNormal, glm::vec3(0, 1, 0)), 0, 1e-5f);
}

/// An RGBA PNG whose left half has alpha 0 and right half alpha 1 (colour white), 16 x 16.
void writeHalfAlpha(const std::string& path) {
    OIIO::ImageSpec spec(16, 16, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageBuf image(spec);
    const float clear[4] = {1, 1, 1, 0}, solid[4] = {1, 1, 1, 1};
    OIIO::ImageBufAlgo::fill(image, clear, OIIO::ROI(0, 8, 0, 16, 0, 1, 0, 4));
    OIIO::ImageBufAlgo::fill(image, solid, OIIO::ROI(8, 16, 0, 16, 0, 1, 0, 4));
    ASSERT_TRUE(image.write(path));
}

/// The mean of channel 0 over columns [x0, x1) of an image's middle row band.
float meanRed(const OIIO::ImageBuf& image, int x0, int x1) {
    double sum = 0;
    int n = 0;
    for (int y = image.spec().height / 4; y < 3 * image.spec().height / 4; ++y)
        for (int x = x0; x < x1; ++x, ++n) sum += image.getchannel(x, y, 0, 0);
    return float(sum / n);
}

TEST(Texturing, AMaskCutsOutCameraAndShadowRays) {
    TempFolder dir("texturing-mask");
    writeHalfAlpha(dir.file("half.png"));
    // Camera rays: a black card over a white sky, its left half (u < 0.5, on the image's right) cut out
    dir.write("camera.yaml", R"(keyray: 1
render: {resolution: [32, 32], spp: 4, max_bounces: 0, seed: 1}
camera: {position: [0, 4, 0.001], look_at: [0, 0, 0], up: [0, 0, 1], fov: 30}
environment: {color: [1, 1, 1]}
objects:
  - {name: card, shape: {type: quad, size: 3}, material: {color: [0, 0, 0], alpha_mode: mask, alpha: {texture: half.png}}}
)");
    ASSERT_EQ(runCli({"render", dir.file("camera.yaml"), "-o", dir.file("camera_####.exr"), "--quiet"}).code, 0);
    const OIIO::ImageBuf camera(dir.file("camera_0001.exr"));
    EXPECT_NEAR(meanRed(camera, 20, 32), 1.0f, 1e-3f);  // the sky through the cut-out half
    EXPECT_NEAR(meanRed(camera, 0, 12), 0.0f, 1e-3f);   // the card's solid half
    // Shadow rays: the same card between a light straight above and a floor; a camera below the card
    dir.write("shadow.yaml", R"(keyray: 1
render: {resolution: [32, 32], spp: 4, max_bounces: 0, seed: 1}
camera: {position: [0, 1, 0.001], look_at: [0, 0, 0], up: [0, 0, 1], fov: 60}
lights:
  - {name: sun, type: directional, direction: [0, -1, 0], intensity: 3}
objects:
  - {name: card, shape: {type: quad, size: 8}, position: [0, 2, 0], material: {color: [0, 0, 0], alpha_mode: mask, alpha: {texture: half.png}}}
  - {name: floor, shape: {type: plane, size: 20}, material: {color: [1, 1, 1]}}
)");
    ASSERT_EQ(runCli({"render", dir.file("shadow.yaml"), "-o", dir.file("shadow_####.exr"), "--quiet"}).code, 0);
    const OIIO::ImageBuf shadow(dir.file("shadow_0001.exr"));
    EXPECT_NEAR(meanRed(shadow, 20, 32), 3 / kPi, 1e-3f);  // lit through the cut-out: E / pi
    EXPECT_NEAR(meanRed(shadow, 0, 12), 0.0f, 1e-3f);      // in the card's shadow
}

TEST(Texturing, BlendLetsThroughItsAlphaAndIsDeterministic) {
    TempFolder dir("texturing-blend");
    dir.write("scene.yaml", R"(keyray: 1
render: {resolution: [16, 16], spp: 64, max_bounces: 0, seed: 1}
camera: {position: [0, 4, 0.001], look_at: [0, 0, 0], up: [0, 0, 1], fov: 20}
environment: {color: [1, 1, 1]}
objects:
  - {name: veil, shape: {type: quad, size: 4}, material: {color: [0, 0, 0], alpha_mode: blend, alpha: 0.25}}
)");
    ASSERT_EQ(runCli({"render", dir.file("scene.yaml"), "-o", dir.file("one_####.exr"), "--threads", "1", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", dir.file("scene.yaml"), "-o", dir.file("two_####.exr"), "--threads", "2", "--quiet"}).code, 0);
    const OIIO::ImageBuf one(dir.file("one_0001.exr")), two(dir.file("two_0001.exr"));
    EXPECT_NEAR(meanRed(one, 0, 16), 0.75f, 0.02f);  // 3/4 of the rays pass the black veil
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(one, two, 0, 0).maxerror, 0.0);
}

TEST(Texturing, ATexturedEmitterLightsLikeTheShapeOfItsTexture) {
    // A 2 x 2 emissive card whose texture is white on its -X half and black on its +X half must light
    // the floor as a 1 x 2 untextured card over that half does: light sampling by power and BSDF hits
    // of the texture agree (MIS), without bias
    TempFolder dir("texturing-emitter");
    // 64 texels wide: the bilinear ramp between the halves, decoded from sRGB after filtering, loses
    // about 1/64 x 0.27 of the white half's power (measured 4.4 % with 16 texels)
    OIIO::ImageBuf image(OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::UINT8));
    const float white[3] = {1, 1, 1}, black[3] = {0, 0, 0};
    OIIO::ImageBufAlgo::fill(image, white, OIIO::ROI(0, 32, 0, 64, 0, 1, 0, 3));
    OIIO::ImageBufAlgo::fill(image, black, OIIO::ROI(32, 64, 0, 64, 0, 1, 0, 3));
    ASSERT_TRUE(image.write(dir.file("half.png")));
    const std::string common = R"(keyray: 1
render: {resolution: [24, 24], spp: 64, max_bounces: 1, seed: 4}
camera: {position: [0, 1, 0.001], look_at: [0, 0, 0], up: [0, 0, 1], fov: 90}
objects:
  - {name: floor, shape: {type: plane, size: 20}, material: {color: [0.8, 0.8, 0.8]}}
)";
    dir.write("textured.yaml", common + "  - {name: card, shape: {type: quad, size: 2}, position: [0, 2, 0], material: {type: emissive, intensity: 5, "
                                        "color: {texture: half.png}}}\n");
    dir.write("shaped.yaml", common + "  - {name: card, shape: {type: quad, size: [1, 2]}, position: [-0.5, 2, 0], material: {type: emissive, "
                                      "intensity: 5, color: [1, 1, 1]}}\n");
    ASSERT_EQ(runCli({"render", dir.file("textured.yaml"), "-o", dir.file("t_####.exr"), "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", dir.file("shaped.yaml"), "-o", dir.file("s_####.exr"), "--quiet"}).code, 0);
    const OIIO::ImageBuf textured(dir.file("t_0001.exr")), shaped(dir.file("s_0001.exr"));
    const float a = meanRed(textured, 0, 24), b = meanRed(shaped, 0, 24);
    EXPECT_GT(b, 0.1f);
    EXPECT_NEAR(a / b, 1.0f, 0.02f);
    // The lit side is the white half's: +X on the image's left, so the right half is brighter
    EXPECT_GT(meanRed(textured, 12, 24), 1.2f * meanRed(textured, 0, 12));
}

TEST(Texturing, UvDerivativesSolveTheLeastSquaresSystem) {
    const UvDerivatives d = uvDerivatives({2, 0, 0}, {0, 0, 4}, {0.1f, 0, 0.2f}, {0, 0.3f, 0.4f});
    EXPECT_NEAR(d.dudx, 0.05f, 1e-6f);
    EXPECT_NEAR(d.dvdx, 0.05f, 1e-6f);
    EXPECT_NEAR(d.dudy, 0.0f, 1e-6f);  // the y component is off the surface
    EXPECT_NEAR(d.dvdy, 0.1f, 1e-6f);
    const UvDerivatives none = uvDerivatives({0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_EQ(none.dudx, 0.0f);
}

TEST(Texturing, CameraFootprintGrowsWithDistanceAndObliquity) {
    const float pixel = 0.01f;
    const CameraFootprint footprint({0, 0, 0}, pixel, 1);
    glm::vec3 dx, dy;
    footprint.at({0, 0, 5}, {0, 0, -1}, dx, dy);  // head-on at distance 5
    EXPECT_NEAR(glm::length(dx), 5 * pixel, 1e-5f);
    EXPECT_NEAR(glm::length(dy), 5 * pixel, 1e-5f);
    EXPECT_NEAR(glm::dot(dx, dy), 0, 1e-8f);
    footprint.at({0, 0, 10}, {0, 0, -1}, dx, dy);
    EXPECT_NEAR(glm::length(dx), 10 * pixel, 1e-5f);
    // A plane at 60 degrees stretches one direction by 1 / cos 60 = 2
    const glm::vec3 n = glm::normalize(glm::vec3(std::sqrt(3.0f), 0, -1));
    footprint.at({0, 0, 5}, n, dx, dy);
    // (to first order in the pixel's spread: the differential ray meets the tilted plane a little early)
    EXPECT_NEAR(std::max(glm::length(dx), glm::length(dy)), 2 * 5 * pixel, 0.02f * 2 * 5 * pixel);
    EXPECT_NEAR(std::min(glm::length(dx), glm::length(dy)), 5 * pixel, 0.02f * 5 * pixel);
    // More samples per pixel: a narrower footprint, at most 8 times narrower
    const CameraFootprint many({0, 0, 0}, pixel, 16);
    many.at({0, 0, 5}, {0, 0, -1}, dx, dy);
    EXPECT_NEAR(glm::length(dx), 5 * pixel / 4, 1e-5f);
    const CameraFootprint lots({0, 0, 0}, pixel, 1024);
    lots.at({0, 0, 5}, {0, 0, -1}, dx, dy);
    EXPECT_NEAR(glm::length(dx), 5 * pixel / 8, 1e-5f);
}

TEST(Texturing, LookupsDecodeSrgbAndApplyTheTransform) {
    TempFolder dir("texturing-lookup");
    writeRamp(dir.file("ramp.png"), 8, 8);
    io::TextureSystem system(8);
    const auto handle = system.file(dir.file("ramp.png"), "ramp.png");
    scene::TextureRef ref;
    ref.colorSpace = scene::TextureColorSpace::Srgb;
    const glm::vec4 v = lookupTexture(system, handle, ref, {4.5f / 8, 2.5f / 8}, {});
    EXPECT_NEAR(v.r, srgbToLinear(128.0f / 255), 1e-4f);  // 0.5 stored as 128: 0.2158 linear
    EXPECT_NEAR(v.b, srgbToLinear(128.0f / 255), 1e-4f);
    ref.colorSpace = scene::TextureColorSpace::Linear;
    EXPECT_NEAR(lookupTexture(system, handle, ref, {4.5f / 8, 2.5f / 8}, {}).r, 128.0f / 255, 1e-4f);
    // uv' = offset + scale * uv: (0.25, 0.1) * 2 + (0.0625, 0.1) = texel (4, 2)'s centre
    ref.transform.scale = {2, 2};
    ref.transform.offset = {0.0625, 0.1125};
    const glm::vec4 t = lookupTexture(system, handle, ref, {0.25f, 0.1f}, {});
    EXPECT_NEAR(t.r, 4.0f / 8, 1.0f / 255);
    EXPECT_NEAR(t.g, 2.0f / 8, 1.0f / 255);
}

TEST(Texturing, MetallicAndRoughnessOfOneImageAreOneLookup) {
    // The helmet's glTF material: base colour, metallic (blue) and roughness (green) of one image,
    // emission, and a normal map: four lookups at a shading point, not five
    const scene::SceneDesc scene = scene::loadScene(std::string(KEYRAY_SOURCE_DIR) + "/scenes/helmet.yaml");
    const SceneTextures textures(scene, true, 16);
    int helmet = -1;
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (scene.objects[i].material.textures.params.size() == 4) helmet = int(i);
    ASSERT_GE(helmet, 0);
    EXPECT_EQ(textures.lookupsPerShading(helmet), 4u);
    EXPECT_EQ(SceneTextures(scene, false, 16).lookupsPerShading(helmet), 0u);
}

TEST(Texturing, ATexturedPlaneRendersItsImageAndIsTheSameOnOneThreadAndTwo) {
    TempFolder dir("texturing-render");
    // Left half red, right half blue, in sRGB: the plane seen from above shows them on its two sides
    OIIO::ImageBuf image(OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::UINT8));
    const float red[3] = {1, 0, 0}, blue[3] = {0, 0, 1};
    OIIO::ImageBufAlgo::fill(image, red, OIIO::ROI(0, 32, 0, 64, 0, 1, 0, 3));
    OIIO::ImageBufAlgo::fill(image, blue, OIIO::ROI(32, 64, 0, 64, 0, 1, 0, 3));
    ASSERT_TRUE(image.write(dir.file("halves.png")));
    dir.write("scene.yaml", R"(keyray: 1
render: {resolution: [32, 32], spp: 4, max_bounces: 1, seed: 1, texture_cache_mb: 1}
camera: {position: [0, 4, 0.001], look_at: [0, 0, 0], up: [0, 0, 1], fov: 40}
environment: {color: [1, 1, 1]}
objects:
  - {name: floor, shape: {type: plane, size: 2}, material: {type: diffuse, color: {texture: halves.png}}}
)");
    ASSERT_EQ(runCli({"render", dir.file("scene.yaml"), "-o", dir.file("one_####.png"), "--threads", "1", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", dir.file("scene.yaml"), "-o", dir.file("two_####.png"), "--threads", "2", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", dir.file("scene.yaml"), "-o", dir.file("off_####.png"), "--no-textures", "--quiet"}).code, 0);
    OIIO::ImageBuf one(dir.file("one_0001.png")), two(dir.file("two_0001.png")), off(dir.file("off_0001.png"));
    const auto compared = OIIO::ImageBufAlgo::compare(one, two, 0, 0);
    EXPECT_EQ(compared.nfail, 0u);
    EXPECT_EQ(compared.maxerror, 0.0);
    // u runs along +X; the camera looks down with +Z up the image, so +X is on the image's left
    float left[3], right[3], untextured[3];
    one.getpixel(8, 16, left, 3);
    one.getpixel(24, 16, right, 3);
    off.getpixel(8, 16, untextured, 3);
    EXPECT_GT(left[2], 0.5f);   // blue (u > 0.5) on the left
    EXPECT_LT(left[0], 0.1f);
    EXPECT_GT(right[0], 0.5f);  // red (u < 0.5) on the right
    EXPECT_LT(right[2], 0.1f);
    EXPECT_NEAR(untextured[0], untextured[2], 1e-6f);  // --no-textures: the white factor, grey
    EXPECT_GT(untextured[0], 0.5f);
}

}  // namespace
}  // namespace keyray::render
