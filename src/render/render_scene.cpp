#include <keyray/render/render_scene.hpp>

#include <keyray/core/error.hpp>
#include <keyray/render/texturing.hpp>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

namespace keyray::render {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

scene::ShapeDesc unitQuad() {
    shapes::Quad quad;
    quad.size = glm::dvec3(1);
    return scene::ShapeDesc{quad};
}

scene::ShapeDesc unitSphere() {
    shapes::Sphere sphere;
    sphere.radius = 1;
    return scene::ShapeDesc{sphere};
}

/// A ray from origin along direction for t in (0, tfar), with no hit yet
RTCRayHit rayHit(const glm::vec3& origin, const glm::vec3& direction, float tfar) {
    RTCRayHit rh;
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = direction.x;
    rh.ray.dir_y = direction.y;
    rh.ray.dir_z = direction.z;
    rh.ray.tnear = 0;
    rh.ray.tfar = tfar;
    rh.ray.time = 0;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// The unit shape an area light kind is rendered as (see the kind's kUnitShape), or nullopt.
std::optional<scene::ShapeDesc> areaLightShape(const scene::LightDesc& light) {
    return std::visit(
        [](const auto& kind) -> std::optional<scene::ShapeDesc> {
            using K = std::decay_t<decltype(kind)>;
            if constexpr (K::kArea) {
                static_assert(K::kUnitShape == "quad" || K::kUnitShape == "sphere", "an area light is a unit quad or sphere");
                return K::kUnitShape == "sphere" ? unitSphere() : unitQuad();
            } else {
                return std::nullopt;
            }
        },
        light.kind);
}

}  // namespace

// --- EmbreeDevice ---

EmbreeDevice::EmbreeDevice(const std::string& config) : device_(rtcNewDevice(config.empty() ? nullptr : config.c_str())) {
    if (!device_) throw Error(ErrorKind::Internal, "Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(device_, &EmbreeDevice::onError, this);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::onError(void* self, RTCError code, const char* message) {
    auto* device = static_cast<EmbreeDevice*>(self);
    std::lock_guard<std::mutex> lock(device->mutex_);
    if (device->error_.empty()) device->error_ = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}

void EmbreeDevice::check(const char* what) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) return;
    const std::string message = std::string(what) + ": " + error_;
    error_.clear();
    throw Error(ErrorKind::Internal, message);
}

// --- RenderScene ---

glm::dmat4 areaLightTransform(const scene::LightState& light) {
    return std::visit(
        [](const auto& state) {
            using K = lights::LightKinds::KindOf<std::decay_t<decltype(state)>>;
            if constexpr (K::kArea) return K::worldFromUnit(state);
            else return glm::dmat4(1.0);
        },
        light);
}

int RenderScene::addPrototype(const scene::ShapeDesc& shape, const scene::Deformer* deformer) {
    for (std::size_t i = 0; i < shapes_.size(); ++i)
        if (shapes_[i] == shape && prototypeDeformers_[i] == deformer) return int(i);
    Prototype p = makePrototype(shape);
    if (!p.sphere) generateTangents(p.mesh);  // meshes with UVs and no file tangents, for normal maps
    RTCScene scene = rtcNewScene(device_.get());
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    if (deformer) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC);
    RTCGeometry geometry;
    if (p.sphere) {
        geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto* point = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
        point[0] = point[1] = point[2] = 0;
        point[3] = p.radius;
    } else {
        geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
        const TriangleMesh& m = p.mesh;
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), m.positions.size()));
        for (std::size_t i = 0; i < m.positions.size(); ++i)
            for (int c = 0; c < 3; ++c) vertices[3 * i + std::size_t(c)] = m.positions[i][c];
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(unsigned), m.triangleCount()));
        std::copy(m.indices.begin(), m.indices.end(), indices);
    }
    if (deformer) rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_REFIT);  // same triangles every frame: refit
    if (alphaFilters_ && !p.sphere) {
        rtcSetGeometryUserData(geometry, this);
        rtcSetGeometryIntersectFilterFunction(geometry, &RenderScene::alphaFilter);
        rtcSetGeometryOccludedFilterFunction(geometry, &RenderScene::alphaFilter);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    device_.check("building a shape");
    shapes_.push_back(shape);
    prototypeDeformers_.push_back(deformer);
    if (deformer) {
        // filePrototype keeps the base mesh's vertices where it has normals, else one vertex per corner
        DeformingPrototype d;
        d.prototype = int(prototypes_.size());
        d.deformer = deformer;
        d.flat = deformer->base->normals.size() != deformer->base->positions.size();
        if (d.flat) d.baseVertex = deformer->base->indices;
        else for (unsigned v = 0; v < deformer->base->positions.size(); ++v) d.baseVertex.push_back(v);
        if (d.baseVertex.size() != p.mesh.positions.size()) throw Error(ErrorKind::Internal, "a deforming mesh's prototype does not match its base mesh");
        deforming_.push_back(std::move(d));
    }
    prototypes_.push_back(std::move(p));
    prototypeScenes_.push_back(scene);
    return int(prototypes_.size() - 1);
}

RenderScene::RenderScene(const scene::SceneDesc& scene, EmbreeDevice& device) : device_(device) {
    const auto start = std::chrono::steady_clock::now();
    for (const scene::ObjectDesc& object : scene.objects)
        if (object.material.textures.alpha.mode != scene::AlphaMode::Opaque) alphaFilters_ = true;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (scene.objects[i].shape.isEmpty()) continue;  // a transform only
        Instance instance;
        instance.object = int(i);
        instance.prototype = addPrototype(scene.objects[i].shape, scene.objects[i].deformer.get());
        for (DeformingPrototype& d : deforming_)
            if (d.prototype == instance.prototype && d.object < 0) d.object = int(i);
        instances_.push_back(instance);
    }
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const std::optional<scene::ShapeDesc> shape = areaLightShape(scene.lights[i]);
        if (!shape) continue;
        Instance instance;
        instance.areaLight = int(i);
        instance.prototype = addPrototype(*shape);
        instances_.push_back(instance);
    }
    buildSeconds_ = secondsSince(start);

    top_ = rtcNewScene(device_.get());
    rtcSetSceneFlags(top_, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);
    for (std::size_t i = 0; i < instances_.size(); ++i) {
        RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(geometry, prototypeScenes_[std::size_t(instances_[i].prototype)]);
        rtcAttachGeometryByID(top_, geometry, unsigned(i));
        instanceGeometries_.push_back(geometry);
    }
    lastTransforms_.assign(instances_.size(), glm::dmat4(0.0));
    device_.check("building the top-level scene");
}

RenderScene::~RenderScene() {
    for (RTCGeometry g : instanceGeometries_) rtcReleaseGeometry(g);
    if (top_) rtcReleaseScene(top_);
    for (RTCScene s : prototypeScenes_) rtcReleaseScene(s);
}

void RenderScene::setTransform(std::size_t index, const glm::dmat4& worldFromObject) {
    Instance& instance = instances_[index];
    instance.worldFromObject = glm::mat4(worldFromObject);
    instance.objectFromWorld = glm::mat4(glm::inverse(worldFromObject));
    const glm::dmat3 linear(worldFromObject);
    instance.normalFromObject = glm::mat3(glm::inverseTranspose(linear));
    instance.determinant = float(glm::determinant(linear));
    rtcSetGeometryTransform(instanceGeometries_[index], 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &instance.worldFromObject[0][0]);
}

UpdateStats RenderScene::update(const scene::FrameSnapshot& frame) {
    UpdateStats stats;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < instances_.size(); ++i) {
        Instance& instance = instances_[i];
        glm::dmat4 transform;
        bool visible;
        if (instance.object >= 0) {
            const scene::ObjectState& object = frame.objects[std::size_t(instance.object)];
            transform = object.worldFromObject;
            visible = object.visible;
        } else {
            const scene::LightState& light = frame.lights[std::size_t(instance.areaLight)];
            transform = areaLightTransform(light);
            visible = std::visit([](const auto& state) { return glm::dot(state.radiance, glm::dvec3(1)) > 0; }, light);
        }
        // A degenerate transform would make Embree's BVH (and our inverse) meaningless: hide it
        if (!(std::fabs(glm::determinant(glm::dmat3(transform))) > 1e-30)) visible = false;
        const bool moved = visible && transform != lastTransforms_[i];
        const bool toggled = visible != instance.visible || !committed_;
        if (moved) {
            setTransform(i, transform);
            lastTransforms_[i] = transform;
        }
        if (toggled) {
            if (visible) rtcEnableGeometry(instanceGeometries_[i]);
            else rtcDisableGeometry(instanceGeometries_[i]);
            instance.visible = visible;
        }
        if (moved || toggled) {
            rtcCommitGeometry(instanceGeometries_[i]);
            ++stats.changed;
        }
    }
    stats.updateSeconds = secondsSince(start);
    updateDeformed(frame, stats);
    const auto commit = std::chrono::steady_clock::now();
    rtcCommitScene(top_);
    stats.commitSeconds = secondsSince(commit);
    committed_ = true;
    device_.check("updating the scene");
    return stats;
}

void RenderScene::updateDeformed(const scene::FrameSnapshot& frame, UpdateStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    for (DeformingPrototype& d : deforming_) {
        if (d.object < 0 || std::size_t(d.object) >= frame.objects.size()) continue;
        const std::shared_ptr<const scene::DeformedMesh>& deformed = frame.objects[std::size_t(d.object)].deformed;
        if (!deformed || deformed == d.last) continue;
        if (deformed->positions.size() != d.deformer->base->positions.size())
            throw Error(ErrorKind::Internal, "a deformed mesh does not match its base mesh");
        for (const glm::vec3& p : deformed->positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw Error(ErrorKind::Data, "objects[" + std::to_string(d.object) + "]: a deformed vertex is not finite at frame " + std::to_string(frame.frame));
        // Our copy (for shading) first, then Embree's buffer from it
        Prototype& p = prototypes_[std::size_t(d.prototype)];
        TriangleMesh& m = p.mesh;
        for (std::size_t v = 0; v < d.baseVertex.size(); ++v) m.positions[v] = deformed->positions[d.baseVertex[v]];
        if (d.flat) {
            for (std::size_t t = 0; t < m.triangleCount(); ++t) {
                const glm::vec3 a = m.positions[3 * t], b = m.positions[3 * t + 1], c = m.positions[3 * t + 2];
                const glm::vec3 cross = glm::cross(b - a, c - a);
                const float length = glm::length(cross);
                if (length > 0) m.normals[3 * t] = m.normals[3 * t + 1] = m.normals[3 * t + 2] = cross / length;
            }
        } else {
            m.normals = deformed->normals;
            if (deformed->tangents.size() == m.attributes.tangents.size()) m.attributes.tangents = deformed->tangents;
        }
        computeAreas(p);
        RTCScene scene = prototypeScenes_[std::size_t(d.prototype)];
        RTCGeometry geometry = rtcGetGeometry(scene, 0);
        auto* vertices = static_cast<float*>(rtcGetGeometryBufferData(geometry, RTC_BUFFER_TYPE_VERTEX, 0));
        for (std::size_t v = 0; v < m.positions.size(); ++v)
            for (int c = 0; c < 3; ++c) vertices[3 * v + std::size_t(c)] = m.positions[v][c];
        rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(geometry);
        rtcCommitScene(scene);
        // The instances of a refitted scene have new bounds
        for (std::size_t i = 0; i < instances_.size(); ++i)
            if (instances_[i].prototype == d.prototype) rtcCommitGeometry(instanceGeometries_[i]);
        d.last = deformed;
        ++stats.deformed;
    }
    stats.deformSeconds = secondsSince(start);
    device_.check("refitting a deforming mesh");
}

bool RenderScene::intersect(const glm::vec3& origin, const glm::vec3& direction, float tfar, SurfaceHit& hit, bool coherent) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit rh = rayHit(origin, direction, tfar);
    rtcIntersect1(top_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

    completeHit(origin, direction, rh.ray.tfar, rh.hit.instID[0], rh.hit.primID, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z},
                rh.hit.u, rh.hit.v, hit);
    return true;
}

void RenderScene::intersect8(const glm::vec3 origins[8], const glm::vec3 directions[8], const int valid[8], SurfaceHit hits[8],
                             bool found[8]) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(32) RTCRayHit8 rh;
    alignas(32) int mask[8];
    for (int k = 0; k < 8; ++k) {
        mask[k] = valid[k] ? -1 : 0;
        rh.ray.org_x[k] = origins[k].x;
        rh.ray.org_y[k] = origins[k].y;
        rh.ray.org_z[k] = origins[k].z;
        rh.ray.dir_x[k] = directions[k].x;
        rh.ray.dir_y[k] = directions[k].y;
        rh.ray.dir_z[k] = directions[k].z;
        rh.ray.tnear[k] = 0;
        rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
        rh.ray.time[k] = 0;
        rh.ray.mask[k] = ~0u;
        rh.ray.id[k] = unsigned(k);
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(mask, top_, &context, &rh);
    for (int k = 0; k < 8; ++k) {
        found[k] = valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        if (found[k])
            completeHit(origins[k], directions[k], rh.ray.tfar[k], rh.hit.instID[0][k], rh.hit.primID[k],
                        {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, rh.hit.u[k], rh.hit.v[k], hits[k]);
    }
}

void RenderScene::completeHit(const glm::vec3& origin, const glm::vec3& direction, float t, unsigned instanceIndex,
                              unsigned primitive, glm::vec3 ng, float u, float v, SurfaceHit& hit) const {
    const Instance& instance = instances_[instanceIndex];
    const Prototype& p = prototypes_[std::size_t(instance.prototype)];
    hit.distance = t;
    hit.instance = instanceIndex;
    hit.primitive = primitive;
    hit.position = origin + direction * t;
    // Embree's geometric normal of an instanced hit is in the instance's object space, unnormalised
    const glm::vec3 objectGeometric = glm::normalize(ng);
    glm::vec3 objectShading = objectGeometric;
    hit.twoSided = false;
    hit.uv[0] = hit.uv[1] = glm::vec2(0);
    hit.dpdu = hit.dpdv = glm::vec3(0);
    hit.color = glm::vec4(1);
    hit.tangent = glm::vec4(0);
    glm::vec3 objectTangent(0);
    float handedness = 1;
    if (!p.sphere) {
        const TriangleMesh& m = p.mesh;
        const unsigned* tri = &m.indices[3 * std::size_t(primitive)];
        const float w = 1 - u - v;
        objectShading = glm::normalize(w * m.normals[tri[0]] + u * m.normals[tri[1]] + v * m.normals[tri[2]]);
        hit.twoSided = m.twoSided;
        const shapes::VertexAttributes& a = m.attributes;
        surfaceUv(m, primitive, u, v, hit.uv);
        if (!a.colors.empty()) hit.color = w * a.colors[tri[0]] + u * a.colors[tri[1]] + v * a.colors[tri[2]];
        if (!a.tangents.empty()) {
            objectTangent = glm::vec3(w * a.tangents[tri[0]] + u * a.tangents[tri[1]] + v * a.tangents[tri[2]]);
            handedness = a.tangents[tri[0]].w;
        }
        if (!a.uv[0].empty()) {
            const TriangleDerivatives d = triangleDerivatives(m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]],
                                                              a.uv[0][tri[0]], a.uv[0][tri[1]], a.uv[0][tri[2]]);
            const glm::mat3 linear(instance.worldFromObject);
            hit.dpdu = linear * d.dpdu;
            hit.dpdv = linear * d.dpdv;
        }
    } else {
        const glm::vec3 n = objectGeometric;
        hit.uv[0] = sphereUv(n);
        const float theta = hit.uv[0].y * kPi;
        const glm::mat3 linear(instance.worldFromObject);
        hit.dpdu = linear * (2 * kPi * p.radius * glm::vec3(n.z, 0, -n.x));
        const float sinTheta = std::sin(theta);
        hit.dpdv = linear * (kPi * p.radius * glm::vec3(std::cos(theta) * n.x / std::max(sinTheta, 1e-6f), -sinTheta,
                                                        std::cos(theta) * n.z / std::max(sinTheta, 1e-6f)));
        objectTangent = glm::vec3(n.z, 0, -n.x);
        // v runs down from the pole, so up the image is towards the pole: cross(n, dp/du) points there
    }
    hit.objectNormal = objectGeometric;
    hit.geometricNormal = glm::normalize(instance.normalFromObject * objectGeometric);
    hit.shadingNormal = glm::normalize(instance.normalFromObject * objectShading);
    if (glm::dot(hit.shadingNormal, hit.geometricNormal) < 0) hit.shadingNormal = -hit.shadingNormal;
    // The tangent moves with the surface (a mirroring transform flips its handedness), orthogonal to
    // the shading normal
    if (objectTangent != glm::vec3(0)) {
        const glm::vec3 worldTangent = glm::mat3(instance.worldFromObject) * objectTangent;
        const glm::vec3 orthogonal = worldTangent - hit.shadingNormal * glm::dot(hit.shadingNormal, worldTangent);
        const float length = glm::length(orthogonal);
        if (length > 0 && std::isfinite(length)) hit.tangent = glm::vec4(orthogonal / length, instance.determinant < 0 ? -handedness : handedness);
    }
}

glm::vec2 sphereUv(const glm::vec3& n) {
    const float phi = std::atan2(-n.z, n.x), theta = std::acos(std::clamp(n.y, -1.0f, 1.0f));
    return {(phi < 0 ? phi + 2 * kPi : phi) / (2 * kPi), theta / kPi};
}

void RenderScene::surfaceUv(const TriangleMesh& mesh, unsigned primitive, float u, float v, glm::vec2 uv[2]) {
    const unsigned* tri = &mesh.indices[3 * std::size_t(primitive)];
    const float w = 1 - u - v;
    for (int s = 0; s < 2; ++s) {
        const std::vector<glm::vec2>& set = mesh.attributes.uv[s];
        uv[s] = set.empty() ? glm::vec2(0) : w * set[tri[0]] + u * set[tri[1]] + v * set[tri[2]];
    }
}

namespace {

/// A number in [0, 1) from a ray and the triangle it hit: the same ray meeting the same triangle always
/// draws the same number, whatever thread traces it, so stochastic transparency is deterministic
float rayHash(float ox, float oy, float oz, float dx, float dy, float dz, unsigned instance, unsigned primitive) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    auto mix = [&](std::uint64_t x) {
        h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        h *= 0xbf58476d1ce4e5b9ull;
        h ^= h >> 31;
    };
    for (float f : {ox, oy, oz, dx, dy, dz}) {
        std::uint32_t bits;
        std::memcpy(&bits, &f, 4);
        mix(bits);
    }
    mix((std::uint64_t(instance) << 32) | primitive);
    return float(h >> 40) * (1.0f / 16777216.0f);
}

}  // namespace

void RenderScene::alphaFilter(const RTCFilterFunctionNArguments* args) {
    const auto* self = static_cast<const RenderScene*>(args->geometryUserPtr);
    if (!self->alpha_) return;
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned instanceIndex = RTCHitN_instID(args->hit, args->N, i, 0);
        const Instance& instance = self->instances_[instanceIndex];
        if (!self->alpha_->hasAlpha(instance.object)) continue;
        const unsigned primitive = RTCHitN_primID(args->hit, args->N, i);
        glm::vec2 uv[2];
        surfaceUv(self->prototypes_[std::size_t(instance.prototype)].mesh, primitive, RTCHitN_u(args->hit, args->N, i),
                  RTCHitN_v(args->hit, args->N, i), uv);
        const float u = rayHash(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i),
                                RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i),
                                instanceIndex, primitive);
        if (!self->alpha_->present(instance.object, uv, u)) args->valid[i] = 0;
    }
}

bool RenderScene::reaches(const glm::vec3& origin, const glm::vec3& direction, float distance, unsigned target, int primitive) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = rayHit(origin, direction, distance * (1 + 1e-3f));
    rtcIntersect1(top_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;
    return rh.hit.instID[0] == target && (primitive < 0 || rh.hit.primID == unsigned(primitive));
}

bool RenderScene::occluded(const glm::vec3& origin, const glm::vec3& direction, float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray = rayHit(origin, direction, tfar).ray;
    rtcOccluded1(top_, &context, &ray);
    return ray.tfar < 0;
}

}  // namespace keyray::render
