#include <keyray/render/lights.hpp>

#include <keyray/core/error.hpp>
#include <keyray/io/image_file.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace keyray::render {
namespace {

using lights::kInfinity;
using lights::pointTowards;

/// The area scale of a linear map at a surface point with object-space normal n: dA_world / dA_object.
float areaJacobian(const Instance& instance, const glm::vec3& objectNormal) {
    return std::fabs(instance.determinant) * glm::length(instance.normalFromObject * objectNormal);
}

/// Whether an open surface of this material emits from both sides: the material's own choice where it
/// has one (pbr's double_sided), else yes.
template <typename S>
auto emitsBothSides(const S& state, int) -> decltype(state.emitsBothSides()) { return state.emitsBothSides(); }
template <typename S>
bool emitsBothSides(const S&, long) { return true; }

EmitterHit emitterHit(const SurfaceHit& hit) { return {hit.position, hit.geometricNormal, hit.objectNormal}; }

}  // namespace

LightSet::LightSet(const scene::FrameSnapshot& frame, const RenderScene& scene, const EnvironmentMap* map, const SceneTextures* textures,
                   scene::LightSamplerKind sampler)
    : scene_(scene), emitterOf_(scene.instances().size(), -1), environment_{frame.environment, map} {
    if (std::holds_alternative<environments::Map::State>(frame.environment) && !map)
        throw Error(ErrorKind::Internal, "a map environment without its texels (loadEnvironmentMap)");
    // Delta lights: sampled, never hit
    for (const scene::LightState& light : frame.lights)
        std::visit(
            [&](const auto& state) {
                using KindEmitter = typename lights::LightKinds::KindOf<std::decay_t<decltype(state)>>::Emitter;
                if constexpr (std::is_constructible_v<KindEmitter, decltype(state)>)
                    if (glm::dot(state.radiance, glm::dvec3(1)) > 0 && !(lights::frameRadius(state, 0) > 0))  // sized: its instance below
                        lights_.push_back(Entry{KindEmitter(state), -1});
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
            const bool bothSides = std::visit([](const auto& state) { return emitsBothSides(state, 0); }, material);
            if (textures && textures->textured(instance.object)) {
                ObjectEmitter object{glm::vec3(emitted), p.area(), !p.sphere && p.mesh.twoSided && bothSides, &instance, &p, textures, &material, {}};
                if (!p.sphere) {
                    object.powerCdf = textures->emitterPower(instance.object, [&] {
                        // Each triangle's power: its area times its mean emitted luminance, the texture
                        // read at the centroid with a footprint as wide as the triangle's UVs
                        std::vector<float> cdf;
                        const TriangleMesh& m = p.mesh;
                        float total = 0;
                        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
                            const unsigned* v = &m.indices[3 * t];
                            SurfaceHit centre{};
                            RenderScene::surfaceUv(m, unsigned(t), 1.0f / 3, 1.0f / 3, centre.uv);
                            centre.color = glm::vec4(1);
                            if (!m.attributes.colors.empty())
                                centre.color = (m.attributes.colors[v[0]] + m.attributes.colors[v[1]] + m.attributes.colors[v[2]]) / 3.0f;
                            UvDerivatives d;
                            if (!m.attributes.uv[0].empty()) {
                                const glm::vec2 a = m.attributes.uv[0][v[0]], b = m.attributes.uv[0][v[1]], c = m.attributes.uv[0][v[2]];
                                d.dudx = std::max({a.x, b.x, c.x}) - std::min({a.x, b.x, c.x});
                                d.dvdy = std::max({a.y, b.y, c.y}) - std::min({a.y, b.y, c.y});
                            }
                            scene::MaterialState local = material;
                            textures->apply(instance.object, centre, d, local);
                            const glm::dvec3 e = scene::emission(local);
                            const float areaT = p.areaCdf[t] - (t ? p.areaCdf[t - 1] : 0);
                            total += areaT * float(std::max(0.0, 0.2126 * e.r + 0.7152 * e.g + 0.0722 * e.b));
                            cdf.push_back(total);
                        }
                        return cdf;
                    });
                    if (object.powerCdf.empty() || !(object.powerCdf.back() > 0)) continue;  // black everywhere: no light
                }
                emitter.emplace(std::move(object));
                emitterOf_[i] = int(lights_.size());
                lights_.push_back(Entry{std::move(*emitter), int(i)});
                continue;
            }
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
                emitter.emplace(ObjectEmitter{glm::vec3(emitted), p.area(), !p.sphere && p.mesh.twoSided && bothSides, &instance, &p, nullptr, nullptr, {}});
            }
        }
        if (!emitter) continue;
        emitterOf_[i] = int(lights_.size());
        lights_.push_back(Entry{std::move(*emitter), int(i)});
    }
    hasEnvironment_ = std::visit([](const auto& state) { return state.emits(); }, environment_.environment);
    if (const auto* sky = std::get_if<environments::Sky::State>(&frame.environment); sky && hasEnvironment_) {
        // The sky by its table, for this frame's sun; the sun, when it shows, as a light of its own
        skyTable_ = std::make_unique<EnvironmentMap>(skyTable(*sky));
        environment_.map = skyTable_.get();
        if (glm::dot(sky->sunRadiance, glm::vec3(1)) > 0 && sky->sun.y > -std::sin(environments::Sky::kSunRadius))
            sun_ = SunEmitter{sky->sun, sky->sunRadiance, sky->cosSunRadius, sky->sunCone};
    }
    if (hasEnvironment_) lights_.push_back(Entry{environment_, -1});
    if (sun_) lights_.push_back(Entry{*sun_, -1});
    // Directional lights with an angle: also seen by the rays that leave the scene inside their discs
    for (const Entry& e : lights_)
        if (const auto* directional = std::get_if<lights::Directional::Emitter>(&e.emitter); directional && directional->disc.cone > 0)
            discs_.push_back(directional->disc);
    // How lights are chosen: `auto` samples them all while there are few
    sampler_ = sampler != scene::LightSamplerKind::Auto ? sampler
               : lights_.size() <= kSampleAllLimit    ? scene::LightSamplerKind::All
                                                      : scene::LightSamplerKind::Tree;
    if (sampler_ == scene::LightSamplerKind::Tree) {
        std::vector<std::optional<LightBounds>> bounds;
        bounds.reserve(lights_.size());
        for (const Entry& e : lights_) bounds.push_back(boundsOf(e));
        tree_ = LightTree(bounds);
    }
}

// --- What the light tree knows of each light: its box, cone of emission and power ---

namespace {

float largest(const glm::vec3& v) { return std::max({v.x, v.y, v.z, 0.0f}); }

/// A point (or a sized point's sphere of \p radius) that emits into every direction (pbrt-v4's PointLight::Bounds).
LightBounds pointBounds(const glm::vec3& position, float intensity, float radius) {
    return {position - glm::vec3(radius), position + glm::vec3(radius), {0, 0, 1}, -1, 0, 4 * kPi * intensity, false};
}

LightBounds sphereBounds(const lights::SphereEmitter& e) {
    return {e.centre - glm::vec3(e.radius), e.centre + glm::vec3(e.radius), {0, 0, 1}, -1, 0, largest(e.radiance) * 4 * kPi * e.radius * e.radius * kPi, false};
}

}  // namespace

std::optional<LightBounds> LightSet::boundsOf(const Entry& entry) const {
    using Bounds = std::optional<LightBounds>;
    return std::visit(
        scene::Overloaded{
            [](const lights::Point::Emitter& e) -> Bounds { return pointBounds(e.position, largest(e.radiance), e.sphere.radius); },
            [](const lights::Spot::Emitter& e) -> Bounds {
                // Full intensity inside the inner cone, falling off to the outer one (pbrt-v4's SpotLight::Bounds)
                LightBounds b = pointBounds(e.position, largest(e.radiance), e.sphere.radius);
                b.axis = e.direction;
                b.cosThetaO = e.cosInner;
                b.cosThetaE = std::cos(std::acos(std::clamp(e.cosOuter, -1.0f, 1.0f)) - std::acos(std::clamp(e.cosInner, -1.0f, 1.0f)));
                return b;
            },
            [](const lights::Directional::Emitter&) -> Bounds { return std::nullopt; },
            [](const lights::Quad::Emitter& e) -> Bounds {
                LightBounds b{e.position, e.position, e.direction, 1, 0, largest(e.radiance) * e.area * kPi, false};
                for (const float su : {-0.5f, 0.5f})
                    for (const float sv : {-0.5f, 0.5f}) {
                        b.lo = glm::min(b.lo, e.position + su * e.axisU + sv * e.axisV);
                        b.hi = glm::max(b.hi, e.position + su * e.axisU + sv * e.axisV);
                    }
                return b;
            },
            [](const lights::SphereEmitter& e) -> Bounds { return sphereBounds(e); },
            [](const ObjectEmitter& e) -> Bounds {
                // The world box of the object's box; a flat mesh (a window, a panel) emits about its one
                // normal, anything else into every direction
                const Prototype& proto = *e.prototype;
                glm::vec3 lo(-proto.radius), hi(proto.radius);
                glm::vec3 normal(0);
                bool flat = !proto.sphere;
                if (!proto.sphere) {
                    lo = glm::vec3(std::numeric_limits<float>::infinity());
                    hi = -lo;
                    for (const glm::vec3& v : proto.mesh.positions) {
                        lo = glm::min(lo, v);
                        hi = glm::max(hi, v);
                    }
                    const TriangleMesh& m = proto.mesh;
                    for (std::size_t t = 0; t < m.triangleCount() && flat; ++t) {
                        const glm::vec3 a = m.positions[m.indices[3 * t]];
                        const glm::vec3 c = glm::cross(m.positions[m.indices[3 * t + 1]] - a, m.positions[m.indices[3 * t + 2]] - a);
                        if (!(glm::dot(c, c) > 0)) continue;
                        const glm::vec3 n = glm::normalize(c);
                        if (normal == glm::vec3(0)) normal = n;
                        flat = glm::dot(n, normal) > 1 - 1e-5f;
                    }
                    if (!(lo.x <= hi.x)) return LightBounds{};  // no vertices: no power
                }
                LightBounds b{glm::vec3(std::numeric_limits<float>::infinity()), glm::vec3(-std::numeric_limits<float>::infinity()), {0, 0, 1}, -1, 0, 0, false};
                for (int corner = 0; corner < 8; ++corner) {
                    const glm::vec3 v(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
                    const glm::vec3 w(e.instance->worldFromObject * glm::vec4(v, 1));
                    b.lo = glm::min(b.lo, w);
                    b.hi = glm::max(b.hi, w);
                }
                if (flat && normal != glm::vec3(0)) {
                    b.axis = glm::normalize(e.instance->normalFromObject * normal);
                    b.cosThetaO = 1;
                    b.twoSided = e.twoSided;
                }
                // Power: the emitted luminance (by power when textured) over the world area, roughly
                const float areaScale = std::pow(std::fabs(e.instance->determinant), 2.0f / 3);
                const float emitted = e.powerCdf.empty() ? largest(e.radiance) * e.area : e.powerCdf.back();
                b.phi = emitted * areaScale * kPi * (e.twoSided ? 2 : 1);
                return b;
            },
            [](const EnvironmentEmitter&) -> Bounds { return std::nullopt; },
            [](const SunEmitter&) -> Bounds { return std::nullopt; },
        },
        entry.emitter);
}

float LightSet::infiniteSelection() const {
    // The tree chooses infinite lights beside it, alike from every point; the others as any light
    return sampler_ == scene::LightSamplerKind::Tree ? tree_.infinitePmf() : selection(glm::vec3(0), glm::vec3(0), 0);
}

std::optional<SelectedLight> LightSet::pick(const glm::vec3& p, const glm::vec3& selectNormal, float u) const {
    if (lights_.empty()) return std::nullopt;
    if (sampler_ == scene::LightSamplerKind::Tree) return tree_.sample(p, selectNormal, u);
    return SelectedLight{std::min(lights_.size() - 1, std::size_t(u * float(lights_.size()))), selection(p, selectNormal, 0)};
}

float LightSet::selection(const glm::vec3& p, const glm::vec3& selectNormal, std::size_t index) const {
    switch (sampler_) {
        case scene::LightSamplerKind::Tree: return tree_.pmf(p, selectNormal, index);
        case scene::LightSamplerKind::Uniform: return 1.0f / float(lights_.size());
        case scene::LightSamplerKind::All:
        case scene::LightSamplerKind::Auto: break;
    }
    return 1;
}

glm::vec3 LightSet::environment(const glm::vec3& d) const {
    glm::vec3 l = environment_.radiance(d);
    for (const lights::DistantDisc& disc : discs_) l += disc.emitted(d);
    return l;
}

glm::vec3 LightSet::background(const glm::vec3& d) const {
    if (const auto* map = std::get_if<environments::Map::State>(&environment_.environment); map && !map->backgroundIsMap)
        return map->backgroundColor;
    return environment_.radiance(d);
}

float LightSet::pdfEnvironment(const glm::vec3& direction, const glm::vec3& n) const {
    if (!hasEnvironment_) return 0;
    return environment_.pdf(direction, n, infiniteSelection()) + (sun_ ? sun_->pdf(direction, infiniteSelection()) : 0);
}

float LightSet::pdfDistant(const glm::vec3& direction) const {
    float pdf = 0;
    for (const lights::DistantDisc& disc : discs_) pdf += disc.pdf(direction, infiniteSelection());
    return pdf;
}

glm::vec3 LightSet::environmentWeighted(const glm::vec3& direction, float bsdfPdf, const glm::vec3& n, float& weight) const {
    glm::vec3 l = environmentAloneWeighted(direction, bsdfPdf, n, weight);
    if (discs_.empty()) return l;
    // Each disc weighted against its own density: the environment's weight goes into its radiance
    l *= weight;
    weight = 1;
    for (const lights::DistantDisc& disc : discs_) l += disc.emitted(direction) * powerHeuristic(bsdfPdf, disc.pdf(direction, infiniteSelection()));
    return l;
}

glm::vec3 LightSet::environmentAloneWeighted(const glm::vec3& direction, float bsdfPdf, const glm::vec3& n, float& weight) const {
    weight = 1;
    if (!hasEnvironment_) return environment_.radiance(direction);  // nothing to weigh against
    if (!std::holds_alternative<environments::Sky::State>(environment_.environment)) {
        weight = powerHeuristic(bsdfPdf, pdfEnvironment(direction, n));
        return environment_.radiance(direction);
    }
    glm::vec3 l = environment_.sampledRadiance(direction) * powerHeuristic(bsdfPdf, environment_.pdf(direction, n, infiniteSelection()));
    if (sun_ && sun_->contains(direction) && direction.y >= 0) l += sun_->radiance * powerHeuristic(bsdfPdf, sun_->pdf(direction, infiniteSelection()));
    return l;
}

bool LightSet::sample(std::size_t index, float select, const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const {
    const Entry& e = lights_[index];
    out.instance = e.instance;
    out.primitive = -1;
    return std::visit([&](const auto& emitter) { return emitter.sample(p, n, u, select, out); }, e.emitter);
}

glm::vec3 LightSet::emitted(const SurfaceHit& hit, const glm::vec3& direction) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return glm::vec3(0);
    const EmitterHit h = emitterHit(hit);
    const Emitter& e = lights_[std::size_t(index)].emitter;
    if (const auto* object = std::get_if<ObjectEmitter>(&e); object && object->material) {
        if (!(glm::dot(-direction, hit.geometricNormal) > 0 || object->twoSided)) return glm::vec3(0);
        return object->radianceAt(hit.uv, hit.color);
    }
    return std::visit([&](const auto& emitter) { return emitter.emitted(direction, h); }, e);
}

float LightSet::pdfHit(const glm::vec3& p, const glm::vec3& selectNormal, const SurfaceHit& hit) const {
    const int index = emitterOf_[hit.instance];
    if (index < 0) return 0;
    const EmitterHit h = emitterHit(hit);
    const float select = selection(p, selectNormal, std::size_t(index));
    if (!(select > 0)) return 0;
    const Emitter& e = lights_[std::size_t(index)].emitter;
    if (const auto* object = std::get_if<ObjectEmitter>(&e); object && !object->powerCdf.empty()) {
        // By power: the density of this hit's own triangle
        const glm::vec3 d = hit.position - p;
        const float d2 = glm::dot(d, d);
        const float cosLight = std::fabs(glm::dot(d, hit.geometricNormal)) / std::sqrt(d2);
        if (cosLight <= 0) return 0;
        return select * object->objectAreaDensity(hit.primitive) / areaJacobian(*object->instance, hit.objectNormal) * d2 / cosLight;
    }
    return std::visit([&](const auto& emitter) { return emitter.pdfHit(p, h, select); }, e);
}

glm::vec3 LightSet::ObjectEmitter::radianceAt(const glm::vec2 uv[2], const glm::vec4& color) const {
    if (!material) return radiance;
    SurfaceHit point{};
    point.uv[0] = uv[0];
    point.uv[1] = uv[1];
    point.color = color;
    scene::MaterialState local = *material;
    textures->apply(instance->object, point, {}, local);
    return glm::vec3(scene::emission(local));
}

float LightSet::ObjectEmitter::objectAreaDensity(std::size_t t) const {
    if (powerCdf.empty() || prototype->sphere) return 1 / area;
    const float power = powerCdf[t] - (t ? powerCdf[t - 1] : 0);
    const float areaT = prototype->areaCdf[t] - (t ? prototype->areaCdf[t - 1] : 0);
    return areaT > 0 ? power / (powerCdf.back() * areaT) : 0;
}

// --- The emitters that are not light kinds ---

glm::vec3 LightSet::EnvironmentEmitter::radiance(const glm::vec3& d) const {
    return std::visit(
        scene::Overloaded{[&](const environments::Map::State& state) { return state.radiance(d, map->image); },
                          [&](const auto& state) { return state.radiance(d); }},
        environment);
}

float LightSet::EnvironmentEmitter::pdf(const glm::vec3& direction, const glm::vec3& n, float select) const {
    if (std::holds_alternative<environments::Sky::State>(environment)) return select * map->pdf(environments::latLongOf(direction));
    if (const auto* state = std::get_if<environments::Map::State>(&environment)) {
        if (state->sampling == environments::MapSampling::Uniform) return select / (4 * kPi);
        return select * map->pdf(state->uvOf(direction));
    }
    return std::max(0.0f, glm::dot(direction, n)) / kPi * select;
}

bool LightSet::EnvironmentEmitter::sample(const glm::vec3& /*p*/, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const {
    const auto* state = std::get_if<environments::Map::State>(&environment);
    if (std::holds_alternative<environments::Sky::State>(environment)) {
        float pdfUv, sinTheta;
        out.wi = environments::directionOfLatLong(map->distribution.sample(u, pdfUv), sinTheta);
        if (!(sinTheta > 0)) return false;
        out.pdf = select * pdfUv / (2 * kPi * kPi * sinTheta);
    } else if (state && state->sampling == environments::MapSampling::Importance) {
        float pdfUv, sinTheta;
        const glm::vec2 uv = map->distribution.sample(u, pdfUv);
        out.wi = state->directionOf(uv, sinTheta);
        if (!(sinTheta > 0)) return false;
        out.pdf = select * pdfUv / (2 * kPi * kPi * sinTheta);
    } else if (state) {
        out.wi = uniformSphere(u);
        out.pdf = select / (4 * kPi);
    } else {
        const Frame frame(n);
        out.wi = frame.toWorld(cosineHemisphere(u));
        out.pdf = std::max(0.0f, glm::dot(out.wi, n)) / kPi * select;
    }
    out.distance = kInfinity;
    out.radiance = sampledRadiance(out.wi);
    out.delta = false;
    return out.pdf > 0 && std::isfinite(out.pdf);
}

glm::vec3 LightSet::EnvironmentEmitter::sampledRadiance(const glm::vec3& d) const {
    if (const auto* sky = std::get_if<environments::Sky::State>(&environment)) return sky->skyRadiance(d);
    return radiance(d);
}

bool LightSet::SunEmitter::sample(const glm::vec3& /*p*/, const glm::vec3& /*n*/, glm::vec2 u, float select, LightSample& out) const {
    out.wi = lights::distantConeDirection(direction, cone, u);
    out.distance = kInfinity;
    // A direction the cone's float rounding puts just outside it, or below the horizon, brings nothing
    out.radiance = contains(out.wi) && out.wi.y >= 0 ? radiance : glm::vec3(0);
    out.pdf = select / (2 * kPi * cone);
    out.delta = false;
    return out.radiance != glm::vec3(0);
}

// --- Environment maps ---

EnvironmentMap::EnvironmentMap(environments::LatLongImage texels) : image(std::move(texels)) {
    const int w = image.width, h = image.height;
    for (float& c : image.rgb) {
        if (!std::isfinite(c)) {
            ++nonFiniteTexels;
        } else if (c < 0) {
            ++negativeTexels;
            mostNegative = std::min(mostNegative, c);
        } else {
            continue;
        }
        c = 0;
    }
    // Luminance per texel, then per cell (a texel, or a block of texels in maps over 2048 x 1024) the
    // mean of the bilinear lookup over the cell: the block's texels and, with weight 1/8 per axis, the
    // texels around it (so the density is never 0 where a lookup is not), half of the block's edge
    // texels' weight going to them; separable, along x and then along y
    const auto luminance = [&](std::size_t i) { return 0.2126f * image.rgb[3 * i] + 0.7152f * image.rgb[3 * i + 1] + 0.0722f * image.rgb[3 * i + 2]; };
    const int bx = (w + kMaxDistributionWidth - 1) / kMaxDistributionWidth, by = (h + kMaxDistributionWidth / 2 - 1) / (kMaxDistributionWidth / 2);
    const int cw = (w + bx - 1) / bx, ch = (h + by - 1) / by;
    const auto footprint = [](int cell, int block, int size, auto&& add) {
        const int first = cell * block, last = std::min(size, first + block) - 1;
        const double count = double(last - first + 1);
        add(first - 1, 0.125 / count);
        for (int t = first; t <= last; ++t) add(t, ((t == first) + (t == last) ? 1 - 0.125 * ((t == first) + (t == last)) : 1.0) / count);
        add(last + 1, 0.125 / count);
    };
    std::vector<double> rows(std::size_t(cw) * std::size_t(h), 0.0);
    for (int y = 0; y < h; ++y)
        for (int cx = 0; cx < cw; ++cx)
            footprint(cx, bx, w, [&](int x, double weight) {
                rows[std::size_t(y) * std::size_t(cw) + std::size_t(cx)] += weight * double(luminance(std::size_t(y) * std::size_t(w) + std::size_t((x % w + w) % w)));
            });
    std::vector<float> cells(std::size_t(cw) * std::size_t(ch));
    for (int cy = 0; cy < ch; ++cy) {
        const float sinTheta = std::sin((float(cy) + 0.5f) / float(ch) * kPi);
        for (int cx = 0; cx < cw; ++cx) {
            double sum = 0;
            footprint(cy, by, h, [&](int y, double weight) { sum += weight * rows[std::size_t(std::clamp(y, 0, h - 1)) * std::size_t(cw) + std::size_t(cx)]; });
            cells[std::size_t(cy) * std::size_t(cw) + std::size_t(cx)] = float(sum) * sinTheta;
        }
    }
    // MIS compensation (Karlik et al. 2019): the luminance less its mean over the sphere, so that light
    // samples go where the map is brighter than average and BSDF samples (which every vertex that
    // samples lights also takes, and which reach every direction its BSDF reflects into) carry the
    // rest. A map without contrast (all cells at the mean) keeps the plain distribution
    double weighted = 0, solidAngle = 0;
    for (int cy = 0; cy < ch; ++cy) {
        const double sinTheta = std::sin((cy + 0.5) / ch * pi<double>);
        for (int cx = 0; cx < cw; ++cx) weighted += double(cells[std::size_t(cy) * std::size_t(cw) + std::size_t(cx)]);
        solidAngle += sinTheta * cw;
    }
    const double mean = weighted / solidAngle;
    std::vector<float> lessMean(cells.size());
    double kept = 0;
    for (int cy = 0; cy < ch; ++cy) {
        const double sinTheta = std::sin((cy + 0.5) / ch * pi<double>);
        for (int cx = 0; cx < cw; ++cx) {
            const std::size_t i = std::size_t(cy) * std::size_t(cw) + std::size_t(cx);
            lessMean[i] = float(std::max(0.0, double(cells[i]) - mean * sinTheta));
            kept += double(lessMean[i]);
        }
    }
    compensated = kept > 1e-6 * weighted;
    distribution = Distribution2D(compensated ? lessMean.data() : cells.data(), std::size_t(cw), std::size_t(ch));
}

std::string EnvironmentMap::warning(const std::string& file) const {
    std::string out;
    const auto values = [](std::size_t n) { return std::to_string(n) + (n == 1 ? " texel value is " : " texel values are "); };
    if (nonFiniteTexels > 0) out += file + ": " + values(nonFiniteTexels) + "NaN or infinite; read as 0";
    if (mostNegative < -0.01f) {
        char lowest[32];
        std::snprintf(lowest, sizeof lowest, "%g", double(mostNegative));
        out += (out.empty() ? "" : "; ") + file + ": " + values(negativeTexels) + "negative (down to " + lowest + "); read as 0";
    }
    return out;
}

float EnvironmentMap::pdf(glm::vec2 uv) const {
    const float sinTheta = std::sin(uv.y * kPi);
    return sinTheta > 0 ? distribution.pdf(uv) / (2 * kPi * kPi * sinTheta) : 0;
}

EnvironmentMap skyTable(const environments::Sky::State& sky) {
    environments::LatLongImage table{kSkyTableWidth, kSkyTableWidth / 2, {}};
    table.rgb.reserve(std::size_t(table.width) * std::size_t(table.height) * 3);
    for (int y = 0; y < table.height; ++y)
        for (int x = 0; x < table.width; ++x) {
            float sinTheta;
            const glm::vec3 d = environments::directionOfLatLong({(float(x) + 0.5f) / float(table.width), (float(y) + 0.5f) / float(table.height)}, sinTheta);
            const glm::vec3 l = sky.skyRadiance(d);
            table.rgb.insert(table.rgb.end(), {l.x, l.y, l.z});
        }
    return EnvironmentMap(std::move(table));
}

std::shared_ptr<const EnvironmentMap> loadEnvironmentMap(const scene::SceneDesc& scene) {
    const auto* kind = std::get_if<environments::Map>(&scene.environment.kind);
    if (!kind) return nullptr;
    io::FloatImage file = io::readFloatRgb(kind->file);
    return std::make_shared<const EnvironmentMap>(environments::LatLongImage{file.width, file.height, std::move(file.rgb)});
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
        // Reuse u.x to choose the triangle (by area, or by power when the emission is textured), then
        // stretch it back to [0, 1)
        const std::vector<float>& cdf = powerCdf.empty() ? proto.areaCdf : powerCdf;
        const float target = u.x * cdf.back();
        const auto it = std::upper_bound(cdf.begin(), cdf.end(), target);
        const std::size_t t = std::min(std::size_t(it - cdf.begin()), cdf.size() - 1);
        const float lo = t ? cdf[t - 1] : 0, hi = cdf[t];
        const float ux = hi > lo ? std::clamp((target - lo) / (hi - lo), 0.0f, 0.99999994f) : 0.5f;
        const glm::vec2 b = uniformTriangle({ux, u.y});
        const TriangleMesh& m = proto.mesh;
        const glm::vec3 a = m.positions[m.indices[3 * t]], v1 = m.positions[m.indices[3 * t + 1]], v2 = m.positions[m.indices[3 * t + 2]];
        objectPoint = (1 - b.x - b.y) * a + b.x * v1 + b.y * v2;
        objectNormal = glm::normalize(glm::cross(v1 - a, v2 - a));
        out.primitive = int(t);  // a mesh may hide its own triangles
        if (material) {
            glm::vec2 uv[2];
            RenderScene::surfaceUv(m, unsigned(t), b.x, b.y, uv);
            glm::vec4 color(1);
            if (!m.attributes.colors.empty())
                color = (1 - b.x - b.y) * m.attributes.colors[m.indices[3 * t]] + b.x * m.attributes.colors[m.indices[3 * t + 1]] +
                        b.y * m.attributes.colors[m.indices[3 * t + 2]];
            out.radiance = radianceAt(uv, color);
        }
    }
    pointTowards(p, glm::vec3(instance->worldFromObject * glm::vec4(objectPoint, 1)), out);
    const glm::vec3 worldNormal = glm::normalize(instance->normalFromObject * objectNormal);
    float cosLight = glm::dot(-out.wi, worldNormal);
    if (twoSided) cosLight = std::fabs(cosLight);
    if (cosLight <= 0 || out.distance <= 0) return false;
    const float pdfArea = powerCdf.empty() ? 1 / (area * areaJacobian(*instance, objectNormal))
                                           : objectAreaDensity(std::size_t(out.primitive)) / areaJacobian(*instance, objectNormal);
    if (!material) {
        out.radiance = radiance;
    } else if (proto.sphere) {
        glm::vec2 uv[2] = {sphereUv(objectNormal), glm::vec2(0)};
        out.radiance = radianceAt(uv, glm::vec4(1));
    }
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
