#pragma once
/// \file
/// Meshes whose vertices depend on time: morph targets (blend shapes) and skins (linear blend
/// skinning). Plain, format-neutral data: the glTF importer fills it, and so can any other importer
/// (Assimp) or a test in code. Nothing here knows Embree or any file format.
///
/// Data flow: an ObjectDesc whose shape is a mesh may carry a Deformer. evaluate() (snapshot.hpp) calls
/// deformMesh() for each distinct Deformer and hands the result to the render layer in
/// ObjectState::deformed; RenderScene writes those vertices into the shape's Embree buffer and refits
/// its BVH (the topology never changes). Objects that share one Deformer share one deformed prototype.
///
/// A deformed mesh's vertices, in this order:
///   1. morph: p = base + sum_k w_k dp_k, n = base + sum_k w_k dn_k, t = base + sum_k w_k dt_k (the
///      weights are the Deformer's channels, or the morph's default weights where it has none);
///   2. skin:  M = sum_i w_i worldFromJoint_i(t) inverseBind_i; p' = spaceFromWorld M p,
///      n' = normalize(inverse transpose(spaceFromWorld M) n), tangent' = normalize(spaceFromWorld M t).
///      The object's own transform is then the world transform of `space`, not its node's (as glTF
///      says: a skinned mesh's node transform is ignored; the joints place it).

#include <keyray/anim/channel.hpp>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace keyray::shapes {
struct MeshData;
}

namespace keyray::scene {

struct SceneDesc;
struct ClipMix;

/// One morph target: displacements per vertex of the base mesh. Each list is empty (the target does not
/// move that attribute) or has one entry per base vertex.
struct MorphTarget {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec3> tangents;  ///< xyz only: the handedness (w) of a tangent never changes
};

/// The morph targets of a mesh and the weights it has when nothing animates them.
struct MorphTargets {
    std::vector<MorphTarget> targets;
    std::vector<double> defaultWeights;  ///< one per target (glTF mesh.weights, else 0)
};

/// A skeleton: the joints (scene objects, so that any channel that moves an object moves a joint) and
/// their inverse bind matrices (joint-from-mesh at bind time).
struct Skin {
    std::vector<int> joints;                   ///< indices into SceneDesc::objects
    std::vector<glm::dmat4> inverseBind;       ///< one per joint (identity where a file gives none)
};

/// Which joints move each vertex of the base mesh, and how much. `influences` (4 or 8) entries per
/// vertex; weights sum to 1 per vertex (normalised when read; a vertex with no weight at all follows
/// joint 0).
struct SkinWeights {
    int influences = 4;
    std::vector<std::uint16_t> joints;  ///< vertex x influences, indices into Skin::joints
    std::vector<float> weights;         ///< vertex x influences
    std::size_t vertexCount() const { return influences > 0 ? weights.size() / std::size_t(influences) : 0; }
};

/// How an object's mesh deforms over time: morph targets, a skin, or both. Shared (by shared_ptr) by
/// the objects that deform identically; each distinct Deformer is evaluated once per time.
struct Deformer {
    std::shared_ptr<const shapes::MeshData> base;  ///< the undeformed mesh (the object's shape's mesh)
    std::shared_ptr<const MorphTargets> morph;     ///< null: no morph targets
    /// Animated morph weights, one per target, or empty to use morph->defaultWeights.
    std::vector<anim::ScalarChannel> weights;
    /// With clips that mix (clips.hpp): the mix, and each layer's morph weights in its clip time (an
    /// empty entry: morph->defaultWeights); the weights are then the layers' mixed, and `weights` unused.
    std::shared_ptr<const ClipMix> mix;
    std::vector<std::vector<anim::ScalarChannel>> layerWeights;
    std::shared_ptr<const Skin> skin;              ///< null: not skinned
    std::shared_ptr<const SkinWeights> skinWeights;  ///< with skin: one set per base vertex
    /// With a skin: the object whose space the skinned vertices are expressed in (index into
    /// SceneDesc::objects, usually the model's import root), or -1 for world space. The deformed
    /// object's world transform is that object's.
    int space = -1;
};

/// A deformed mesh at one time: one entry per vertex of the Deformer's base mesh.
struct DeformedMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;   ///< unit; empty when the base mesh has none
    std::vector<glm::vec4> tangents;  ///< unit xyz, w the handedness; empty when the base has none
};

/// The morph weights of \p deformer at time \p t (one per target; empty without morph targets).
std::vector<double> morphWeights(const Deformer& deformer, double t);

/// The vertices of \p deformer's mesh at time \p t, given the world-from-object transforms of every
/// object of the scene at that time (worldTransforms(scene, t), for the joints and the space object).
/// Any time may be asked for (several inside one shutter, for motion blur).
DeformedMesh deformMesh(const Deformer& deformer, const std::vector<glm::dmat4>& world, double t);

/// Checks a deformer against its base mesh and the scene (sizes, joint indices, finite numbers);
/// throws keyray::Error (Data) naming \p where.
void checkDeformer(const Deformer& deformer, std::size_t objectCount, const std::string& where);

}  // namespace keyray::scene
