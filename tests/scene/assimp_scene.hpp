#pragma once
// A small animated scene written by Assimp's own exporters (FBX, Collada, glTF), for the tests of the
// Assimp import and the turntable: nodes root -> base (at y = 5) -> mover (a triangle), and a clip
// "Wave" of 2 s that moves, turns (about Y) and scales the mover.

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace keyray::test {

/// The mover's keys: time (s), translation, rotation about Y (degrees), uniform scale
struct MoverKey {
    double time;
    glm::dvec3 translation;
    double degreesY;
    double scale;
};
inline constexpr MoverKey kMoverKeys[3] = {{0, {0, 0, 0}, 0, 1}, {1, {2, 0, 0}, 45, 2}, {2, {2, 4, 0}, 90, 3}};

/// The mover's expected transform at \p t (linear translation and scale, slerp, held after the end)
inline glm::dmat4 moverAt(double t) {
    t = std::clamp(t, 0.0, 2.0);
    const int k = t < 1 ? 0 : 1;
    const double u = t - k;
    const MoverKey &a = kMoverKeys[k], &b = kMoverKeys[k + 1];
    const glm::dvec3 p = glm::mix(a.translation, b.translation, u);
    const glm::dquat qa = glm::angleAxis(glm::radians(a.degreesY), glm::dvec3(0, 1, 0));
    const glm::dquat qb = glm::angleAxis(glm::radians(b.degreesY), glm::dvec3(0, 1, 0));
    const double s = a.scale + (b.scale - a.scale) * u;
    return glm::translate(glm::dmat4(1), p) * glm::mat4_cast(glm::slerp(qa, qb, u)) * glm::scale(glm::dmat4(1), glm::dvec3(s));
}

/// Gives \p scene its one material and its one clip (of one channel, in ticks of a second: Assimp 5.2's
/// FBX exporter writes key times as seconds whatever the rate)
inline void attach(aiScene& scene, aiMaterial* material, const char* clipName, double seconds, aiNodeAnim* channel) {
    scene.mNumMaterials = 1;
    scene.mMaterials = new aiMaterial*[1]{material};
    auto* clip = new aiAnimation;
    clip->mName = clipName;
    clip->mTicksPerSecond = 1;
    clip->mDuration = seconds;
    clip->mNumChannels = 1;
    clip->mChannels = new aiNodeAnim*[1]{channel};
    scene.mNumAnimations = 1;
    scene.mAnimations = new aiAnimation*[1]{clip};
}

/// The scene, built in code (Assimp frees it)
inline std::unique_ptr<aiScene> animatedScene(const std::string& diffuseTexture = "") {
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = new aiNode("root");
    auto* base = new aiNode("base");
    aiMatrix4x4::Translation(aiVector3D(0, 5, 0), base->mTransformation);
    auto* mover = new aiNode("mover");
    mover->mNumMeshes = 1;
    mover->mMeshes = new unsigned[1]{0};
    base->addChildren(1, &mover);
    scene->mRootNode->addChildren(1, &base);

    auto* mesh = new aiMesh;
    mesh->mName = "triangle";
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = 3;
    mesh->mVertices = new aiVector3D[3]{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh->mNormals = new aiVector3D[3]{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    mesh->mNumFaces = 1;
    mesh->mFaces = new aiFace[1];
    mesh->mFaces[0].mNumIndices = 3;
    mesh->mFaces[0].mIndices = new unsigned[3]{0, 1, 2};
    mesh->mMaterialIndex = 0;
    scene->mNumMeshes = 1;
    scene->mMeshes = new aiMesh*[1]{mesh};

    auto* material = new aiMaterial;
    const aiString name("painted");
    material->AddProperty(&name, AI_MATKEY_NAME);
    const aiColor3D diffuse(0.2f, 0.4f, 0.6f), specular(0.5f, 0.5f, 0.5f), emissive(0, 0, 0);
    const float shininess = 10;
    material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    material->AddProperty(&specular, 1, AI_MATKEY_COLOR_SPECULAR);
    material->AddProperty(&emissive, 1, AI_MATKEY_COLOR_EMISSIVE);
    material->AddProperty(&shininess, 1, AI_MATKEY_SHININESS);
    if (!diffuseTexture.empty()) {
        const aiString file(diffuseTexture);
        material->AddProperty(&file, AI_MATKEY_TEXTURE_DIFFUSE(0));
    }
    auto* channel = new aiNodeAnim;
    channel->mNodeName = "mover";
    channel->mNumPositionKeys = channel->mNumRotationKeys = channel->mNumScalingKeys = 3;
    channel->mPositionKeys = new aiVectorKey[3];
    channel->mRotationKeys = new aiQuatKey[3];
    channel->mScalingKeys = new aiVectorKey[3];
    for (int k = 0; k < 3; ++k) {
        const MoverKey& key = kMoverKeys[k];
        const glm::dquat q = glm::angleAxis(glm::radians(key.degreesY), glm::dvec3(0, 1, 0));
        channel->mPositionKeys[k] = aiVectorKey(key.time, aiVector3D(float(key.translation.x), float(key.translation.y), float(key.translation.z)));
        channel->mRotationKeys[k] = aiQuatKey(key.time, aiQuaternion(float(q.w), float(q.x), float(q.y), float(q.z)));
        channel->mScalingKeys[k] = aiVectorKey(key.time, aiVector3D(float(key.scale)));
    }
    attach(*scene, material, "Wave", 2, channel);
    return scene;
}

/// Writes the scene as \p format (an Assimp exporter id: "fbx", "fbxa", "collada", "glb2") to \p path
inline void writeAnimatedScene(const std::string& path, const std::string& format, const std::string& diffuseTexture = "") {
    const std::unique_ptr<aiScene> scene = animatedScene(diffuseTexture);
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), format, path) != AI_SUCCESS) throw std::runtime_error(path + ": " + exporter.GetErrorString());
    if (format != "fbxa") return;
    // Assimp 5.2's FBX exporter connects scale curves to "Lcl Scale", a property FBX does not have
    // (readers, Assimp's own included, look for "Lcl Scaling" and see no scale animation)
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    for (std::size_t at = text.find("\"Lcl Scale\""); at != std::string::npos; at = text.find("\"Lcl Scale\"", at))
        text.replace(at, 11, "\"Lcl Scaling\"");
    std::ofstream(path, std::ios::binary) << text;
}

/// A skinned scene: bones hip (at the origin) -> knee (at y = 1), a quad mesh "body" of 4 vertices
/// weighted to them (v0, v1 hip; v2 knee; v3 a quarter hip, three quarters knee), and a clip "Bend" of
/// 1 s turning the knee 0 -> 90 degrees about Z.
inline constexpr glm::dvec3 kSkinVertices[4] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 2, 0}};
inline constexpr double kKneeWeight[4] = {0, 0, 1, 0.75};

/// Vertex \p v of the skinned mesh at time \p t, computed directly: sum_i w_i worldFromBone_i(t) offset_i v
inline glm::dvec3 skinnedVertexAt(int v, double t) {
    const double angle = glm::radians(90.0 * std::clamp(t, 0.0, 1.0));
    const glm::dmat4 knee = glm::translate(glm::dmat4(1), glm::dvec3(0, 1, 0)) * glm::rotate(glm::dmat4(1), angle, glm::dvec3(0, 0, 1));
    const glm::dmat4 kneeOffset = glm::translate(glm::dmat4(1), glm::dvec3(0, -1, 0));
    const glm::dvec4 p(kSkinVertices[v], 1);
    const double w = kKneeWeight[v];
    return glm::dvec3((1 - w) * p + w * (knee * kneeOffset * p));
}

inline std::unique_ptr<aiScene> skinnedScene() {
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = new aiNode("root");
    auto* hip = new aiNode("hip");
    auto* knee = new aiNode("knee");
    aiMatrix4x4::Translation(aiVector3D(0, 1, 0), knee->mTransformation);
    hip->addChildren(1, &knee);
    auto* body = new aiNode("body");
    body->mNumMeshes = 1;
    body->mMeshes = new unsigned[1]{0};
    aiNode* children[2] = {hip, body};
    scene->mRootNode->addChildren(2, children);

    auto* mesh = new aiMesh;
    mesh->mName = "body";
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = 4;
    mesh->mVertices = new aiVector3D[4];
    mesh->mNormals = new aiVector3D[4];
    for (int v = 0; v < 4; ++v) {
        mesh->mVertices[v] = aiVector3D(float(kSkinVertices[v].x), float(kSkinVertices[v].y), float(kSkinVertices[v].z));
        mesh->mNormals[v] = aiVector3D(0, 0, 1);
    }
    mesh->mNumFaces = 2;
    mesh->mFaces = new aiFace[2];
    const unsigned faces[2][3] = {{0, 1, 3}, {0, 3, 2}};
    for (int f = 0; f < 2; ++f) {
        mesh->mFaces[f].mNumIndices = 3;
        mesh->mFaces[f].mIndices = new unsigned[3]{faces[f][0], faces[f][1], faces[f][2]};
    }
    auto bone = [&](const char* name, const aiMatrix4x4& offset, bool kneeBone) {
        auto* b = new aiBone;
        b->mName = name;
        b->mOffsetMatrix = offset;
        std::vector<aiVertexWeight> weights;
        for (unsigned v = 0; v < 4; ++v) {
            const double w = kneeBone ? kKneeWeight[v] : 1 - kKneeWeight[v];
            if (w > 0) weights.emplace_back(v, float(w));
        }
        b->mNumWeights = unsigned(weights.size());
        b->mWeights = new aiVertexWeight[weights.size()];
        std::copy(weights.begin(), weights.end(), b->mWeights);
        return b;
    };
    aiMatrix4x4 kneeOffset;
    aiMatrix4x4::Translation(aiVector3D(0, -1, 0), kneeOffset);
    mesh->mNumBones = 2;
    mesh->mBones = new aiBone*[2]{bone("hip", aiMatrix4x4(), false), bone("knee", kneeOffset, true)};
    scene->mNumMeshes = 1;
    scene->mMeshes = new aiMesh*[1]{mesh};
    auto* material = new aiMaterial;
    const aiString name("skin");
    material->AddProperty(&name, AI_MATKEY_NAME);
    auto* channel = new aiNodeAnim;
    channel->mNodeName = "knee";
    channel->mNumPositionKeys = channel->mNumRotationKeys = channel->mNumScalingKeys = 2;
    channel->mPositionKeys = new aiVectorKey[2]{aiVectorKey(0, aiVector3D(0, 1, 0)), aiVectorKey(1, aiVector3D(0, 1, 0))};
    const glm::dquat bent = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1));
    channel->mRotationKeys = new aiQuatKey[2]{aiQuatKey(0, aiQuaternion(1, 0, 0, 0)), aiQuatKey(1, aiQuaternion(float(bent.w), float(bent.x), float(bent.y), float(bent.z)))};
    channel->mScalingKeys = new aiVectorKey[2]{aiVectorKey(0, aiVector3D(1)), aiVectorKey(1, aiVector3D(1))};
    attach(*scene, material, "Bend", 1, channel);
    return scene;
}

inline void writeSkinnedScene(const std::string& path, const std::string& format) {
    const std::unique_ptr<aiScene> scene = skinnedScene();
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), format, path) != AI_SUCCESS) throw std::runtime_error(path + ": " + exporter.GetErrorString());
}

}  // namespace keyray::test
