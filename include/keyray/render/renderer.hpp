#pragma once
/// \file
/// Renders frames of a scene: evaluate the description at the frame's time, update the Embree scene,
/// trace every pixel's samples in tiles over TBB, return the film.

#include <keyray/render/film.hpp>
#include <keyray/render/integrator.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <atomic>
#include <functional>
#include <optional>

namespace keyray::render {

struct RenderSettingsOverride {
    int width = 0, height = 0;  ///< 0: the scene's
    int spp = 0;                ///< 0: the scene's
    std::int64_t seed = -1;     ///< -1: the scene's
    bool fixedNoise = false;    ///< the same noise pattern every frame (A/B comparisons)
    bool aovs = false;
    /// Embree's instruction set ("sse4.2", "avx2", "avx512"; empty: the best the processor has). The
    /// golden tests pin it: different ISAs hit slightly different triangles at edges.
    std::string embreeIsa;
    bool noTextures = false;    ///< materials keep their factors (timing textured against untextured)
    std::optional<scene::Shutter> shutter;  ///< the command line's --shutter (nullopt: the scene's)
    std::optional<scene::SamplerKind> sampler;  ///< unset: the scene's
    std::optional<scene::LightSamplerKind> lightSampler;  ///< unset: the scene's
    double noiseThreshold = -1;  ///< < 0: the scene's (0 turns adaptive sampling off)
    int minSpp = -1;             ///< < 0: the scene's
    double clampIndirect = -1;   ///< < 0: the scene's (0: off)
    double filterGlossy = -1;    ///< < 0: the scene's (0: off)
};

struct FrameStats {
    double evaluateSeconds = 0;
    UpdateStats update;
    std::int64_t embreeBytes = 0;      ///< what Embree holds after the update (BVHs, buffers)
    int movingInstances = 0;           ///< instances with more than one motion step
    int motionSteps = 0;               ///< the most steps any instance got
    double renderSeconds = 0;
    RayCounts rays;
    std::uint64_t droppedSamples = 0;  ///< NaN or infinite samples, left out of their pixel
    std::uint64_t samples = 0;         ///< samples taken, dropped ones included (adaptive sampling takes fewer than spp a pixel)
    bool stopped = false;              ///< the stop check said so: the film is incomplete, not to be written
};

/// Called from render threads after each finished tile: (tiles done, tiles in the frame).
using TileProgress = std::function<void(std::size_t, std::size_t)>;
/// Called from render threads before each tile; true stops the frame (a signal arrived).
using StopCheck = std::function<bool()>;

class Renderer {
public:
    static constexpr int kTileSize = 16;

    Renderer(const scene::SceneDesc& scene, RenderSettingsOverride settings);

    int width() const { return width_; }
    int height() const { return height_; }
    int spp() const { return spp_; }
    const RenderScene& renderScene() const { return *renderScene_; }
    /// The environment map's texels and distribution (read once), or null when the environment is no map.
    const EnvironmentMap* environmentMap() const { return environmentMap_.get(); }

    /// Renders frame \p frame (frame numbers as in the scene; fractional allowed). When \p stop returns
    /// true the remaining tiles are left out and \p stats.stopped is set.
    Film render(double frame, FrameStats& stats, const TileProgress& progress = {}, const StopCheck& stop = {});

private:
    const scene::SceneDesc& scene_;
    RenderSettingsOverride settings_;
    int width_, height_, spp_;
    std::uint64_t seed_;
    scene::SamplerKind sampler_;
    double noiseThreshold_;
    int minSpp_;
    PathControls controls_;
    EmbreeDevice device_;  // after settings_: built from its ISA
    std::unique_ptr<RenderScene> renderScene_;
    std::shared_ptr<const EnvironmentMap> environmentMap_;
    std::unique_ptr<SceneTextures> textures_;
};

}  // namespace keyray::render
