#include <keyray/render/bsdf.hpp>
#include <keyray/render/integrator.hpp>

#include <keyray/core/check.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace keyray::render {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr int kRouletteDepth = 3;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

static_assert(LightSet::kSampleAllLimit <= std::size_t(dims::kMaxLightsPerBounce), "a bounce's sample dimensions hold every light sampled");

/// The sample dimension of the \p i-th light sampled at bounce \p depth: in the bounce's block for the
/// first kMaxLightsPerBounce, else (render.light_sampler: all, with many lights) in a range of their
/// own, far past every bounce's block.
int lightDimension(int depth, std::size_t i) {
    if (i < std::size_t(dims::kMaxLightsPerBounce)) return dims::bounce(depth, dims::kLight + 2 * int(i));
    return (1 << 24) + depth * (1 << 20) + 2 * int(std::min<std::size_t>(i, (1 << 19) - 1));
}

/// render.filter_glossy: a material with a roughness gets at least \p minimum (after a non-specular bounce).
template <typename S>
auto roughen(S& state, double minimum, int) -> decltype(void(state.roughness)) { state.roughness = std::max(state.roughness, minimum); }
template <typename S>
void roughen(S&, double, long) {}

/// render.clamp_indirect: \p l scaled so that its largest channel is at most \p limit.
glm::vec3 clampLargest(const glm::vec3& l, float limit) {
    const float largest = std::max({l.x, l.y, l.z});
    return largest > limit ? l * (limit / largest) : l;
}

/// A ray origin just off the surface, on the side of direction w, scaled to the coordinates' magnitude.
glm::vec3 offset(const glm::vec3& p, const glm::vec3& n, const glm::vec3& w) {
    const float scale = 1e-4f * (1 + std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}));
    return p + (glm::dot(w, n) > 0 ? n : -n) * scale;
}

}  // namespace

glm::vec3 PathTracer::radiance(glm::vec3 origin, glm::vec3 direction, Sampler& sampler, RayCounts& counts, FirstHit* first,
                               const PrimaryHit* primary, float time) const {
    const glm::vec3 nan(std::numeric_limits<float>::quiet_NaN());
    glm::vec3 result(0), throughput(1);
    // Light of paths with more than one bounce goes apart only to be clamped (render.clamp_indirect)
    glm::vec3 clamped(0);
    glm::vec3& indirect = controls_.clampIndirect > 0 ? clamped : result;
    bool diffused = false;  // a non-specular bounce came before (render.filter_glossy)
    bool specularBounce = true;  // the camera ray counts as specular: emitters seen directly get full weight
    float bsdfPdf = 0;
    glm::vec3 previousPoint(0), previousNormal(0), previousSelectNormal(0);

    for (int depth = 0;; ++depth) {
        if (!finite(origin) || !finite(direction)) return nan;  // never let NaN reach Embree
        SurfaceHit hit;
        bool found;
        if (depth == 0 && primary) {
            found = primary->found;
            if (found) hit = primary->hit;
        } else {
            found = scene_.intersect(origin, direction, kInfinity, hit, depth == 0, time);
        }
        (depth == 0 ? counts.camera : counts.bounce) += 1;

        if (!found) {
            float weight = 1;
            const glm::vec3 env = depth == 0      ? lights_.background(direction)
                                  : specularBounce ? lights_.environment(direction)
                                                   : lights_.environmentWeighted(direction, bsdfPdf, previousNormal, weight);
            (depth >= 2 ? indirect : result) += throughput * env * weight;
            break;
        }
        // Emitters: add what they send back, weighted against light sampling. Area lights and emissive
        // objects stop the path; a surface that also scatters (pbr with emission) carries it on
        const Instance& instance = scene_.instances()[hit.instance];
        if (lights_.isEmitter(hit.instance)) {
            const glm::vec3 le = lights_.emitted(hit, direction);
            const float weight = specularBounce ? 1 : powerHeuristic(bsdfPdf, lights_.pdfHit(previousPoint, previousSelectNormal, hit));
            (depth >= 2 ? indirect : result) += throughput * le * weight;
            if (first && depth == 0) *first = {true, hit.distance, hit.shadingNormal, glm::vec3(le)};
            if (instance.areaLight >= 0 || Bsdf(frame_.objects[std::size_t(instance.object)].material).flags() == BsdfFlags::None) break;
        }
        if (depth > maxBounces_) break;  // the ray was traced for its emitter hit only

        scene::MaterialState material = shutterScene_ ? scene::evaluateMaterial(shutterScene_->objects[std::size_t(instance.object)].material,
                                                                                shutterOpen_ + (shutterClose_ - shutterOpen_) * double(time))
                                                      : frame_.objects[std::size_t(instance.object)].material;
        if (textures_ && textures_->textured(instance.object)) {
            glm::vec3 dpdx, dpdy;
            footprint_->at(hit.position, hit.geometricNormal, dpdx, dpdy);
            textures_->apply(instance.object, hit, uvDerivatives(hit.dpdu, hit.dpdv, dpdx, dpdy), material);
        }
        if (diffused && controls_.filterGlossy > 0)
            std::visit([&](auto& state) { roughen(state, double(controls_.filterGlossy), 0); }, material);
        const Bsdf bsdf(material);
        const glm::vec3 wo = -direction;
        glm::vec3 ng = hit.geometricNormal, ns = hit.shadingNormal;
        // Opaque surfaces are lit from the side the ray came from; transmissive ones keep their orientation
        if (!bsdf.isTransmissive() && glm::dot(wo, ng) < 0) {
            ng = -ng;
            ns = -ns;
        }
        if (first && depth == 0) *first = {true, hit.distance, ns, bsdf.albedo()};
        const Frame frame(ns);
        const glm::vec3 woLocal = frame.toLocal(wo);

        // Next-event estimation: every light (render.light_sampler: all), or one chosen by the light
        // tree or uniformly. The tree weighs lights by the surface's side where it is opaque
        const glm::vec3 selectNormal = bsdf.isTransmissive() ? glm::vec3(0) : ng;
        if (!bsdf.isSpecular() && !lights_.empty()) {
            const bool all = lights_.sampleAll();
            sampler.seek(dims::bounce(depth, dims::kLightPick));
            std::optional<SelectedLight> picked = all ? SelectedLight{0, 1} : lights_.pick(hit.position, selectNormal, sampler.get1D());
            const std::size_t begin = picked ? picked->index : 0;
            const std::size_t end = !picked ? 0 : all ? lights_.size() : begin + 1;
            for (std::size_t index = begin; index < end; ++index) {
                LightSample ls;
                sampler.seek(lightDimension(depth, index - begin));
                const glm::vec2 uLight = sampler.get2D();
                if (!lights_.sample(index, picked->pmf, hit.position, ns, uLight, ls) || (!bsdf.isTransmissive() && glm::dot(ls.wi, ng) <= 0) ||
                    !(ls.pdf > 0))
                    continue;
                const glm::vec3 wiLocal = frame.toLocal(ls.wi);
                const glm::vec3 f = bsdf.eval(woLocal, wiLocal);
                if (f == glm::vec3(0)) continue;
                const glm::vec3 shadowOrigin = offset(hit.position, ng, ls.wi);
                if (!finite(shadowOrigin) || !finite(ls.wi)) continue;
                ++counts.shadow;
                const bool visible = ls.instance >= 0 ? scene_.reaches(shadowOrigin, ls.wi, ls.distance, unsigned(ls.instance), ls.primitive, time)
                                                      : !scene_.occluded(shadowOrigin, ls.wi, std::isinf(ls.distance) ? kInfinity : ls.distance * (1 - 1e-4f), time);
                if (visible) {
                    KEYRAY_DCHECK_MSG(std::fabs(glm::length(ls.wi) - 1) < 1e-3f, "light sample direction not normalised");
                    const float weight = ls.delta ? 1 : powerHeuristic(ls.pdf, bsdf.pdf(woLocal, wiLocal));
                    (depth >= 1 ? indirect : result) += throughput * f * ls.radiance * (weight / ls.pdf);
                }
            }
        }

        // Continue the path
        BsdfSample bs;
        sampler.seek(dims::bounce(depth, dims::kBsdf));
        const glm::vec2 uBsdf = sampler.get2D();
        const float uLobe = sampler.get1D();
        if (!bsdf.sample(woLocal, uBsdf, uLobe, bs)) break;
        KEYRAY_DCHECK_MSG(bs.specular || bs.pdf > 0, "a non-specular BSDF sample with no density");
        KEYRAY_DCHECK_MSG(finite(bs.weight), "a BSDF sample weight that is not finite");
        const glm::vec3 wi = frame.toWorld(bs.wi);
        // A reflection must leave on the lit side of the true surface, a refraction through it
        const bool transmitted = bs.wi.z * woLocal.z < 0;
        if (!transmitted && glm::dot(wi, ng) * glm::dot(wo, ng) <= 0) break;
        throughput *= bs.weight;
        KEYRAY_DCHECK_MSG(finite(throughput), "path throughput is not finite");
        specularBounce = bs.specular;
        diffused = diffused || !bs.specular;
        bsdfPdf = bs.pdf;
        previousPoint = hit.position;
        previousNormal = ns;
        previousSelectNormal = selectNormal;
        origin = offset(hit.position, ng, wi);
        direction = wi;

        if (depth + 1 >= kRouletteDepth) {
            const float survive = std::min(0.95f, std::max({throughput.x, throughput.y, throughput.z}));
            sampler.seek(dims::bounce(depth, dims::kRoulette));
            if (sampler.get1D() >= survive) break;
            throughput /= survive;
        }
    }
    return controls_.clampIndirect > 0 ? result + clampLargest(clamped, controls_.clampIndirect) : result;
}

}  // namespace keyray::render
