#include <keyray/render/renderer.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/render/adaptive.hpp>
#include <keyray/render/camera.hpp>
#include <keyray/render/sampler.hpp>
#include <keyray/scene/degenerate.hpp>
#include <keyray/scene/snapshot.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

namespace keyray::render {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A film offset in pixels from a point of [0, 1)^2: the box filter, or a Gaussian (sigma 0.5 px,
/// truncated at 1.5 px) by importance sampling, so that every sample has weight 1.
glm::vec2 filterOffset(scene::PixelFilter filter, glm::vec2 u) {
    if (filter == scene::PixelFilter::Box) return u - glm::vec2(0.5f);
    constexpr float sigma = 0.5f, radius = 1.5f;
    const float tail = 1 - std::exp(-radius * radius / (2 * sigma * sigma));
    const float r = sigma * std::sqrt(-2 * std::log(1 - u.x * tail));
    const float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi)};
}

/// The camera at \p n evenly spaced frames from \p open to \p close (one state when it does not move).
std::vector<scene::CameraState> camerasAcross(const scene::SceneDesc& scene, double open, double close, int n) {
    std::vector<scene::CameraState> states;
    bool moves = false;
    for (int k = 0; k < n; ++k) {
        const double frame = open + (close - open) * double(k) / double(n - 1);
        states.push_back(scene::evaluateCamera(scene, scene::worldTransforms(scene, scene.render.timeOfFrame(frame)), frame));
        const scene::CameraState &a = states.front(), &b = states.back();
        moves = moves || a.position != b.position || a.forward != b.forward || a.up != b.up || a.fovDegrees != b.fovDegrees ||
                a.lensRadius != b.lensRadius || a.focusDistance != b.focusDistance || a.bladeRotation != b.bladeRotation;
    }
    if (!moves) states.resize(1);
    return states;
}

/// Screen-space motion of a first hit, in pixels per frame: where its surface point is half a frame
/// later minus where it was half a frame earlier, each through that time's camera.
struct MotionVectors {
    std::vector<glm::mat4> before, after;  ///< per instance, world from object at frame -/+ 1/2
    std::optional<PinholeCamera> cameraBefore, cameraAfter;
};

MotionVectors motionVectors(const scene::SceneDesc& scene, const RenderScene& renderScene, double frame, int width, int height) {
    MotionVectors m;
    for (int side = 0; side < 2; ++side) {
        const double at = frame + (side ? 0.5 : -0.5);
        const std::vector<glm::dmat4> world = scene::worldTransforms(scene, scene.render.timeOfFrame(at));
        std::vector<glm::mat4>& list = side ? m.after : m.before;
        for (const Instance& instance : renderScene.instances())
            list.push_back(instance.object >= 0 ? glm::mat4(world[std::size_t(instance.object)]) : instance.worldFromObject);
        (side ? m.cameraAfter : m.cameraBefore).emplace(scene::evaluateCamera(scene, world, at), width, height);
    }
    return m;
}

}  // namespace

Renderer::Renderer(const scene::SceneDesc& scene, RenderSettingsOverride settings)
    : scene_(scene),
      settings_(settings),
      width_(settings.width > 0 ? settings.width : scene.render.width),
      height_(settings.height > 0 ? settings.height : scene.render.height),
      spp_(settings.spp > 0 ? settings.spp : scene.render.spp),
      seed_(settings.seed >= 0 ? std::uint64_t(settings.seed) : scene.render.seed),
      sampler_(settings.sampler.value_or(scene.render.sampler)),
      noiseThreshold_(settings.noiseThreshold >= 0 ? settings.noiseThreshold : scene.render.noiseThreshold),
      minSpp_(std::min(spp_, settings.minSpp >= 0 ? settings.minSpp : scene.render.minSpp)),
      controls_{float(settings.clampIndirect >= 0 ? settings.clampIndirect : scene.render.clampIndirect),
                float(settings.filterGlossy >= 0 ? settings.filterGlossy : scene.render.filterGlossy)},
      device_(settings.embreeIsa.empty() ? "" : "isa=" + settings.embreeIsa),
      renderScene_(std::make_unique<RenderScene>(scene, device_)),
      environmentMap_(loadEnvironmentMap(scene)),
      textures_(std::make_unique<SceneTextures>(scene, scene.render.textures && !settings.noTextures, scene.render.textureCacheMb)) {
    renderScene_->setTextures(textures_.get());
}

Film Renderer::render(double frameNumber, FrameStats& stats, const TileProgress& progress, const StopCheck& stop) {
    // Evaluate the animation and bring Embree to this frame
    auto start = std::chrono::steady_clock::now();
    const scene::FrameSnapshot frame = scene::evaluate(scene_, frameNumber);
    stats.evaluateSeconds = secondsSince(start);
    // Embree asserts on a ray that starts beyond 1.8e18 (a coordinate of 1.9e18 aborted with SIGABRT):
    // such a camera, reached by a key or by linear extrapolation, is an error of the frame instead
    const glm::dvec3 eye = frame.camera.position;
    if (!(std::max({std::fabs(eye.x), std::fabs(eye.y), std::fabs(eye.z)}) < scene::kFarthestCoordinate))
        throw Error(ErrorKind::Data, "frame " + formatNumber(frameNumber) + ": the camera is at (" + formatNumber(eye.x) + ", " + formatNumber(eye.y) +
                                         ", " + formatNumber(eye.z) + "), farther from the origin than a ray can start (" +
                                         formatNumber(scene::kFarthestCoordinate) + ")");
    // Motion blur: the shutter's times, the objects' transforms across it, and the camera's
    const scene::Shutter shutter = settings_.shutter ? *settings_.shutter : scene_.render.shutter;
    const bool blur = shutter.isOpen();
    const int cameraSteps = scene_.render.motionSteps > 0 ? scene_.render.motionSteps : 17;
    const CameraMotion cameraMotion(blur ? camerasAcross(scene_, frameNumber + shutter.open, frameNumber + shutter.close, cameraSteps)
                                         : std::vector<scene::CameraState>{frame.camera});
    const double openSeconds = scene_.render.timeOfFrame(frameNumber + shutter.open), closeSeconds = scene_.render.timeOfFrame(frameNumber + shutter.close);
    stats.update = blur ? renderScene_->update(frame, ShutterTimes{openSeconds, closeSeconds, scene_.render.motionSteps}) : renderScene_->update(frame);
    stats.embreeBytes = renderScene_->embreeBytes();
    for (const Instance& instance : renderScene_->instances()) {
        stats.movingInstances += instance.motionSteps > 1;
        stats.motionSteps = std::max(stats.motionSteps, instance.motionSteps);
    }
    stats.motionSteps = std::max(stats.motionSteps, stats.update.deformedSteps);

    start = std::chrono::steady_clock::now();
    const scene::LightSamplerKind lightSampler = settings_.lightSampler.value_or(scene_.render.lightSampler);
    const LightSet lights(frame, *renderScene_, environmentMap_.get(), textures_.get(), lightSampler);
    const PinholeCamera camera(frame.camera, width_, height_);
    const CameraFootprint footprint(camera.origin(), 2 * std::tan(glm::radians(float(frame.camera.fovDegrees)) / 2) / float(height_), spp_);
    PathTracer tracer(*renderScene_, lights, frame, scene_.render.maxBounces, *textures_, footprint);
    tracer.setControls(controls_);
    if (blur) tracer.setShutter(scene_, openSeconds, closeSeconds);
    const bool needLens = camera.hasLens() || cameraMotion.at(0).lensRadius > 0 || cameraMotion.at(1).lensRadius > 0;
    // Lights (and the environment, and what emissive objects emit) at the ray's time: with the shutter
    // open, the scene evaluated at the middles of kLightSlices equal slices of it, each with its light
    // set; a path uses its time's slice, so a light changing inside the shutter blends
    constexpr int kLightSlices = 8;
    std::vector<scene::FrameSnapshot> sliceFrames;
    std::vector<std::unique_ptr<LightSet>> sliceLights;
    std::vector<std::unique_ptr<PathTracer>> sliceTracers;
    if (blur) {
        sliceFrames.reserve(kLightSlices);  // the light sets and tracers keep pointers into them
        for (int j = 0; j < kLightSlices; ++j) {
            sliceFrames.push_back(scene::evaluate(scene_, frameNumber + shutter.open + (shutter.close - shutter.open) * (j + 0.5) / kLightSlices));
            sliceLights.push_back(std::make_unique<LightSet>(sliceFrames.back(), *renderScene_, environmentMap_.get(), textures_.get(), lightSampler));
            sliceTracers.push_back(std::make_unique<PathTracer>(*renderScene_, *sliceLights.back(), sliceFrames.back(), scene_.render.maxBounces, *textures_, footprint));
            sliceTracers.back()->setShutter(scene_, openSeconds, closeSeconds);
            sliceTracers.back()->setControls(controls_);
        }
    }
    auto tracerAt = [&](float time) -> const PathTracer& {
        return blur ? *sliceTracers[std::size_t(std::min(kLightSlices - 1, int(time * kLightSlices)))] : tracer;
    };
    const std::optional<MotionVectors> vectors =
        settings_.aovs ? std::optional<MotionVectors>(motionVectors(scene_, *renderScene_, frameNumber, width_, height_)) : std::nullopt;
    // The motion vectors take each first hit back into its object's space: inverted once per still instance
    std::vector<glm::mat4> objectFromWorld;
    if (vectors)
        for (const Instance& instance : renderScene_->instances())
            objectFromWorld.push_back(instance.motionSteps <= 1 ? glm::inverse(instance.worldFromObject) : glm::mat4(0));
    const scene::PixelFilter filter = scene_.render.filter;
    const std::uint64_t frameKey = settings_.fixedNoise ? 0 : std::uint64_t(std::llround(frameNumber * 1024.0));

    Film film(width_, height_, settings_.aovs);
    const int tilesX = (width_ + kTileSize - 1) / kTileSize, tilesY = (height_ + kTileSize - 1) / kTileSize;
    const std::size_t tileCount = std::size_t(tilesX) * std::size_t(tilesY);
    std::vector<RayCounts> tileRays(tileCount);
    std::vector<std::uint64_t> tileDropped(tileCount, 0);
    std::atomic<std::size_t> done{0};
    std::atomic<bool> stopped{false};
    const Sampler pixelSampler(sampler_, spp_, width_, height_, seed_, frameKey);

    // Adaptive sampling renders in passes up to fixed sample counts, deciding between passes which
    // pixels go on; without it one pass takes every pixel to spp
    const std::vector<int> passEnds = adaptiveCheckpoints(spp_, noiseThreshold_, minSpp_);
    std::vector<std::uint8_t> active(std::size_t(width_) * std::size_t(height_), 1);
    const std::size_t progressTotal = tileCount * passEnds.size();
    int passBegin = 0;
    for (const int passEnd : passEnds) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tileCount), [&](const tbb::blocked_range<std::size_t>& range) {
            // Denormals cost time and change nothing visible; every thread flushes them alike
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            // One sampler a packet lane, made once: each keeps its pixel's Sobol digits (about 2 KB)
            // until startPixelSample moves it to another pixel, so there is nothing to copy per packet
            Sampler samplers[8] = {pixelSampler, pixelSampler, pixelSampler, pixelSampler, pixelSampler, pixelSampler, pixelSampler, pixelSampler};
            for (std::size_t tile = range.begin(); tile != range.end(); ++tile) {
                // Between tiles: a stop request (SIGINT, SIGTERM) leaves the remaining tiles out
                if (stopped || (stop && stop())) {
                    stopped = true;
                    return;
                }
                const int x0 = int(tile % std::size_t(tilesX)) * kTileSize, y0 = int(tile / std::size_t(tilesX)) * kTileSize;
                const int x1 = std::min(x0 + kTileSize, width_), y1 = std::min(y0 + kTileSize, height_);
                // Counted locally: neighbouring tiles' counters share cache lines across threads
                RayCounts rays;
                std::uint64_t dropped = 0;
                // Camera rays in packets of 4 x 2 pixels, one sample each; the paths go on one by one
                for (int by = y0; by < y1; by += 2)
                    for (int bx = x0; bx < x1; bx += 4) {
                        int valid[8], any = 0;
                        for (int k = 0; k < 8; ++k) {
                            const int x = bx + (k & 3), y = by + (k >> 2);
                            valid[k] = x < x1 && y < y1 && active[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
                            any |= valid[k];
                        }
                        if (!any) continue;
                        for (int s = passBegin; s < passEnd; ++s) {
                            glm::vec3 origins[8], directions[8];
                            int traced[8];
                            float times[8];
                            for (int k = 0; k < 8; ++k) {
                                origins[k] = camera.origin();
                                traced[k] = 0;
                                times[k] = 0;
                                if (!valid[k]) continue;
                                samplers[k].startPixelSample(bx + (k & 3), by + (k >> 2), s);
                                // The time and lens numbers only where the shutter is open or the camera has a lens
                                CameraSample cs;
                                if (blur || needLens)
                                    cs = samplers[k].getCameraSample();
                                else
                                    cs.film = samplers[k].getPixel2D();
                                const glm::vec2 offset = filterOffset(filter, cs.film);
                                const float fx = float(bx + (k & 3)) + 0.5f + offset.x, fy = float(by + (k >> 2)) + 0.5f + offset.y;
                                times[k] = blur ? cs.time : 0.0f;
                                const glm::vec2 lens = needLens ? cs.lens : glm::vec2(0);
                                if (cameraMotion.moves())
                                    PinholeCamera(cameraMotion.at(times[k]), width_, height_).ray(fx, fy, lens, origins[k], directions[k]);
                                else
                                    camera.ray(fx, fy, lens, origins[k], directions[k]);
                                // never let NaN reach Embree: a non-finite lane is left to the tracer, which drops it
                                traced[k] = std::isfinite(directions[k].x + directions[k].y + directions[k].z + origins[k].x + origins[k].y + origins[k].z);
                            }
                            PrimaryHit primary[8];
                            SurfaceHit hits[8];
                            bool found[8];
                            // A packet of one or two rays (adaptive sampling's late passes, the image's edge)
                            // costs as much as eight: those rays go one by one
                            if (std::count(traced, traced + 8, 1) > 2) {
                                renderScene_->intersect8(origins, directions, traced, hits, found, blur ? times : nullptr);
                            } else {
                                for (int k = 0; k < 8; ++k)
                                    found[k] = traced[k] && renderScene_->intersect(origins[k], directions[k], std::numeric_limits<float>::infinity(), hits[k], true,
                                                                                   blur ? times[k] : 0.0f);
                            }
                            for (int k = 0; k < 8; ++k) {
                                if (!valid[k]) continue;
                                primary[k].found = found[k];
                                if (found[k]) primary[k].hit = hits[k];
                                FirstHit first;
                                const glm::vec3 l = tracerAt(times[k]).radiance(origins[k], directions[k], samplers[k], rays, &first, traced[k] ? &primary[k] : nullptr, times[k]);
                                if (!(std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.z))) {
                                    ++dropped;
                                    continue;
                                }
                                film.at(bx + (k & 3), by + (k >> 2))
                                    .addSample(l, first.hit, first.distance * glm::dot(directions[k], camera.forward()), first.normal, first.albedo);
                                if (first.hit && vectors && found[k]) {
                                    // The surface point in its object's space, then where that point is half a frame either side
                                    const unsigned i = hits[k].instance;
                                    const glm::mat4 inverse = renderScene_->instances()[i].motionSteps <= 1 ? objectFromWorld[i]
                                                                                                            : glm::inverse(renderScene_->worldFromObjectAt(i, times[k]));
                                    const glm::vec4 local = inverse * glm::vec4(hits[k].position, 1);
                                    const glm::vec2 motion = vectors->cameraAfter->project(glm::vec3(vectors->after[i] * local)) -
                                                             vectors->cameraBefore->project(glm::vec3(vectors->before[i] * local));
                                    if (std::isfinite(motion.x) && std::isfinite(motion.y)) *film.motionAt(bx + (k & 3), by + (k >> 2)) += motion;
                                }
                            }
                        }
                    }
                tileRays[tile] += rays;
                tileDropped[tile] += dropped;
                const std::size_t finished = ++done;
                if (progress) progress(finished, progressTotal);
            }
        });
        if (stopped) break;
        if (passEnd < spp_) updateActivePixels(film, noiseThreshold_, active);
        passBegin = passEnd;
    }
    for (std::size_t t = 0; t < tileCount; ++t) {
        stats.rays += tileRays[t];
        stats.droppedSamples += tileDropped[t];
    }
    stats.samples = stats.droppedSamples;
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) stats.samples += film.at(x, y).samples;
    stats.renderSeconds = secondsSince(start);
    stats.stopped = stopped;
    return film;
}

}  // namespace keyray::render
