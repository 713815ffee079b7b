#include <keyray/scene/deform.hpp>

#include <keyray/core/error.hpp>
#include <keyray/scene/clips.hpp>
#include <keyray/shapes/geometry.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>

#include <cmath>

namespace keyray::scene {
namespace {

glm::vec3 unitOr(const glm::vec3& v, const glm::vec3& otherwise) {
    const float length = glm::length(v);
    return length > 0 && std::isfinite(length) ? v / length : otherwise;
}

/// Adds w x delta to each element of \p values (a target's list is empty or one per vertex).
void accumulate(std::vector<glm::vec3>& values, const std::vector<glm::vec3>& deltas, float w) {
    if (deltas.empty() || w == 0) return;
    for (std::size_t i = 0; i < values.size(); ++i) values[i] += w * deltas[i];
}

}  // namespace

std::vector<double> morphWeights(const Deformer& deformer, double t) {
    if (!deformer.morph) return {};
    if (deformer.mix) {
        // Clips that mix: each layer's weights (or the defaults) at its clip time, weighted
        const std::vector<double> w = deformer.mix->weights(t);
        std::vector<double> out(deformer.morph->defaultWeights.size(), 0.0);
        for (std::size_t i = 0; i < w.size() && i < deformer.layerWeights.size(); ++i) {
            if (w[i] == 0) continue;
            const double u = deformer.mix->clipTime(i, t);
            for (std::size_t k = 0; k < out.size(); ++k)
                out[k] += w[i] * (deformer.layerWeights[i].empty() ? deformer.morph->defaultWeights[k] : deformer.layerWeights[i][k].value(u));
        }
        return out;
    }
    if (deformer.weights.empty()) return deformer.morph->defaultWeights;
    std::vector<double> out;
    out.reserve(deformer.weights.size());
    for (const anim::ScalarChannel& w : deformer.weights) out.push_back(w.value(t));
    return out;
}

DeformedMesh deformMesh(const Deformer& deformer, const std::vector<glm::dmat4>& world, double t) {
    const shapes::MeshData& base = *deformer.base;
    DeformedMesh out;
    out.positions = base.positions;
    out.normals = base.normals;
    std::vector<glm::vec3> tangents;
    for (const glm::vec4& tangent : base.attributes.tangents) tangents.emplace_back(tangent);

    // Morph targets: the weighted sum of the displacements
    if (deformer.morph) {
        const std::vector<double> weights = morphWeights(deformer, t);
        for (std::size_t k = 0; k < deformer.morph->targets.size() && k < weights.size(); ++k) {
            const MorphTarget& target = deformer.morph->targets[k];
            const auto w = float(weights[k]);
            accumulate(out.positions, target.positions, w);
            accumulate(out.normals, target.normals, w);
            accumulate(tangents, target.tangents, w);
        }
    }

    // Skin: each vertex by the weighted sum of its joints' skinning matrices
    if (deformer.skin && deformer.skinWeights) {
        const Skin& skin = *deformer.skin;
        const SkinWeights& influence = *deformer.skinWeights;
        const glm::dmat4 spaceFromWorld = deformer.space >= 0 ? glm::inverse(world[std::size_t(deformer.space)]) : glm::dmat4(1.0);
        std::vector<glm::dmat4> joint(skin.joints.size());
        for (std::size_t j = 0; j < joint.size(); ++j) joint[j] = spaceFromWorld * world[std::size_t(skin.joints[j])] * skin.inverseBind[j];
        const auto n = std::size_t(influence.influences);
        for (std::size_t v = 0; v < out.positions.size(); ++v) {
            glm::dmat4 m(0.0);
            for (std::size_t k = 0; k < n; ++k) {
                const float w = influence.weights[v * n + k];
                if (w != 0) m += double(w) * joint[influence.joints[v * n + k]];
            }
            out.positions[v] = glm::vec3(m * glm::dvec4(glm::dvec3(out.positions[v]), 1.0));
            const glm::dmat3 linear(m);
            if (!out.normals.empty()) {
                const double det = glm::determinant(linear);
                // The cofactor matrix is det x inverse transpose: the same direction, defined when singular
                const glm::dmat3 cofactor = std::fabs(det) > 1e-300 ? glm::inverseTranspose(linear) * det : linear;
                out.normals[v] = glm::vec3(cofactor * glm::dvec3(out.normals[v]) * (det < 0 ? -1.0 : 1.0));
            }
            if (!tangents.empty()) tangents[v] = glm::vec3(linear * glm::dvec3(tangents[v]));
        }
    }

    for (std::size_t v = 0; v < out.normals.size(); ++v) out.normals[v] = unitOr(out.normals[v], base.normals[v]);
    for (std::size_t v = 0; v < tangents.size(); ++v) {
        const glm::vec4& original = base.attributes.tangents[v];
        out.tangents.emplace_back(unitOr(tangents[v], glm::vec3(original)), original.w);
    }
    return out;
}

void checkDeformer(const Deformer& deformer, std::size_t objectCount, const std::string& where) {
    auto fail = [&](const std::string& what) { throw Error(ErrorKind::Data, where + ": " + what); };
    if (!deformer.base) fail("a deforming mesh without its base mesh");
    const std::size_t vertices = deformer.base->positions.size();
    if (deformer.morph) {
        const MorphTargets& morph = *deformer.morph;
        for (std::size_t k = 0; k < morph.targets.size(); ++k) {
            const MorphTarget& target = morph.targets[k];
            for (const auto* list : {&target.positions, &target.normals, &target.tangents})
                if (!list->empty() && list->size() != vertices)
                    fail("morph target " + std::to_string(k) + " has " + std::to_string(list->size()) + " displacements for " + std::to_string(vertices) +
                         " vertices");
        }
        if (morph.defaultWeights.size() != morph.targets.size()) fail("the morph targets and their default weights differ in count");
        if (!deformer.weights.empty() && deformer.weights.size() != morph.targets.size())
            fail("the morph weights animate " + std::to_string(deformer.weights.size()) + " targets of " + std::to_string(morph.targets.size()));
    }
    if (deformer.skin) {
        const Skin& skin = *deformer.skin;
        if (!deformer.skinWeights) fail("a skinned mesh without joint weights");
        if (skin.joints.empty()) fail("a skin without joints");
        if (skin.inverseBind.size() != skin.joints.size()) fail("a skin's joints and inverse bind matrices differ in count");
        for (int joint : skin.joints)
            if (joint < 0 || std::size_t(joint) >= objectCount) fail("a skin joint names object " + std::to_string(joint) + ", which does not exist");
        if (deformer.space >= int(objectCount)) fail("a skin's space names an object that does not exist");
        const SkinWeights& weights = *deformer.skinWeights;
        if (weights.influences != 4 && weights.influences != 8) fail("a skinned vertex has 4 or 8 influences, not " + std::to_string(weights.influences));
        if (weights.vertexCount() != vertices || weights.joints.size() != weights.weights.size())
            fail("the joint weights and the vertices differ in count");
        for (std::uint16_t j : weights.joints)
            if (j >= skin.joints.size()) fail("a vertex names joint " + std::to_string(j) + " of a skin with " + std::to_string(skin.joints.size()));
        for (float w : weights.weights)
            if (!(w >= 0) || !std::isfinite(w)) fail("a joint weight that is negative or not finite");
    }
}

}  // namespace keyray::scene
