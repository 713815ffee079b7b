#pragma once
/// \file
/// What every light kind shares: the sample record of next-event estimation and the few facts of a
/// surface hit that an area light's density and emission need. A light kind's render-time behaviour is
/// its `Emitter`: built from the kind's State once per frame (area lights also from the world transform
/// of their unit shape), it samples a direction from a shading point, and for area lights gives the
/// radiance and density of a hit on it.

#include <keyray/core/math.hpp>
#include <keyray/core/sampling.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace keyray::lights {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct LightSample {
    glm::vec3 wi{0};       ///< unit, from the shading point towards the light
    float distance = 0;    ///< to the sampled point; infinity for directional and environment
    glm::vec3 radiance{0}; ///< arriving radiance (delta lights: irradiance-like term incl. 1/d^2)
    float pdf = 0;         ///< solid angle, selection included; for delta lights the selection only
    bool delta = false;
    int instance = -1;     ///< the emitter instance sampled (area lights, emissive objects), else -1
    int primitive = -1;    ///< the triangle sampled on an emissive mesh, else -1 (any part of the instance)
};

/// A ray's hit on an emitter, as far as its emission and density depend on it.
struct EmitterHit {
    glm::vec3 position;
    glm::vec3 geometricNormal;  ///< unit, world space, as wound
    glm::vec3 objectNormal;     ///< unit, object space
};

/// The direction and distance from p to q.
inline void pointTowards(const glm::vec3& p, const glm::vec3& q, LightSample& out) {
    const glm::vec3 d = q - p;
    out.distance = glm::length(d);
    out.wi = d / out.distance;
}

/// Where a light at \p position points at time t: towards its target when it has one, else along its
/// direction; unit, straight down when neither gives a usable direction.
template <typename Channel, typename OptionalChannel>
glm::dvec3 aim(const glm::dvec3& position, const Channel& direction, const OptionalChannel& target, double t) {
    return safeNormalize(target ? target->value(t) - position : direction.value(t), glm::dvec3(0, -1, 0));
}

/// A light that is a point, direction or cone: never hit by a ray, so nothing is emitted towards one
/// and its density is not a solid angle.
struct DeltaEmitter {
    glm::vec3 emitted(const glm::vec3&, const EmitterHit&) const { return glm::vec3(0); }
    float pdfHit(const glm::vec3&, const EmitterHit&, float) const { return 0; }
};

/// Samples the cone that a sphere of \p radius at \p centre subtends from p (also used for emissive
/// spheres). Emits from its outside.
struct SphereEmitter {
    glm::vec3 centre{0}, radiance{0};
    float radius = 0;

    bool sample(const glm::vec3& p, const glm::vec3& /*n*/, glm::vec2 u, float select, LightSample& out) const {
        const glm::vec3 toCentre = centre - p;
        const float d2 = glm::dot(toCentre, toCentre), r2 = radius * radius;
        if (d2 <= r2) return false;  // inside the light: it lights nothing here
        const float oneMinusCosMax = oneMinusCosCone(r2, d2);
        const Frame frame(toCentre / std::sqrt(d2));
        out.wi = frame.toWorld(uniformCone(u, oneMinusCosMax));
        // Distance to the near side of the sphere along wi
        const float b = glm::dot(out.wi, toCentre), disc = b * b - (d2 - r2);
        out.distance = b - std::sqrt(std::max(0.0f, disc));
        out.radiance = radiance;
        out.pdf = select / (2 * kPi * oneMinusCosMax);
        out.delta = false;
        return out.distance > 0 && std::isfinite(out.pdf);
    }
    glm::vec3 emitted(const glm::vec3& direction, const EmitterHit& hit) const {
        return glm::dot(-direction, hit.geometricNormal) > 0 ? radiance : glm::vec3(0);
    }
    float pdfHit(const glm::vec3& p, const EmitterHit&, float select) const {
        const glm::vec3 toCentre = centre - p;
        const float d2 = glm::dot(toCentre, toCentre), r2 = radius * radius;
        if (d2 <= r2) return 0;
        return select / (2 * kPi * oneMinusCosCone(r2, d2));
    }
};

/// A unit direction uniform in the cone about \p axis with 1 - cos(half-angle) = \p cone: how a distant
/// disc (a sky's sun, a directional light with an angle) is light-sampled, density 1 / (2 pi cone).
inline glm::vec3 distantConeDirection(const glm::dvec3& axis, float cone, glm::vec2 u) {
    return glm::normalize(Frame(glm::vec3(axis)).toWorld(uniformCone(u, cone)));
}

/// A disc infinitely far away (a directional light with an angle): uniform radiance over the cone of
/// directions within its angular radius of `direction`, sampled uniformly in that cone. Never hit by a
/// ray as a surface: the light set adds it to the rays that leave the scene inside its cone.
struct DistantDisc {
    glm::dvec3 direction{0, 1, 0};  ///< unit, towards the disc's centre
    glm::vec3 radiance{0};
    double cosRadius = 1;  ///< of the angular radius
    float cone = 0;        ///< 1 - cosRadius, computed without cancellation; 0: no disc

    /// Whether unit \p d (a float direction, normalised again in double so that its length's rounding,
    /// 1e-7, does not move the rim of a cone whose 1 - cos is as small) points into the disc.
    bool contains(const glm::vec3& d) const { return glm::dot(glm::normalize(glm::dvec3(d)), direction) >= cosRadius; }
    /// Solid-angle density of sample() choosing \p d, selection \p select included.
    float pdf(const glm::vec3& d, float select) const { return contains(d) ? select / (2 * kPi * cone) : 0; }
    /// What a ray leaving the scene along \p d receives from the disc.
    glm::vec3 emitted(const glm::vec3& d) const { return contains(d) ? radiance : glm::vec3(0); }
    bool sample(glm::vec2 u, float select, LightSample& out) const {
        out.wi = distantConeDirection(direction, cone, u);
        out.distance = kInfinity;
        out.radiance = radiance;
        out.pdf = select / (2 * kPi * cone);
        out.delta = false;
        // A direction the cone's float rounding puts just outside it brings nothing, as a ray along it would
        return contains(out.wi);
    }
};

/// Half-angles (radians) below this are the delta light: float directions cannot resolve a smaller
/// disc (0.01 degrees across).
constexpr double kMinDiscRadius = 0.005 * pi<double> / 180;

/// The disc a directional light of irradiance \p irradiance (on a surface facing it) is with angular
/// radius \p radius: radiance irradiance / (pi sin^2 radius), since a cone of half-angle a lights a
/// surface facing its axis with pi sin^2 a times its radiance. No disc (cone 0) below kMinDiscRadius.
inline DistantDisc distantDisc(const glm::dvec3& towards, const glm::dvec3& irradiance, double radius) {
    if (!(radius >= kMinDiscRadius)) return {};
    const double s = std::sin(radius), h = std::sin(radius / 2);
    return DistantDisc{towards, glm::vec3(irradiance / (pi<double> * s * s)), std::cos(radius), float(2 * h * h)};
}

/// A point-like light kind that can have a size (point, spot: `radius`) says so with `bool sized() const`:
/// true when its radius is above 0 at some time. Such a light is then rendered as a shape too (its
/// kUnitShape through worldFromUnit), hidden at the frames where its radius is 0.
template <typename K, typename = void>
struct IsSizable : std::false_type {};
template <typename K>
struct IsSizable<K, std::void_t<decltype(std::declval<const K&>().sized())>> : std::true_type {};

/// Whether a light of this kind is rendered as a shape that rays hit: area kinds always, sizable kinds
/// when sized.
template <typename K>
bool hasShape(const K& kind) {
    if constexpr (K::kArea) return true;
    else if constexpr (IsSizable<K>::value) return kind.sized();
    else return false;
}

/// A sizable light's radius at one frame (a state's `radius`, 0 for the kinds that have none): above 0,
/// the light is its shape's emitter at that frame, not a delta light.
template <typename S>
auto frameRadius(const S& state, int) -> decltype(double(state.radius)) { return state.radius; }
template <typename S>
double frameRadius(const S&, long) { return 0; }

/// Radii below this are a point (a sphere so small would be hidden as degenerate).
constexpr double kMinLightRadius = 1e-6;

/// The radius of a sizable light at one frame, from its channel's value: 0 below kMinLightRadius.
inline double pointLikeRadius(double radius) { return radius >= kMinLightRadius ? radius : 0.0; }

/// Where a sized point-like light is as a shape: the unit sphere, moved and scaled to the light.
inline glm::dmat4 sphereWorldFromUnit(const glm::dvec3& position, double radius) {
    return glm::scale(glm::translate(glm::dmat4(1.0), position), glm::dvec3(radius));
}

/// The emitter a point or spot light is with a radius r > 0: a sphere whose radiance, intensity /
/// (pi r^2), gives the point light's radiant intensity in every direction (pi r^2 is the area the
/// sphere shows from any side), so far away it lights like the point; sampled by the cone it
/// subtends and hit by rays. At radius 0 it is unused (the kind's delta light).
inline SphereEmitter sizedSphere(const glm::dvec3& position, const glm::dvec3& intensity, double radius) {
    if (!(radius > 0)) return {};
    return SphereEmitter{glm::vec3(position), glm::vec3(intensity / (pi<double> * radius * radius)), float(radius)};
}

}  // namespace keyray::lights
