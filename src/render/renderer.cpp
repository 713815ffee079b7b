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
#include <chrono>
#include <cmath>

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
    renderScene_->setAlpha(textures_.get());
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
    stats.update = renderScene_->update(frame);

    start = std::chrono::steady_clock::now();
    const LightSet lights(frame, *renderScene_, environmentMap_.get(), textures_.get());
    const PinholeCamera camera(frame.camera, width_, height_);
    const CameraFootprint footprint(camera.origin(), 2 * std::tan(glm::radians(float(frame.camera.fovDegrees)) / 2) / float(height_), spp_);
    PathTracer tracer(*renderScene_, lights, frame, scene_.render.maxBounces, *textures_, footprint);
    tracer.setControls(controls_);
    const scene::PixelFilter filter = scene_.render.filter;
    const std::uint64_t frameKey = settings_.fixedNoise ? 0 : std::uint64_t(std::llround(frameNumber * 1024.0));

    Film film(width_, height_);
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
                        Sampler samplers[8] = {pixelSampler, pixelSampler, pixelSampler, pixelSampler,
                                               pixelSampler, pixelSampler, pixelSampler, pixelSampler};
                        for (int s = passBegin; s < passEnd; ++s) {
                            glm::vec3 origins[8], directions[8];
                            int traced[8];
                            for (int k = 0; k < 8; ++k) {
                                origins[k] = camera.origin();
                                traced[k] = 0;
                                if (!valid[k]) continue;
                                samplers[k].startPixelSample(bx + (k & 3), by + (k >> 2), s);
                                const glm::vec2 offset = filterOffset(filter, samplers[k].getCameraSample().film);
                                directions[k] = camera.direction(float(bx + (k & 3)) + 0.5f + offset.x, float(by + (k >> 2)) + 0.5f + offset.y);
                                // never let NaN reach Embree: a non-finite lane is left to the tracer, which drops it
                                traced[k] = std::isfinite(directions[k].x + directions[k].y + directions[k].z + origins[k].x + origins[k].y + origins[k].z);
                            }
                            PrimaryHit primary[8];
                            SurfaceHit hits[8];
                            bool found[8];
                            renderScene_->intersect8(origins, directions, traced, hits, found);
                            for (int k = 0; k < 8; ++k) {
                                if (!valid[k]) continue;
                                primary[k].found = found[k];
                                if (found[k]) primary[k].hit = hits[k];
                                FirstHit first;
                                const glm::vec3 l = tracer.radiance(origins[k], directions[k], samplers[k], rays, &first, traced[k] ? &primary[k] : nullptr);
                                if (!(std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.z))) {
                                    ++dropped;
                                    continue;
                                }
                                film.at(bx + (k & 3), by + (k >> 2))
                                    .addSample(l, first.hit, first.distance * glm::dot(directions[k], camera.forward()), first.normal, first.albedo);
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
