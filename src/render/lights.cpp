#include <keyray/render/lights.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace keyray::render {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

float smoothstep(float edge0, float edge1, float x) {
    if (edge1 <= edge0) return x >= edge1 ? 1.0f : 0.0f;
    const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

/// The area scale of a linear map at a surface point with object-space normal n: dA_world / dA_object.
float areaJacobian(const Instance& instance, const glm::vec3& objectNormal) {
    return std::fabs(instance.determinant) * glm::length(instance.normalFromObject * objectNormal);
}

}  // namespace

LightSet::LightSet(const scene::FrameSnapshot& frame, const RenderScene& scene)
    : scene_(scene), emitterOf_(scene.instances().size(), -1), environment_(frame.environment) {
    for (std::size_t i = 0; i < frame.lights.size(); ++i) {
        const scene::LightState& light = frame.lights[i];
        if (glm::dot(light.radiance, glm::dvec3(1)) <= 0) continue;
        Entry e;
        e.position = light.position;
        e.direction = light.direction;
        e.radiance = light.radiance;
        switch (light.type) {
            case scene::LightType::Point: e.kind = Kind::Point; break;
            case scene::LightType::Spot:
                e.kind = Kind::Spot;
                e.cosOuter = float(light.cosOuter);
                e.cosInner = float(light.cosInner);
                break;
            case scene::LightType::Directional: e.kind = Kind::Directional; break;
            case scene::LightType::Quad:
            case scene::LightType::Sphere: continue;  // with the instances below
        }
        lights_.push_back(e);
    }
    const auto& instances = scene.instances();
    for (std::size_t i = 0; i < instances.size(); ++i) {
        const Instance& instance = instances[i];
        if (!instance.visible) continue;
        Entry e;
        e.instance = int(i);
        if (instance.areaLight >= 0) {
            const scene::LightState& light = frame.lights[std::size_t(instance.areaLight)];
            e.radiance = light.radiance;
            e.position = light.position;
            if (light.type == scene::LightType::Sphere) {
                e.kind = Kind::Sphere;
                e.radius = float(light.radius);
            } else {
                e.kind = Kind::Quad;
                e.direction = light.direction;
                e.axisU = glm::vec3(instance.worldFromObject[0]);  // unit quad: columns are the edges
                e.axisV = glm::vec3(instance.worldFromObject[2]);
                e.area = glm::length(glm::cross(e.axisU, e.axisV));
            }
        } else {
            const glm::dvec3 emitted = scene::emission(frame.objects[std::size_t(instance.object)].material);
            if (!(glm::dot(emitted, glm::dvec3(1)) > 0)) continue;
            const Prototype& p = scene.prototype(instance.prototype);
            e.radiance = glm::vec3(emitted);
            const glm::mat3 linear(instance.worldFromObject);
            const float sx = glm::length(linear[0]), sy = glm::length(linear[1]), sz = glm::length(linear[2]);
            const bool uniformScale = std::fabs(sx - sy) <= 1e-5f * sx && std::fabs(sx - sz) <= 1e-5f * sx &&
                                      std::fabs(glm::dot(linear[0], linear[1])) <= 1e-5f * sx * sy &&
                                      std::fabs(glm::dot(linear[0], linear[2])) <= 1e-5f * sx * sz &&
                                      std::fabs(glm::dot(linear[1], linear[2])) <= 1e-5f * sy * sz;
            if (p.sphere && uniformScale) {
                // Still a sphere in the world: sample the cone it subtends, as for sphere lights
                e.kind = Kind::Sphere;
                e.position = glm::vec3(instance.worldFromObject[3]);
                e.radius = p.radius * sx;
            } else {
                e.kind = Kind::Object;
                e.area = p.area();
                e.twoSided = !p.sphere && p.mesh.twoSided;
            }
        }
        emitterOf_[i] = int(lights_.size());
        lights_.push_back(e);
    }
    hasEnvironment_ = environment_.type == scene::EnvironmentType::Constant
                          ? glm::dot(environment_.color, glm::dvec3(1)) > 0
                          : glm::dot(environment_.top + environment_.bottom, glm::dvec3(1)) > 0;
    if (hasEnvironment_) lights_.push_back(Entry{Kind::Environment});
}

glm::vec3 LightSet::environment(const glm::vec3& d) const {
    if (environment_.type == scene::EnvironmentType::Constant) return environment_.color;
    const float t = 0.5f * (std::clamp(d.y, -1.0f, 1.0f) + 1);
    return glm::mix(glm::vec3(environment_.bottom), glm::vec3(environment_.top), t);
}

float LightSet::pdfEnvironment(const glm::vec3& direction, const glm::vec3& n) const {
    if (!hasEnvironment_) return 0;
    return std::max(0.0f, glm::dot(direction, n)) / kPi * selection();
}

bool LightSet::sample(std::size_t index, const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const {
    const float select = selection();
    const Entry& e = lights_[index];
    out.instance = e.instance;
    out.primitive = -1;
    auto toPoint = [&](const glm::vec3& q) {
        const glm::vec3 d = q - p;
        out.distance = glm::length(d);
        out.wi = d / out.distance;
    };
    switch (e.kind) {
        case Kind::Point:
        case Kind::Spot: {
            toPoint(e.position);
            float falloff = 1;
            if (e.kind == Kind::Spot) falloff = smoothstep(e.cosOuter, e.cosInner, glm::dot(-out.wi, e.direction));
            out.radiance = e.radiance * (falloff / (out.distance * out.distance));
            out.pdf = select;
            out.delta = true;
            return falloff > 0 && out.distance > 0;
        }
        case Kind::Directional:
            out.wi = -e.direction;
            out.distance = kInfinity;
            out.radiance = e.radiance;
            out.pdf = select;
            out.delta = true;
            return true;
        case Kind::Environment: {
            const Frame frame(n);
            out.wi = frame.toWorld(cosineHemisphere(u));
            out.distance = kInfinity;
            out.radiance = environment(out.wi);
            out.pdf = std::max(0.0f, glm::dot(out.wi, n)) / kPi * select;
            out.delta = false;
            return out.pdf > 0;
        }
        case Kind::Sphere: {
            const glm::vec3 toCentre = e.position - p;
            const float d2 = glm::dot(toCentre, toCentre), r2 = e.radius * e.radius;
            if (d2 <= r2) return false;  // inside the light: it lights nothing here
            const float cosMax = std::sqrt(std::max(0.0f, 1 - r2 / d2));
            const Frame frame(toCentre / std::sqrt(d2));
            out.wi = frame.toWorld(uniformCone(u, cosMax));
            // Distance to the near side of the sphere along wi
            const float b = glm::dot(out.wi, toCentre), disc = b * b - (d2 - r2);
            out.distance = b - std::sqrt(std::max(0.0f, disc));
            out.radiance = e.radiance;
            out.pdf = select / (2 * kPi * (1 - cosMax));
            out.delta = false;
            return out.distance > 0 && std::isfinite(out.pdf);
        }
        case Kind::Quad: {
            const glm::vec3 q = e.position + (u.x - 0.5f) * e.axisU + (u.y - 0.5f) * e.axisV;
            toPoint(q);
            const float cosLight = glm::dot(-out.wi, e.direction);  // one-sided: emits towards direction
            if (cosLight <= 0 || out.distance <= 0) return false;
            out.radiance = e.radiance;
            out.pdf = select * out.distance * out.distance / (cosLight * e.area);
            out.delta = false;
            return true;
        }
        case Kind::Object: {
            // A point uniform in object-space area, mapped to the world; the density carries the
            // local area scale, so any transform (non-uniform scale too) is sampled exactly
            const Instance& instance = scene_.instances()[std::size_t(e.instance)];
            const Prototype& proto = scene_.prototype(instance.prototype);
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
            toPoint(glm::vec3(instance.worldFromObject * glm::vec4(objectPoint, 1)));
            const glm::vec3 worldNormal = glm::normalize(instance.normalFromObject * objectNormal);
            float cosLight = glm::dot(-out.wi, worldNormal);
            if (e.twoSided) cosLight = std::fabs(cosLight);
            if (cosLight <= 0 || out.distance <= 0) return false;
            const float pdfArea = 1 / (e.area * areaJacobian(instance, objectNormal));
            out.radiance = e.radiance;
            out.pdf = select * pdfArea * out.distance * out.distance / cosLight;
            out.delta = false;
            return std::isfinite(out.pdf);
        }
    }
    return false;
}

glm::vec3 LightSet::emitted(const SurfaceHit& hit, const glm::vec3& direction) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return glm::vec3(0);
    const Entry& e = lights_[std::size_t(index)];
    const float cosine = glm::dot(-direction, hit.geometricNormal);
    if (e.kind == Kind::Quad) return glm::dot(-direction, e.direction) > 0 ? e.radiance : glm::vec3(0);
    if (e.kind == Kind::Sphere) return cosine > 0 ? e.radiance : glm::vec3(0);
    return cosine > 0 || e.twoSided ? e.radiance : glm::vec3(0);
}

float LightSet::pdfHit(const glm::vec3& p, const SurfaceHit& hit) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return 0;
    const Entry& e = lights_[std::size_t(index)];
    const float select = selection();
    if (e.kind == Kind::Sphere) {
        const glm::vec3 toCentre = e.position - p;
        const float d2 = glm::dot(toCentre, toCentre), r2 = e.radius * e.radius;
        if (d2 <= r2) return 0;
        const float cosMax = std::sqrt(std::max(0.0f, 1 - r2 / d2));
        return select / (2 * kPi * (1 - cosMax));
    }
    const glm::vec3 d = hit.position - p;
    const float d2 = glm::dot(d, d);
    const float cosLight = std::fabs(glm::dot(d, hit.geometricNormal)) / std::sqrt(d2);
    if (cosLight <= 0) return 0;
    return select * pdfArea(e, hit) * d2 / cosLight;
}

float LightSet::pdfArea(const Entry& e, const SurfaceHit& hit) const {
    if (e.kind == Kind::Quad) return 1 / e.area;
    const Instance& instance = scene_.instances()[std::size_t(e.instance)];
    return 1 / (e.area * areaJacobian(instance, hit.objectNormal));
}

}  // namespace keyray::render
