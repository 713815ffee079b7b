#include <keyray/render/lights.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::render {
namespace {

using lights::kInfinity;
using lights::pointTowards;

/// The area scale of a linear map at a surface point with object-space normal n: dA_world / dA_object.
float areaJacobian(const Instance& instance, const glm::vec3& objectNormal) {
    return std::fabs(instance.determinant) * glm::length(instance.normalFromObject * objectNormal);
}

glm::vec3 environmentRadiance(const scene::EnvironmentState& environment, const glm::vec3& d) {
    return std::visit([&](const auto& state) { return state.radiance(d); }, environment);
}

/// Whether an open surface of this material emits from both sides: the material's own choice where it
/// has one (pbr's double_sided), else yes.
template <typename S>
auto emitsBothSides(const S& state, int) -> decltype(state.emitsBothSides()) { return state.emitsBothSides(); }
template <typename S>
bool emitsBothSides(const S&, long) { return true; }

EmitterHit emitterHit(const SurfaceHit& hit) { return {hit.position, hit.geometricNormal, hit.objectNormal}; }

}  // namespace

LightSet::LightSet(const scene::FrameSnapshot& frame, const RenderScene& scene)
    : scene_(scene), emitterOf_(scene.instances().size(), -1), environment_(frame.environment) {
    // Delta lights: sampled, never hit
    for (const scene::LightState& light : frame.lights)
        std::visit(
            [&](const auto& state) {
                using KindEmitter = typename lights::LightKinds::KindOf<std::decay_t<decltype(state)>>::Emitter;
                if constexpr (std::is_constructible_v<KindEmitter, decltype(state)>)
                    if (glm::dot(state.radiance, glm::dvec3(1)) > 0) lights_.push_back(Entry{KindEmitter(state), -1});
            },
            light);
    // Area lights and emissive objects: instances of the scene, both sampled and hit
    const auto& instances = scene.instances();
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Instance& instance = instances[i];
        if (!instance.visible) continue;
        std::optional<Emitter> emitter;
        if (instance.areaLight >= 0) {
            std::visit(
                [&](const auto& state) {
                    using KindEmitter = typename lights::LightKinds::KindOf<std::decay_t<decltype(state)>>::Emitter;
                    if constexpr (std::is_constructible_v<KindEmitter, decltype(state), const glm::mat4&>)
                        emitter.emplace(KindEmitter(state, instance.worldFromObject));
                },
                frame.lights[std::size_t(instance.areaLight)]);
        } else {
            const scene::MaterialState& material = frame.objects[std::size_t(instance.object)].material;
            const glm::dvec3 emitted = scene::emission(material);
            if (!(glm::dot(emitted, glm::dvec3(1)) > 0)) continue;
            const Prototype& p = scene.prototype(instance.prototype);
            const glm::mat3 linear(instance.worldFromObject);
            const float sx = glm::length(linear[0]), sy = glm::length(linear[1]), sz = glm::length(linear[2]);
            const bool uniformScale = std::fabs(sx - sy) <= 1e-5f * sx && std::fabs(sx - sz) <= 1e-5f * sx &&
                                      std::fabs(glm::dot(linear[0], linear[1])) <= 1e-5f * sx * sy &&
                                      std::fabs(glm::dot(linear[0], linear[2])) <= 1e-5f * sx * sz &&
                                      std::fabs(glm::dot(linear[1], linear[2])) <= 1e-5f * sy * sz;
            if (p.sphere && uniformScale) {
                // Still a sphere in the world: sample the cone it subtends, as for sphere lights
                emitter.emplace(lights::SphereEmitter{glm::vec3(instance.worldFromObject[3]), glm::vec3(emitted), p.radius * sx});
            } else {
                const bool bothSides = std::visit([](const auto& state) { return emitsBothSides(state, 0); }, material);
                emitter.emplace(ObjectEmitter{glm::vec3(emitted), p.area(), !p.sphere && p.mesh.twoSided && bothSides, &instance, &p});
            }
        }
        if (!emitter) continue;
        emitterOf_[i] = int(lights_.size());
        lights_.push_back(Entry{std::move(*emitter), int(i)});
    }
    hasEnvironment_ = std::visit([](const auto& state) { return state.emits(); }, environment_);
    if (hasEnvironment_) lights_.push_back(Entry{EnvironmentEmitter{environment_}, -1});
}

glm::vec3 LightSet::environment(const glm::vec3& d) const { return environmentRadiance(environment_, d); }

float LightSet::pdfEnvironment(const glm::vec3& direction, const glm::vec3& n) const {
    if (!hasEnvironment_) return 0;
    return std::max(0.0f, glm::dot(direction, n)) / kPi * selection();
}

bool LightSet::sample(std::size_t index, const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const {
    const Entry& e = lights_[index];
    out.instance = e.instance;
    out.primitive = -1;
    const float select = selection();
    return std::visit([&](const auto& emitter) { return emitter.sample(p, n, u, select, out); }, e.emitter);
}

glm::vec3 LightSet::emitted(const SurfaceHit& hit, const glm::vec3& direction) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return glm::vec3(0);
    const EmitterHit h = emitterHit(hit);
    return std::visit([&](const auto& emitter) { return emitter.emitted(direction, h); }, lights_[std::size_t(index)].emitter);
}

float LightSet::pdfHit(const glm::vec3& p, const SurfaceHit& hit) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return 0;
    const EmitterHit h = emitterHit(hit);
    const float select = selection();
    return std::visit([&](const auto& emitter) { return emitter.pdfHit(p, h, select); }, lights_[std::size_t(index)].emitter);
}

// --- The emitters that are not light kinds ---

bool LightSet::EnvironmentEmitter::sample(const glm::vec3& /*p*/, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const {
    const Frame frame(n);
    out.wi = frame.toWorld(cosineHemisphere(u));
    out.distance = kInfinity;
    out.radiance = environmentRadiance(environment, out.wi);
    out.pdf = std::max(0.0f, glm::dot(out.wi, n)) / kPi * select;
    out.delta = false;
    return out.pdf > 0;
}

bool LightSet::ObjectEmitter::sample(const glm::vec3& p, const glm::vec3& /*n*/, glm::vec2 u, float select, LightSample& out) const {
    // A point uniform in object-space area, mapped to the world; the density carries the local area
    // scale, so any transform (non-uniform scale too) is sampled exactly
    const Prototype& proto = *prototype;
    glm::vec3 objectPoint, objectNormal;
    if (proto.sphere) {
        objectNormal = uniformSphere(u);
        objectPoint = objectNormal * proto.radius;
    } else {
        // Reuse u.x to choose the triangle, then stretch it back to [0, 1)
        const float target = u.x * proto.areaCdf.back();
        const auto it = std::upper_bound(proto.areaCdf.begin(), proto.areaCdf.end(), target);
        const std::size_t t = std::min(std::size_t(it - proto.areaCdf.begin()), proto.areaCdf.size() - 1);
        const float lo = t ? proto.areaCdf[t - 1] : 0, hi = proto.areaCdf[t];
        const float ux = hi > lo ? std::clamp((target - lo) / (hi - lo), 0.0f, 0.99999994f) : 0.5f;
        const glm::vec2 b = uniformTriangle({ux, u.y});
        const TriangleMesh& m = proto.mesh;
        const glm::vec3 a = m.positions[m.indices[3 * t]], v1 = m.positions[m.indices[3 * t + 1]], v2 = m.positions[m.indices[3 * t + 2]];
        objectPoint = (1 - b.x - b.y) * a + b.x * v1 + b.y * v2;
        objectNormal = glm::normalize(glm::cross(v1 - a, v2 - a));
        out.primitive = int(t);  // a mesh may hide its own triangles
    }
    pointTowards(p, glm::vec3(instance->worldFromObject * glm::vec4(objectPoint, 1)), out);
    const glm::vec3 worldNormal = glm::normalize(instance->normalFromObject * objectNormal);
    float cosLight = glm::dot(-out.wi, worldNormal);
    if (twoSided) cosLight = std::fabs(cosLight);
    if (cosLight <= 0 || out.distance <= 0) return false;
    const float pdfArea = 1 / (area * areaJacobian(*instance, objectNormal));
    out.radiance = radiance;
    out.pdf = select * pdfArea * out.distance * out.distance / cosLight;
    out.delta = false;
    return std::isfinite(out.pdf);
}

glm::vec3 LightSet::ObjectEmitter::emitted(const glm::vec3& direction, const EmitterHit& hit) const {
    return glm::dot(-direction, hit.geometricNormal) > 0 || twoSided ? radiance : glm::vec3(0);
}

float LightSet::ObjectEmitter::pdfHit(const glm::vec3& p, const EmitterHit& hit, float select) const {
    const glm::vec3 d = hit.position - p;
    const float d2 = glm::dot(d, d);
    const float cosLight = std::fabs(glm::dot(d, hit.geometricNormal)) / std::sqrt(d2);
    if (cosLight <= 0) return 0;
    return select * (1 / (area * areaJacobian(*instance, hit.objectNormal))) * d2 / cosLight;
}

}  // namespace keyray::render
