#pragma once
/// \file
/// Per-hit texturing: the footprint of a pixel at a hit (pbrt-v4's Camera::Approximate_dp_dxy), the
/// UV derivatives that follow from it, and the textures of every object's material, looked up through
/// io::TextureSystem and applied to the material's State before its BSDF is built.

#include <keyray/io/texture.hpp>
#include <keyray/scene/scene_desc.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace keyray::render {

struct SurfaceHit;

/// The position's derivatives along a triangle's UVs (pbrt's, from two edges); for a triangle whose
/// UVs are degenerate, zero (no footprint: the finest MIP level).
struct TriangleDerivatives {
    glm::vec3 dpdu{0}, dpdv{0};
};
TriangleDerivatives triangleDerivatives(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec2& uv0,
                                        const glm::vec2& uv1, const glm::vec2& uv2);

/// Generates per-vertex tangents for normal maps from UV set 0, with glTF's conventions (those of
/// MikkTSpace, which the spec asks for): the tangent follows +u, orthogonalised against the vertex
/// normal, averaged over the vertex's triangles weighted by their corner angles; the handedness w makes
/// w cross(normal, tangent) point up the image (towards -v, glTF's v running down). A vertex shared by
/// triangles of both handednesses (mirrored UVs) is split, so neither side averages the other's tangent
/// away. No-op for a mesh without UVs.
void generateTangents(shapes::TriangleMesh& mesh);

/// How far UV moves per pixel, in x and y.
struct UvDerivatives {
    float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
};

/// The least-squares UV derivatives of position derivatives dpdx, dpdy on a surface with dpdu, dpdv
/// (pbrt-v4's SurfaceInteraction::ComputeDifferentials); zero where the system is degenerate.
UvDerivatives uvDerivatives(const glm::vec3& dpdu, const glm::vec3& dpdv, const glm::vec3& dpdx, const glm::vec3& dpdy);

/// A pinhole camera's pixel footprint anywhere in the scene: the camera's ray differentials at the
/// image centre (the smallest), carried to the plane of the hit, as pbrt-v4's Approximate_dp_dxy does,
/// scaled down by max(1/8, 1/sqrt(spp)) because the pixel's samples together resolve more than one
/// pixel's width. Used at every bounce (the footprint a camera would see there).
class CameraFootprint {
public:
    /// \p pixelAngle: 2 tan(fov / 2) / image height, the spread of neighbouring camera rays at unit distance.
    CameraFootprint(const glm::vec3& origin, float pixelAngle, int spp);
    /// dp/dx and dp/dy at point \p p with unit normal \p n.
    void at(const glm::vec3& p, const glm::vec3& n, glm::vec3& dpdx, glm::vec3& dpdy) const;

private:
    glm::vec3 origin_;
    float spread_;
};

/// The textures of every object of a scene, opened once (their files exist: the loader checked), and
/// applied per hit. Determinism: lookups depend only on the hit and its footprint, never on the cache.
class SceneTextures {
public:
    /// Opens every texture of \p scene's objects (none when \p enabled is false: materials keep their
    /// factors) in a cache of \p cacheMegabytes. Throws keyray::Error (MissingInput, Data) naming the
    /// scene or model location of a texture that cannot be read.
    SceneTextures(const scene::SceneDesc& scene, bool enabled, double cacheMegabytes);
    ~SceneTextures();

    /// The texture lookups apply() makes for object \p object (one per image read alike, whatever the
    /// channels used: glTF's metallic and roughness are one), its normal map included.
    std::size_t lookupsPerShading(int object) const;
    /// Whether object \p object has textures or vertex colours to apply.
    bool textured(int object) const;
    /// Multiplies the textured parameters of \p material (object \p object's State at this frame) by
    /// their textures at \p hit, filtered over the footprint \p d; vertex colours multiply the kind's
    /// first texture slot (its base colour); a normal map bends \p hit's shading normal.
    void apply(int object, SurfaceHit& hit, const UvDerivatives& d, scene::MaterialState& material) const;

    /// Whether object \p object's material cuts out (mask) or lets through (blend) by its alpha.
    bool hasAlpha(int object) const { return object >= 0 && alpha_[std::size_t(object)].mode != scene::AlphaMode::Opaque; }
    /// Whether the surface of object \p object is there at texture coordinates \p uv for a ray whose
    /// own deterministic random number is \p u in [0, 1): mask, alpha >= cutoff; blend, u < alpha
    /// (stochastic transparency). The alpha texture is read at its finest level (a hit has no
    /// footprint yet).
    bool present(int object, const glm::vec2 uv[2], float u) const;

    const io::TextureSystem& system() const { return *system_; }

    /// The triangle power table of a textured emitter, made by \p make the first time it is asked for and
    /// kept for later frames (LightSet is rebuilt every frame; the textures do not change). Kept from the
    /// first frame's factors: an animated factor then samples slightly worse, never with bias (a
    /// triangle whose table entry is zero is still found by BSDF rays, at full MIS weight).
    template <typename Make>
    const std::vector<float>& emitterPower(int object, Make&& make) const {
        std::lock_guard<std::mutex> lock(powerMutex_);
        auto found = power_.find(object);
        if (found == power_.end()) found = power_.emplace(object, make()).first;
        return found->second;
    }

private:
    struct Binding {
        int slot;  ///< index into the kind's textureSlots()
        io::TextureSystem::Handle handle;
        scene::TextureRef ref;
        /// An earlier binding of the object whose lookup is this one's (the same image, UV set, transform,
        /// wrap and colour space: glTF's metallic and roughness are two channels of one image), or -1
        int sameLookupAs = -1;
    };
    /// Bindings of one object whose lookups are remembered for the next ones (more: looked up each)
    static constexpr std::size_t kRememberedLookups = 8;
    std::unique_ptr<io::TextureSystem> system_;
    std::vector<std::vector<Binding>> objects_;  // per object
    std::vector<std::optional<std::pair<Binding, double>>> normalMaps_;  // per object: the map and its scale
    std::vector<char> hasColors_;                // per object: its mesh has vertex colours
    struct AlphaBinding {
        scene::AlphaMode mode = scene::AlphaMode::Opaque;
        float cutoff = 0.5f, factor = 1;
        std::optional<Binding> texture;
    };
    std::vector<AlphaBinding> alpha_;  // per object
    mutable std::mutex powerMutex_;
    mutable std::map<int, std::vector<float>> power_;
};

/// The value of texture \p ref at \p uv (its set already chosen) with UV derivatives \p d: transformed,
/// filtered, sRGB-decoded when its colour space says so (rgb only; alpha is linear).
glm::vec4 lookupTexture(const io::TextureSystem& system, io::TextureSystem::Handle handle, const scene::TextureRef& ref, glm::vec2 uv,
                        const UvDerivatives& d);

}  // namespace keyray::render
