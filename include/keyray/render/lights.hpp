#pragma once
/// \file
/// Every source of light in one frame, for next-event estimation and multiple importance sampling:
/// point, spot and directional lights (delta), quad and sphere area lights, emissive objects, and the
/// environment. Which lights a shading point samples is `render.light_sampler`: every light (one shadow
/// ray each; `auto` does so with up to kSampleAllLimit lights), or one chosen by the light tree
/// (light_tree.hpp; `auto` above kSampleAllLimit) or uniformly.

#include <keyray/core/distribution.hpp>
#include <keyray/lights/registry.hpp>
#include <keyray/render/light_tree.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/render/texturing.hpp>
#include <keyray/scene/snapshot.hpp>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace keyray::render {

using lights::EmitterHit;
using lights::LightSample;

namespace detail {
template <typename>
struct KindEmitters;
template <typename... K>
struct KindEmitters<scene::Kinds<K...>> {
    template <typename... Extra>
    using With = std::variant<typename K::Emitter..., Extra...>;
};
}  // namespace detail

/// A map environment's texels and the distribution that importance-samples them, made once per scene;
/// a frame's rotation only turns directions. The distribution is piecewise constant over (u, v) cells of
/// at most kMaxDistributionWidth x kMaxDistributionWidth / 2 (one per texel for maps up to 2048 x 1024,
/// else blocks of texels), each weighted by the mean of the bilinear lookup's luminance over the cell
/// (its texels and, weighted 1/8 per axis, the ones around it: never 0 where the lookup is not) and by
/// sin(theta) at its centre (the solid angle a cell covers); then MIS-compensated: less the mean
/// luminance over the sphere, clamped at 0 (light sampling only where the map is brighter than average;
/// BSDF sampling covers the rest).
struct EnvironmentMap {
    static constexpr int kMaxDistributionWidth = 2048;
    environments::LatLongImage image;
    Distribution2D distribution;
    bool compensated = false;         ///< the distribution is MIS-compensated (the mean taken off)
    std::size_t nonFiniteTexels = 0;  ///< NaN or infinite values, read as 0
    std::size_t negativeTexels = 0;   ///< negative values, read as 0
    float mostNegative = 0;           ///< the lowest of them
    /// A warning for the user when the image had values that are not radiance (NaN, infinite, or negative
    /// beyond the -0.01 that compressed HDR images commonly ring to); empty otherwise.
    std::string warning(const std::string& file) const;

    /// Builds the distribution of \p image; values that are not radiance are set to 0 and counted.
    explicit EnvironmentMap(environments::LatLongImage image);
    /// Solid-angle density of sampling unrotated map direction with map coordinates \p uv.
    float pdf(glm::vec2 uv) const;
};

/// The sky of one frame (without its sun) tabulated as a map of kSkyTableWidth x kSkyTableWidth / 2
/// texels, the radiance at each texel's centre: the sky is sampled by its distribution (and looked up
/// analytically).
constexpr int kSkyTableWidth = 256;
EnvironmentMap skyTable(const environments::Sky::State& sky);

/// The map of \p scene's environment, read through io, or null when the environment is not a map.
/// Throws keyray::Error (MissingInput) when the image cannot be read.
std::shared_ptr<const EnvironmentMap> loadEnvironmentMap(const scene::SceneDesc& scene);

class LightSet {
public:
    /// \p map: the environment's texels when it is a map (loadEnvironmentMap, once per scene). With
    /// \p textures, emissive objects whose emission is textured emit their texture, and their triangles
    /// are chosen by emitted power (area x the texture's mean over the triangle).
    /// \p sampler: how lights are chosen (render.light_sampler).
    LightSet(const scene::FrameSnapshot& frame, const RenderScene& scene, const EnvironmentMap* map = nullptr,
             const SceneTextures* textures = nullptr, scene::LightSamplerKind sampler = scene::LightSamplerKind::Auto);

    static constexpr std::size_t kSampleAllLimit = 8;

    bool empty() const { return lights_.empty(); }
    std::size_t size() const { return lights_.size(); }
    /// True when every light is sampled at each shading point; else pick() chooses one.
    bool sampleAll() const { return sampler_ == scene::LightSamplerKind::All; }
    /// The light sampler in use (`auto` resolved).
    scene::LightSamplerKind sampler() const { return sampler_; }
    /// The light to sample from p when not sampling all, and the probability of choosing it, from u in
    /// [0, 1); nullopt when none can light p. \p selectNormal: the surface's normal on the side lights
    /// are sampled from (opaque surfaces), or 0 (a transmissive one: every side).
    std::optional<SelectedLight> pick(const glm::vec3& p, const glm::vec3& selectNormal, float u) const;
    /// The probability that pick() chooses light \p index from p (1 when sampling all).
    float selection(const glm::vec3& p, const glm::vec3& selectNormal, std::size_t index) const;
    /// The light tree of this frame (built for `tree`; empty otherwise).
    const LightTree& tree() const { return tree_; }
    /// Samples a point on light \p index, chosen with probability \p select, as seen from p (normal n
    /// faces the outgoing side).
    bool sample(std::size_t index, float select, const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const;
    /// Radiance emitted by a surface hit of an emitter instance towards -direction.
    glm::vec3 emitted(const SurfaceHit& hit, const glm::vec3& direction) const;
    /// Solid-angle density (selection included) with which sample() from p (whose pick() got
    /// \p selectNormal) would choose the hit point.
    float pdfHit(const glm::vec3& p, const glm::vec3& selectNormal, const SurfaceHit& hit) const;
    /// Environment radiance arriving along -direction... i.e. seen looking along direction; with the
    /// discs of directional lights with an angle (seen by every ray but the camera's, as in Cycles).
    glm::vec3 environment(const glm::vec3& direction) const;
    /// What a camera ray that leaves the scene sees: the environment, or the colour a map environment
    /// puts behind the scene instead (`background`).
    glm::vec3 background(const glm::vec3& direction) const;
    /// Density (selection included) of sampling the environment along direction from a point with normal n
    /// (a sky's sun and sky together).
    float pdfEnvironment(const glm::vec3& direction, const glm::vec3& n) const;
    /// What a BSDF-sampled ray (density \p bsdfPdf, from a point with normal n) that leaves the scene
    /// brings, weighted against light sampling by the power heuristic: the radiance, and in \p weight
    /// its weight; or, for a sky, whose sun and sky are sampled apart, and where directional lights have
    /// discs, each part weighted against its own density (and \p weight 1).
    glm::vec3 environmentWeighted(const glm::vec3& direction, float bsdfPdf, const glm::vec3& n, float& weight) const;
    /// Density (selection included) with which the directional lights with an angle sample direction,
    /// summed over them (each is sampled and weighted on its own; their discs rarely overlap).
    float pdfDistant(const glm::vec3& direction) const;
    /// True when the instance emits (an area light or an emissive object).
    bool isEmitter(unsigned instance) const { return emitterOf_[instance] >= 0; }

private:
    /// An emissive object, sampled uniformly by object-space area (any transform, mesh or sphere).
    struct ObjectEmitter {
        glm::vec3 radiance{0};
        float area = 0;  ///< object-space area
        bool twoSided = false;
        const Instance* instance = nullptr;
        const Prototype* prototype = nullptr;
        // Textured emission: the object's material at this frame and its textures; triangles are then
        // chosen by power (cumulative area x mean emitted luminance), not by area
        const SceneTextures* textures = nullptr;
        const scene::MaterialState* material = nullptr;
        std::vector<float> powerCdf;
        /// The radiance at a point with texture coordinates \p uv (and vertex colour \p color).
        glm::vec3 radianceAt(const glm::vec2 uv[2], const glm::vec4& color) const;
        /// Density per object-space area of choosing a point of triangle \p t (meshes; any for spheres).
        float objectAreaDensity(std::size_t t) const;
        bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const;
        glm::vec3 emitted(const glm::vec3& direction, const EmitterHit& hit) const;
        float pdfHit(const glm::vec3& p, const EmitterHit& hit, float select) const;
    };
    /// The environment: a map by its distribution (or uniformly over the sphere when it asks); a sky
    /// (without its sun, a light of its own: SunEmitter) by a distribution tabulated for the frame; the
    /// other kinds by the cosine about the shading normal.
    struct EnvironmentEmitter {
        scene::EnvironmentState environment;
        const EnvironmentMap* map = nullptr;  ///< a map's texels, or the sky's table
        /// All the environment sends along direction (a sky's sun included).
        glm::vec3 radiance(const glm::vec3& direction) const;
        /// What this emitter samples: all of it, or a sky without its sun.
        glm::vec3 sampledRadiance(const glm::vec3& direction) const;
        /// Solid-angle density of sample() choosing direction from a point with normal n.
        float pdf(const glm::vec3& direction, const glm::vec3& n, float select) const;
        bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const;
        glm::vec3 emitted(const glm::vec3&, const EmitterHit&) const { return glm::vec3(0); }
        float pdfHit(const glm::vec3&, const EmitterHit&, float) const { return 0; }
    };
    /// A sky's sun disc, sampled uniformly in its cone.
    struct SunEmitter {
        glm::dvec3 direction{0, 1, 0};
        glm::vec3 radiance{0};
        double cosRadius = 1;
        float cone = 0;  ///< 1 - cosRadius
        bool contains(const glm::vec3& d) const { return glm::dot(glm::dvec3(d), direction) >= cosRadius; }
        float pdf(const glm::vec3& d, float select) const { return contains(d) ? select / (2 * kPi * cone) : 0; }
        bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const;
        glm::vec3 emitted(const glm::vec3&, const EmitterHit&) const { return glm::vec3(0); }
        float pdfHit(const glm::vec3&, const EmitterHit&, float) const { return 0; }
    };
    using Emitter = detail::KindEmitters<lights::LightKinds>::With<lights::SphereEmitter, ObjectEmitter, EnvironmentEmitter, SunEmitter>;
    struct Entry {
        Emitter emitter;
        int instance = -1;
    };

    /// environmentWeighted() without the directional lights' discs.
    glm::vec3 environmentAloneWeighted(const glm::vec3& direction, float bsdfPdf, const glm::vec3& n, float& weight) const;
    /// The probability of choosing an infinite light (environment, sun, directional): the same for all.
    float infiniteSelection() const;
    /// The tree's view of light \p e: its bounds, or nullopt for an infinite light.
    std::optional<LightBounds> boundsOf(const Entry& e) const;

    const RenderScene& scene_;
    std::vector<Entry> lights_;
    std::vector<int> emitterOf_;  // per instance: index into lights_, or -1
    EnvironmentEmitter environment_;
    std::unique_ptr<EnvironmentMap> skyTable_;  ///< a sky's radiance tabulated for this frame, for sampling
    std::optional<SunEmitter> sun_;             ///< a sky's sun, when it shows
    std::vector<lights::DistantDisc> discs_;    ///< the discs of directional lights with an angle
    bool hasEnvironment_ = false;
    scene::LightSamplerKind sampler_ = scene::LightSamplerKind::All;
    LightTree tree_;
};

}  // namespace keyray::render
