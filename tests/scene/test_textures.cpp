// Textures in the scene layer: the YAML texture mapping of a material parameter, its errors, the UV
// transform, OBJ texture coordinates and map_Kd, and glTF's TEXCOORD_n, samplers, embedded images and
// KHR_texture_transform.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

struct Folder {
    fs::path path = fs::temp_directory_path() / ("keyray-textures-" + std::to_string(::getpid()));
    Folder() {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() { fs::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name) << text;
        return (path / name).string();
    }
};

TEST(Textures, UvTransformIsTranslationRotationScaleOfTheSpec) {
    UvTransform t;
    t.scale = {2, 3};
    t.offset = {0.5, 0.25};
    EXPECT_EQ(t.apply({0.25, 0.5}), glm::dvec2(1.0, 1.75));
    // KHR_texture_transform's rotation: a quarter turn takes u = 1 to v = -1 (the spec's matrix rows
    // [cos, sin], [-sin, cos])
    UvTransform r;
    r.rotation = 3.14159265358979323846 / 2;
    const glm::dvec2 turned = r.apply({1, 0});
    EXPECT_NEAR(turned.x, 0, 1e-12);
    EXPECT_NEAR(turned.y, -1, 1e-12);
    EXPECT_NEAR(r.apply({0, 1}).x, 1, 1e-12);
}

TEST(Textures, AColourTakesATextureMappingWithItsOptions) {
    Folder dir;
    dir.write("wood.png", "");  // existence is all the loader checks
    const SceneDesc scene = parseScene(R"(keyray: 1
materials:
  wood: {type: diffuse, color: {texture: wood.png, factor: [0.5, 0.5, 0.5], uv_scale: [2, 4], uv_offset: [0.1, 0.2], wrap: [clamp, mirror], uv_set: 1}}
  rough: {type: metal, roughness: {texture: wood.png, channel: g}}
objects:
  - {name: a, shape: {type: plane}, material: wood}
)", "scene.yaml", dir.path.string());
    const MaterialDesc& wood = scene.materials[0];
    ASSERT_EQ(wood.textures.params.size(), 1u);
    const TexturedParam& p = wood.textures.params[0];
    EXPECT_EQ(p.param, "color");
    EXPECT_EQ(p.texture.path, (dir.path / "wood.png").string());
    EXPECT_EQ(p.texture.colorSpace, TextureColorSpace::Srgb);
    EXPECT_EQ(p.texture.wrapS, TextureWrap::Clamp);
    EXPECT_EQ(p.texture.wrapT, TextureWrap::Mirror);
    EXPECT_EQ(p.texture.texCoord, 1);
    EXPECT_EQ(p.texture.transform.scale, glm::dvec2(2, 4));
    EXPECT_EQ(p.texture.transform.offset, glm::dvec2(0.1, 0.2));
    EXPECT_EQ(wood.as<materials::Diffuse>()->color.value(0), glm::dvec3(0.5));  // the factor
    EXPECT_EQ(scene.objects[0].material.textures.params.size(), 1u);           // objects hold copies
    // A number is data (linear), its factor 1 when none is given, from the channel asked for
    const MaterialDesc& rough = scene.materials[1];
    ASSERT_EQ(rough.textures.params.size(), 1u);
    EXPECT_EQ(rough.textures.params[0].param, "roughness");
    EXPECT_EQ(rough.textures.params[0].texture.colorSpace, TextureColorSpace::Linear);
    EXPECT_EQ(rough.textures.params[0].texture.channel, 1);
    EXPECT_EQ(rough.as<materials::Metal>()->roughness.value(0), 1.0);
}

TEST(Textures, ErrorsAreLocated) {
    Folder dir;
    dir.write("t.png", "");
    auto message = [&](const std::string& yaml) -> std::pair<std::string, ErrorKind> {
        try {
            parseScene("keyray: 1\nmaterials:\n" + yaml, "scene.yaml", dir.path.string());
        } catch (const Error& e) {
            return {e.what(), e.kind()};
        }
        return {"no error", ErrorKind::Internal};
    };
    EXPECT_EQ(message("  m: {color: {texture: missing.png}}\n"),
              std::make_pair(std::string("scene.yaml:3:24: materials.m.color.texture: missing.png: no such file"), ErrorKind::MissingInput));
    EXPECT_EQ(message("  m: {type: glass, ior: {texture: t.png}}\n"),
              std::make_pair(std::string("scene.yaml:3:25: materials.m.ior: a glass material's 'ior' takes no texture"), ErrorKind::Data));
    EXPECT_EQ(message("  m: {color: {texture: t.png, wrap: loop}}\n"),
              std::make_pair(std::string("scene.yaml:3:37: materials.m.color.wrap: unknown wrap mode 'loop'; expected one of repeat, clamp, "
                                         "mirror, black"),
                             ErrorKind::Data));
    EXPECT_EQ(message("  m: {color: {texture: t.png, uv_set: 2}}\n"),
              std::make_pair(std::string("scene.yaml:3:39: materials.m.color.uv_set: expected UV set 0 or 1, got 2"), ErrorKind::Data));
    EXPECT_EQ(message("  m: {color: {texture: t.png, channel: g}}\n"),
              std::make_pair(std::string("scene.yaml:3:40: materials.m.color.channel: a colour takes the texture's r, g and b: 'channel' is "
                                         "for numbers"),
                             ErrorKind::Data));
    EXPECT_EQ(message("  m: {color: {texture: t.png, factor: [1, 2]}}\n"),
              std::make_pair(std::string("scene.yaml:3:39: materials.m.color.factor: expected a list of 3 numbers, got 2"), ErrorKind::Data));
}

TEST(Textures, ObjTextureCoordinatesAreFlippedToGltfsConventionAndSplitAtSeams) {
    Folder dir;
    dir.write("t.mtl", "newmtl painted\nKd 1 1 1\nmap_Kd paint.png\n");
    dir.write("paint.png", "");
    // Two triangles sharing an edge, smooth, with a UV seam along it at vertex 2 only
    const std::string obj = dir.write("t.obj", "mtllib t.mtl\nusemtl painted\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\ns 1\nf 1/1 2/2 3/3\nf 1/1 3/5 4/4\n");
    const auto mesh = loadObj(obj);
    ASSERT_EQ(mesh->attributes.uv[0].size(), mesh->positions.size());
    EXPECT_EQ(mesh->positions.size(), 5u);  // vertex 3 is split by its two texture coordinates
    for (std::size_t c = 0; c < mesh->indices.size(); ++c) {
        const glm::vec3 p = mesh->positions[mesh->indices[c]];
        const glm::vec2 uv = mesh->attributes.uv[0][mesh->indices[c]];
        if (p == glm::vec3(1, 0, 0)) {
            EXPECT_EQ(uv, glm::vec2(1, 1));  // vt 1 0, v flipped
        }
        if (p == glm::vec3(0, 1, 0)) {
            EXPECT_EQ(uv, glm::vec2(0, 0));  // vt 0 1
        }
    }
    // The split vertex keeps one smooth normal on both sides of the seam
    EXPECT_EQ(mesh->normals[mesh->indices[2]], mesh->normals[mesh->indices[4]]);
    ASSERT_TRUE(mesh->material);
    const MaterialTextures& textures = mesh->material->textures;
    ASSERT_EQ(textures.params.size(), 1u);
    EXPECT_EQ(textures.params[0].param, "base_color");  // of the pbr material .mtl materials become
    EXPECT_EQ(textures.params[0].texture.path, (dir.path / "paint.png").string());
    // An object using the file without a material of its own gets the texture
    const SceneDesc scene = parseScene("keyray: 1\nobjects:\n  - {name: m, shape: {type: mesh, file: t.obj}}\n", "scene.yaml", dir.path.string());
    EXPECT_EQ(scene.objects[0].material.textures.params.size(), 1u);
}

TEST(Textures, ObjMissingMapKdAndBadTextureIndexAreErrors) {
    Folder dir;
    dir.write("t.mtl", "newmtl painted\nmap_Kd gone.png\n");
    const std::string obj = dir.write("t.obj", "mtllib t.mtl\nusemtl painted\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
    try {
        loadObj(obj);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
        EXPECT_EQ(std::string(e.what()), obj + ": material 'painted' map_Kd 'gone.png': no such file");
    }
    const std::string bad = dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
    try {
        loadObj(bad);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Data);
        EXPECT_EQ(std::string(e.what()), bad + ": triangle 1: texture coordinate index 2 is out of range (the file has 1 texture coordinates)");
    }
}

TEST(Textures, GltfTexCoordsSamplersAndEmbeddedImagesOfTheUvTestModel) {
    const std::string model = std::string(KEYRAY_SOURCE_DIR) + "/tests/render/golden/uv_orientation/TextureCoordinateTest.glb";
    const SceneDesc scene = parseScene("keyray: 1\nobjects:\n  - {name: t, gltf: '" + model + "'}\n", "scene.yaml", "/");
    int textured = 0;
    for (const ObjectDesc& o : scene.objects) {
        const auto mesh = o.shape.mesh();
        if (!mesh || o.material.textures.params.empty()) continue;  // the back plane has no texture, nor UVs
        ASSERT_EQ(mesh->attributes.uv[0].size(), mesh->positions.size()) << o.name;
        for (const glm::vec2& uv : mesh->attributes.uv[0]) {
            EXPECT_GE(uv.x, -1e-6f);
            EXPECT_LE(uv.x, 1 + 1e-6f);
            EXPECT_GE(uv.y, -1e-6f);
            EXPECT_LE(uv.y, 1 + 1e-6f);
        }
        for (const TexturedParam& p : o.material.textures.params) {
            ++textured;
            EXPECT_EQ(p.param, "base_color");  // of the pbr material glTF materials become
            ASSERT_TRUE(p.texture.bytes) << o.name;  // the GLB's own image, kept as its encoded bytes
            EXPECT_EQ(p.texture.path, model + "#image0.png");
            EXPECT_EQ(p.texture.colorSpace, TextureColorSpace::Srgb);
        }
    }
    EXPECT_GT(textured, 0);
}

TEST(Textures, AlphaModesFromYamlGltfAndMtl) {
    Folder dir;
    dir.write("leaf.png", "");
    const SceneDesc scene = parseScene(R"(keyray: 1
materials:
  leaf: {color: {texture: leaf.png}, alpha_mode: mask, alpha_cutoff: 0.3, alpha: {texture: leaf.png}}
  veil: {alpha_mode: blend, alpha: 0.4}
)", "scene.yaml", dir.path.string());
    const Alpha& leaf = scene.materials[0].textures.alpha;
    EXPECT_EQ(leaf.mode, AlphaMode::Mask);
    EXPECT_EQ(leaf.cutoff, 0.3);
    ASSERT_TRUE(leaf.texture);
    EXPECT_EQ(leaf.texture->channel, 3);  // the texture's alpha unless told
    EXPECT_EQ(leaf.texture->colorSpace, TextureColorSpace::Linear);
    EXPECT_EQ(scene.materials[1].textures.alpha.mode, AlphaMode::Blend);
    EXPECT_EQ(scene.materials[1].textures.alpha.factor, 0.4);
    try {
        parseScene("keyray: 1\nmaterials:\n  m: {alpha: 1.5}\n", "scene.yaml", dir.path.string());
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "scene.yaml:3:14: materials.m.alpha: expected a number in [0, 1], got 1.5");
    }
    // .mtl: map_d is a cut-out, d alone a blend
    dir.write("t.mtl", "newmtl cut\nd 0.9\nmap_d leaf.png\nnewmtl glassy\nd 0.25\n");
    const std::string cut = dir.write("cut.obj", "mtllib t.mtl\nusemtl cut\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    const std::string glassy = dir.write("glassy.obj", "mtllib t.mtl\nusemtl glassy\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    const Alpha cutAlpha = loadObj(cut)->material->textures.alpha;
    EXPECT_EQ(cutAlpha.mode, AlphaMode::Mask);
    EXPECT_NEAR(cutAlpha.factor, 0.9, 1e-6);
    ASSERT_TRUE(cutAlpha.texture);
    EXPECT_EQ(cutAlpha.texture->channel, 0);
    const Alpha glassyAlpha = loadObj(glassy)->material->textures.alpha;
    EXPECT_EQ(glassyAlpha.mode, AlphaMode::Blend);
    EXPECT_NEAR(glassyAlpha.factor, 0.25, 1e-6);
}

/// A 1 x 1 opaque PNG, base64 (the smallest valid image).
const char* kPixelPng = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==";

TEST(Textures, GltfDataUriImagesTransformsSamplersAndSecondUvSets) {
    Folder dir;
    // A triangle with TEXCOORD_0 and TEXCOORD_1; its base colour texture reads set 1 through a
    // KHR_texture_transform, its normal texture set 0, a mirrored-repeat/clamp sampler, the image a data: URI
    const float data[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, /* uv0 */ 0, 0, 1, 0, 0, 1};
    const float uv1[6] = {0.5f, 0.5f, 1, 0.5f, 0.5f, 1};
    std::ofstream bin(dir.path / "t.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(data), sizeof data);
    bin.write(reinterpret_cast<const char*>(uv1), sizeof uv1);
    bin.close();
    dir.write("t.gltf", std::string(R"({
  "asset": {"version": "2.0"}, "extensionsUsed": ["KHR_texture_transform"],
  "buffers": [{"uri": "t.bin", "byteLength": 84}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 60, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}],
  "images": [{"uri": "data:image/png;base64,)") + kPixelPng + R"("}],
  "samplers": [{"wrapS": 33648, "wrapT": 33071}],
  "textures": [{"source": 0, "sampler": 0}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1,
                   "extensions": {"KHR_texture_transform": {"offset": [0.25, 0.5], "rotation": 1.5, "scale": [2, 3]}}}},
                 "normalTexture": {"index": 0, "scale": 0.5}, "alphaMode": "MASK", "alphaCutoff": 0.25}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 2}, "material": 0}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0
})");
    const std::vector<std::string> before = {"t.bin", "t.gltf"};
    const SceneDesc scene = parseScene("keyray: 1\nobjects:\n  - {name: t, gltf: t.gltf}\n", "scene.yaml", dir.path.string());
    const ObjectDesc* part = nullptr;
    for (const ObjectDesc& o : scene.objects)
        if (o.shape.mesh()) part = &o;
    ASSERT_TRUE(part);
    const auto mesh = part->shape.mesh();
    ASSERT_EQ(mesh->attributes.uv[1].size(), 3u);
    EXPECT_EQ(mesh->attributes.uv[1][1], glm::vec2(1, 0.5f));
    const MaterialTextures& t = part->material.textures;
    ASSERT_EQ(t.params.size(), 1u);
    const TextureRef& base = t.params[0].texture;
    EXPECT_EQ(t.params[0].param, "base_color");
    ASSERT_TRUE(base.bytes);  // the data: URI's PNG, decoded from base64 into memory
    EXPECT_GT(base.bytes->size(), 60u);
    EXPECT_EQ(base.texCoord, 1);
    EXPECT_EQ(base.wrapS, TextureWrap::Mirror);
    EXPECT_EQ(base.wrapT, TextureWrap::Clamp);
    EXPECT_EQ(base.transform.offset, glm::dvec2(0.25, 0.5));
    EXPECT_EQ(base.transform.scale, glm::dvec2(2, 3));
    EXPECT_EQ(base.transform.rotation, 1.5);
    ASSERT_TRUE(t.normalMap);
    EXPECT_EQ(t.normalMap->scale, 0.5);
    EXPECT_EQ(t.normalMap->texture.colorSpace, TextureColorSpace::Linear);
    EXPECT_EQ(t.normalMap->texture.texCoord, 0);
    EXPECT_EQ(t.alpha.mode, AlphaMode::Mask);
    EXPECT_EQ(t.alpha.cutoff, 0.25);
    ASSERT_TRUE(t.alpha.texture);
    EXPECT_EQ(t.alpha.texture->channel, 3);
    // Nothing was written beside the model
    std::vector<std::string> after;
    for (const auto& entry : fs::directory_iterator(dir.path)) after.push_back(entry.path().filename().string());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(after, before);
}

TEST(Textures, ModelTexturePathsResolveAgainstTheModelsFolderWithEscapesDecoded) {
    Folder dir;
    fs::create_directories(dir.path / "models/tex");
    fs::create_directories(dir.path / "shared");
    dir.write("models/tex/red paint.png", "not read here");
    dir.write("shared/a.png", "not read here");
    const std::string model = (dir.path / "models/car.gltf").string();
    EXPECT_EQ(fs::path(resolveModelTexture(model, "tex/red%20paint.png", "image 0")), fs::canonical(dir.path / "models/tex/red paint.png"));
    // A texture outside the model's folder tree is refused, as every file a model refers to
    try {
        resolveModelTexture(model, "../shared/a.png", "image 1");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Data);
        EXPECT_NE(std::string(e.what()).find("image 1 '../shared/a.png' is outside the model's folder"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace keyray::scene
