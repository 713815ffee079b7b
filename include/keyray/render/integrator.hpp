#pragma once
/// \file
/// The path tracer: next-event estimation with multiple importance sampling (power heuristic) at every
/// non-specular vertex, Russian roulette after a few bounces.

#include <keyray/render/lights.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/sampler.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/render/texturing.hpp>

#include <cstdint>

namespace keyray::render {

/// Ray counts by kind.
struct RayCounts {
    std::uint64_t camera = 0, bounce = 0, shadow = 0;
    RayCounts& operator+=(const RayCounts& o) {
        camera += o.camera;
        bounce += o.bounce;
        shadow += o.shadow;
        return *this;
    }
    std::uint64_t total() const { return camera + bounce + shadow; }
};

/// What the first hit of a camera ray saw, for the AOVs.
struct FirstHit {
    bool hit = false;
    float distance = 0;
    glm::vec3 normal{0};
    glm::vec3 albedo{0};
};

/// A camera ray's first hit, traced already (in a packet).
struct PrimaryHit {
    bool found = false;
    SurfaceHit hit;
};

/// The biased firefly controls, 0 = off (render.clamp_indirect, render.filter_glossy).
struct PathControls {
    float clampIndirect = 0;  ///< the largest channel of a sample's light after the first bounce, at most this
    float filterGlossy = 0;   ///< after a non-specular bounce, lobes are at least this rough
};

class PathTracer {
public:
    PathTracer(const RenderScene& scene, const LightSet& lights, const scene::FrameSnapshot& frame, int maxBounces)
        : scene_(scene), lights_(lights), frame_(frame), maxBounces_(maxBounces) {}
    /// With the objects' textures, looked up over the camera's pixel footprint at each hit.
    PathTracer(const RenderScene& scene, const LightSet& lights, const scene::FrameSnapshot& frame, int maxBounces,
               const SceneTextures& textures, const CameraFootprint& footprint)
        : scene_(scene), lights_(lights), frame_(frame), maxBounces_(maxBounces), textures_(&textures), footprint_(&footprint) {}

    /// Radiance arriving at origin from direction (unit). Rays of non-finite origin or direction are
    /// never traced: the result is then NaN, for the caller to drop. With \p primary, the first hit
    /// (of a camera ray) is taken from it instead of being traced.
    /// \p time is the path's time in the shutter, [0, 1]: every ray of the path is traced at it.
    glm::vec3 radiance(glm::vec3 origin, glm::vec3 direction, Sampler& sampler, RayCounts& counts, FirstHit* first,
                       const PrimaryHit* primary = nullptr, float time = 0) const;
    /// With the shutter open (seconds \p open to \p close): materials are evaluated at each path's
    /// time, so that a colour changing inside the shutter blends.
    void setShutter(const scene::SceneDesc& scene, double open, double close) {
        shutterScene_ = &scene;
        shutterOpen_ = open;
        shutterClose_ = close;
    }

    void setControls(const PathControls& controls) { controls_ = controls; }

private:
    const RenderScene& scene_;
    const LightSet& lights_;
    const scene::FrameSnapshot& frame_;
    int maxBounces_;
    const SceneTextures* textures_ = nullptr;
    const CameraFootprint* footprint_ = nullptr;
    const scene::SceneDesc* shutterScene_ = nullptr;
    double shutterOpen_ = 0, shutterClose_ = 0;
    PathControls controls_;
};

}  // namespace keyray::render
