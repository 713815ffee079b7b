#include <keyray/render/render_scene.hpp>

#include <keyray/core/error.hpp>
#include <keyray/render/texturing.hpp>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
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

/// A transform as Embree's quaternion decomposition takes it: translation x rotation x an upper
/// triangular matrix (scale and skew). Interpolating the parts (the rotation by slerp) turns an object
/// along an arc where interpolating matrices would shrink it along the chord.
struct Decomposed {
    glm::dvec3 translation{0};
    glm::dquat rotation{1, 0, 0, 0};
    glm::dmat3 upper{1.0};  ///< column-major, zero below the diagonal
};

/// The decomposition of \p m (QR by Gram-Schmidt, a mirror kept as a negative z scale), or nullopt when
/// its linear part is degenerate.
std::optional<Decomposed> decompose(const glm::dmat4& m) {
    const glm::dvec3 a0(m[0]), a1(m[1]), a2(m[2]);
    const double r00 = glm::length(a0);
    if (!(r00 > 1e-30)) return std::nullopt;
    const glm::dvec3 q0 = a0 / r00;
    const double r01 = glm::dot(q0, a1);
    const glm::dvec3 u1 = a1 - r01 * q0;
    const double r11 = glm::length(u1);
    if (!(r11 > 1e-30 * r00)) return std::nullopt;
    const glm::dvec3 q1 = u1 / r11;
    const double r02 = glm::dot(q0, a2), r12 = glm::dot(q1, a2);
    const glm::dvec3 u2 = a2 - r02 * q0 - r12 * q1;
    double r22 = glm::length(u2);
    if (!(r22 > 1e-30 * r00)) return std::nullopt;
    glm::dvec3 q2 = u2 / r22;
    if (glm::dot(glm::cross(q0, q1), q2) < 0) {
        q2 = -q2;
        r22 = -r22;
    }
    Decomposed d;
    d.translation = glm::dvec3(m[3]);
    d.rotation = glm::normalize(glm::quat_cast(glm::dmat3(q0, q1, q2)));
    d.upper = glm::dmat3(0.0);
    d.upper[0][0] = r00;
    d.upper[1][0] = r01;
    d.upper[1][1] = r11;
    d.upper[2][0] = r02;
    d.upper[2][1] = r12;
    d.upper[2][2] = r22;
    return d;
}

glm::dmat4 compose(const Decomposed& d) {
    glm::dmat4 m(glm::mat3_cast(d.rotation) * d.upper);
    m[3] = glm::dvec4(d.translation, 1);
    return m;
}

/// What Embree interpolates between two steps (lerp, and slerp the shortest way), at fraction \p f.
Decomposed interpolate(const Decomposed& a, const Decomposed& b, double f) {
    Decomposed d;
    d.translation = glm::mix(a.translation, b.translation, f);
    d.rotation = glm::slerp(a.rotation, b.rotation, f);
    d.upper = a.upper + (b.upper - a.upper) * f;
    return d;
}

RTCQuaternionDecomposition toEmbree(const Decomposed& d) {
    RTCQuaternionDecomposition q;
    rtcInitQuaternionDecomposition(&q);
    rtcQuaternionDecompositionSetScale(&q, float(d.upper[0][0]), float(d.upper[1][1]), float(d.upper[2][2]));
    rtcQuaternionDecompositionSetSkew(&q, float(d.upper[1][0]), float(d.upper[2][0]), float(d.upper[2][1]));
    rtcQuaternionDecompositionSetQuaternion(&q, float(d.rotation.w), float(d.rotation.x), float(d.rotation.y), float(d.rotation.z));
    rtcQuaternionDecompositionSetTranslation(&q, float(d.translation.x), float(d.translation.y), float(d.translation.z));
    return q;
}

/// How far apart two transforms put a shape of bounding radius r about its origin: the largest distance
/// between the images of its centre and of the three axis points at distance r.
double transformDistance(const glm::dmat4& a, const glm::dmat4& b, double r) {
    double d = glm::length(glm::dvec3(a[3] - b[3]));
    for (int axis = 0; axis < 3; ++axis) d = std::max(d, glm::length(glm::dvec3(a[3] - b[3]) + r * glm::dvec3(a[axis] - b[axis])));
    return d;
}

/// `motion_steps: auto` refines until the interpolated motion strays from the true one by at most this
/// fraction of the object's size anywhere between two steps (checked at the midpoints)
constexpr double kAutoMotionTolerance = 0.01;
constexpr int kAutoMaxMotionSteps = 33;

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
            if constexpr (K::kArea || lights::IsSizable<K>::value) {
                if (!lights::hasShape(kind)) return std::nullopt;  // a point or spot without a radius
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
    rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeDevice::onMemory, this);
}

bool EmbreeDevice::onMemory(void* self, ssize_t bytes, bool /*post*/) {
    auto* device = static_cast<EmbreeDevice*>(self);
    const std::int64_t now = device->bytes_ += std::int64_t(bytes);
    std::int64_t peak = device->peak_;
    while (now > peak && !device->peak_.compare_exchange_weak(peak, now)) {}
    return true;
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
            if constexpr (K::kArea || lights::IsSizable<K>::value) return K::worldFromUnit(state);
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

RenderScene::RenderScene(const scene::SceneDesc& scene, EmbreeDevice& device) : device_(device), scene_(scene) {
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

namespace {

void setInstanceFields(Instance& instance, const glm::dmat4& worldFromObject) {
    instance.worldFromObject = glm::mat4(worldFromObject);
    instance.objectFromWorld = glm::mat4(glm::inverse(worldFromObject));
    const glm::dmat3 linear(worldFromObject);
    instance.normalFromObject = glm::mat3(glm::inverseTranspose(linear));
    instance.determinant = float(glm::determinant(linear));
}

}  // namespace

void RenderScene::setTransform(std::size_t index, const glm::dmat4& worldFromObject) {
    Instance& instance = instances_[index];
    setInstanceFields(instance, worldFromObject);
    rtcSetGeometryTransform(instanceGeometries_[index], 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &instance.worldFromObject[0][0]);
}

void RenderScene::setMotion(std::size_t index, const std::vector<glm::dmat4>& steps) {
    RTCGeometry geometry = instanceGeometries_[index];
    rtcSetGeometryTimeStepCount(geometry, unsigned(std::max<std::size_t>(steps.size(), 1)));
    instances_[index].motionSteps = int(std::max<std::size_t>(steps.size(), 1));
    for (std::size_t k = 0; k < steps.size(); ++k) {
        const RTCQuaternionDecomposition q = toEmbree(*decompose(steps[k]));
        rtcSetGeometryTransformQuaternion(geometry, unsigned(k), &q);
    }
}

std::int64_t RenderScene::embreeBytes() const { return device_.bytes(); }

glm::mat4 RenderScene::worldFromObjectAt(unsigned index, float time) const {
    if (instances_[index].motionSteps <= 1) return instances_[index].worldFromObject;
    glm::mat4 m;
    rtcGetGeometryTransform(instanceGeometries_[index], time, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, glm::value_ptr(m));
    return m;
}

UpdateStats RenderScene::update(const scene::FrameSnapshot& frame) { return updateInstances(frame, nullptr); }

UpdateStats RenderScene::update(const scene::FrameSnapshot& frame, const ShutterTimes& shutter) { return updateInstances(frame, &shutter); }

UpdateStats RenderScene::updateInstances(const scene::FrameSnapshot& frame, const ShutterTimes* shutter) {
    UpdateStats stats;
    // With the shutter open: world transforms at the shutter's times, each time evaluated once
    std::map<double, std::vector<glm::dmat4>> worldAt;
    auto transformAt = [&](std::size_t object, double time) -> const glm::dmat4& {
        auto found = worldAt.find(time);
        if (found == worldAt.end()) found = worldAt.emplace(time, scene::worldTransforms(scene_, time)).first;
        return found->second[object];
    };
    // An object's transforms at n evenly spaced times across the shutter
    auto stepsOf = [&](std::size_t object, int n) {
        std::vector<glm::dmat4> steps;
        for (int k = 0; k < n; ++k) steps.push_back(transformAt(object, shutter->open + (shutter->close - shutter->open) * double(k) / double(n - 1)));
        return steps;
    };
    // The motion of object \p object (instance \p i) across the shutter: empty when it does not move (or
    // turns degenerate inside it), else its transforms at the steps
    auto motionOf = [&](std::size_t i, std::size_t object) -> std::vector<glm::dmat4> {
        std::vector<glm::dmat4> steps = stepsOf(object, shutter->steps > 0 ? shutter->steps : 2);
        const glm::dmat4& middle = transformAt(object, (shutter->open + shutter->close) / 2);
        if (std::all_of(steps.begin(), steps.end(), [&](const glm::dmat4& m) { return m == middle; })) return {};
        auto decomposable = [](const std::vector<glm::dmat4>& list) {
            return std::all_of(list.begin(), list.end(), [](const glm::dmat4& m) { return decompose(m).has_value(); });
        };
        if (shutter->steps > 0) return decomposable(steps) ? steps : std::vector<glm::dmat4>{};
        // auto: double the steps until the midpoints of every interval are where Embree would put them
        const Prototype& p = prototypes_[std::size_t(instances_[i].prototype)];
        double radius = p.sphere ? double(p.radius) : 0;
        for (const glm::vec3& v : p.mesh.positions) radius = std::max(radius, double(glm::length(v)));
        for (;;) {
            if (!decomposable(steps)) return {};
            const int n = int(steps.size());
            if (n >= kAutoMaxMotionSteps) return steps;
            double worst = 0, size = 0;
            for (int k = 0; k + 1 < n; ++k) {
                const double t = shutter->open + (shutter->close - shutter->open) * double(2 * k + 1) / double(2 * (n - 1));
                const glm::dmat4& truth = transformAt(object, t);
                if (!decompose(truth)) return {};
                const glm::dmat4 guess = compose(interpolate(*decompose(steps[std::size_t(k)]), *decompose(steps[std::size_t(k) + 1]), 0.5));
                worst = std::max(worst, transformDistance(truth, guess, radius));
                size = std::max(size, radius * std::cbrt(std::fabs(glm::determinant(glm::dmat3(truth)))));
            }
            if (worst <= kAutoMotionTolerance * std::max(size, 1e-9)) return steps;
            steps = stepsOf(object, 2 * n - 1);
        }
    };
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
        // Motion blur: a moving object gets its steps; one that stops gets its single transform back
        const std::vector<glm::dmat4> motion = shutter && visible && instance.object >= 0 ? motionOf(i, std::size_t(instance.object)) : std::vector<glm::dmat4>{};
        if (!motion.empty()) {
            setInstanceFields(instance, transform);
            setMotion(i, motion);
            lastTransforms_[i] = glm::dmat4(0.0);
        } else if (instance.motionSteps > 1) {
            setMotion(i, {});
        }
        const bool moved = visible && (!motion.empty() || transform != lastTransforms_[i]);
        const bool toggled = visible != instance.visible || !committed_;
        if (moved && motion.empty()) {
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
    updateDeformed(frame, stats, shutter);
    stats.updateSeconds = secondsSince(start);  // deformed vertices and refits included
    const auto commit = std::chrono::steady_clock::now();
    rtcCommitScene(top_);
    stats.commitSeconds = secondsSince(commit);
    committed_ = true;
    device_.check("updating the scene");
    return stats;
}

void RenderScene::setDeformedSteps(int prototype, const std::vector<std::vector<glm::vec3>>& steps) {
    RTCGeometry geometry = rtcGetGeometry(prototypeScenes_[std::size_t(prototype)], 0);
    rtcSetGeometryTimeStepCount(geometry, unsigned(steps.size()));
    for (std::size_t k = 0; k < steps.size(); ++k) {
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, unsigned(k), RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), steps[k].size()));
        for (std::size_t v = 0; v < steps[k].size(); ++v)
            for (int c = 0; c < 3; ++c) vertices[3 * v + std::size_t(c)] = steps[k][v][c];
    }
}

void RenderScene::updateDeformed(const scene::FrameSnapshot& frame, UpdateStats& stats, const ShutterTimes* shutter) {
    const auto start = std::chrono::steady_clock::now();
    for (DeformingPrototype& d : deforming_) {
        if (d.object < 0 || std::size_t(d.object) >= frame.objects.size()) continue;
        const std::shared_ptr<const scene::DeformedMesh>& deformed = frame.objects[std::size_t(d.object)].deformed;
        if (!deformed || (deformed == d.last && !shutter && d.motionSteps == 1)) continue;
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
        // Deformation blur: the vertices at the shutter's steps, when they move inside it
        std::vector<std::vector<glm::vec3>> steps;
        if (shutter) {
            auto verticesAt = [&](double t) {
                const scene::DeformedMesh mesh = scene::deformMesh(*d.deformer, scene::worldTransforms(scene_, t), t);
                std::vector<glm::vec3> out(d.baseVertex.size());
                for (std::size_t v = 0; v < out.size(); ++v) out[v] = mesh.positions[d.baseVertex[v]];
                return out;
            };
            auto sample = [&](int n) {
                steps.clear();
                for (int k = 0; k < n; ++k) steps.push_back(verticesAt(shutter->open + (shutter->close - shutter->open) * double(k) / double(n - 1)));
            };
            sample(shutter->steps > 0 ? shutter->steps : 2);
            const std::vector<glm::vec3> middle = verticesAt((shutter->open + shutter->close) / 2);
            if (std::all_of(steps.begin(), steps.end(), [&](const std::vector<glm::vec3>& s) { return s == middle; })) steps.clear();
            // auto: double the steps until every vertex at every interval's middle is within 1 % of the
            // mesh's size of where linear interpolation puts it
            while (shutter->steps == 0 && !steps.empty() && int(steps.size()) < kAutoMaxMotionSteps) {
                glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
                for (const glm::vec3& v : steps.front()) {
                    lo = glm::min(lo, v);
                    hi = glm::max(hi, v);
                }
                const int n = int(steps.size());
                float worst = 0;
                for (int k = 0; k + 1 < n; ++k) {
                    const std::vector<glm::vec3> truth = verticesAt(shutter->open + (shutter->close - shutter->open) * double(2 * k + 1) / double(2 * (n - 1)));
                    for (std::size_t v = 0; v < truth.size(); ++v)
                        worst = std::max(worst, glm::length(truth[v] - (steps[std::size_t(k)][v] + steps[std::size_t(k) + 1][v]) * 0.5f));
                }
                if (worst <= float(kAutoMotionTolerance) * std::max(glm::length(hi - lo) / 2, 1e-9f)) break;
                sample(2 * n - 1);
            }
            for (const std::vector<glm::vec3>& s : steps)
                for (const glm::vec3& v : s)
                    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                        throw Error(ErrorKind::Data, "objects[" + std::to_string(d.object) + "]: a deformed vertex is not finite inside the shutter of frame " + std::to_string(frame.frame));
        }
        if (!steps.empty() || d.motionSteps > 1) {
            if (steps.empty()) steps.push_back(m.positions);
            setDeformedSteps(d.prototype, steps);
            d.motionSteps = int(steps.size());
            stats.deformedSteps = std::max(stats.deformedSteps, d.motionSteps);
        } else {
            auto* vertices = static_cast<float*>(rtcGetGeometryBufferData(geometry, RTC_BUFFER_TYPE_VERTEX, 0));
            for (std::size_t v = 0; v < m.positions.size(); ++v)
                for (int c = 0; c < 3; ++c) vertices[3 * v + std::size_t(c)] = m.positions[v][c];
            rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
        }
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

bool RenderScene::intersect(const glm::vec3& origin, const glm::vec3& direction, float tfar, SurfaceHit& hit, bool coherent,
                            float time) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit rh = rayHit(origin, direction, tfar);
    rh.ray.time = time;
    rtcIntersect1(top_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

    completeHit(origin, direction, rh.ray.tfar, rh.hit.instID[0], rh.hit.primID, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z},
                rh.hit.u, rh.hit.v, hit, time);
    return true;
}

void RenderScene::intersect8(const glm::vec3 origins[8], const glm::vec3 directions[8], const int valid[8], SurfaceHit hits[8],
                             bool found[8], const float* times) const {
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
        rh.ray.time[k] = times ? times[k] : 0;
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
                        {rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]}, rh.hit.u[k], rh.hit.v[k], hits[k], rh.ray.time[k]);
    }
}

void RenderScene::completeHit(const glm::vec3& origin, const glm::vec3& direction, float t, unsigned instanceIndex,
                              unsigned primitive, glm::vec3 ng, float u, float v, SurfaceHit& hit, float time) const {
    const Instance& instance = instances_[instanceIndex];
    const Prototype& p = prototypes_[std::size_t(instance.prototype)];
    // A moving instance is where Embree put it at the ray's time
    glm::mat3 linear(instance.worldFromObject), normalFromObject = instance.normalFromObject;
    float determinant = instance.determinant;
    if (instance.motionSteps > 1) {
        linear = glm::mat3(worldFromObjectAt(instanceIndex, time));
        normalFromObject = glm::inverseTranspose(linear);
        determinant = glm::determinant(linear);
    }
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
    // Texture coordinates, their derivatives, the tangent and the colour only where textures read them
    const bool attributes = !textures_ || textures_->textured(instance.object);
    if (!p.sphere) {
        const TriangleMesh& m = p.mesh;
        const unsigned* tri = &m.indices[3 * std::size_t(primitive)];
        const float w = 1 - u - v;
        objectShading = glm::normalize(w * m.normals[tri[0]] + u * m.normals[tri[1]] + v * m.normals[tri[2]]);
        hit.twoSided = m.twoSided;
        if (attributes) {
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
                hit.dpdu = linear * d.dpdu;
                hit.dpdv = linear * d.dpdv;
            }
        }
    } else if (attributes) {
        const glm::vec3 n = objectGeometric;
        hit.uv[0] = sphereUv(n);
        const float theta = hit.uv[0].y * kPi;
        hit.dpdu = linear * (2 * kPi * p.radius * glm::vec3(n.z, 0, -n.x));
        const float sinTheta = std::sin(theta);
        hit.dpdv = linear * (kPi * p.radius * glm::vec3(std::cos(theta) * n.x / std::max(sinTheta, 1e-6f), -sinTheta,
                                                        std::cos(theta) * n.z / std::max(sinTheta, 1e-6f)));
        objectTangent = glm::vec3(n.z, 0, -n.x);
        // v runs down from the pole, so up the image is towards the pole: cross(n, dp/du) points there
    }
    hit.objectNormal = objectGeometric;
    hit.geometricNormal = glm::normalize(normalFromObject * objectGeometric);
    hit.shadingNormal = glm::normalize(normalFromObject * objectShading);
    if (glm::dot(hit.shadingNormal, hit.geometricNormal) < 0) hit.shadingNormal = -hit.shadingNormal;
    // The tangent moves with the surface (a mirroring transform flips its handedness), orthogonal to
    // the shading normal
    if (objectTangent != glm::vec3(0)) {
        const glm::vec3 worldTangent = linear * objectTangent;
        const glm::vec3 orthogonal = worldTangent - hit.shadingNormal * glm::dot(hit.shadingNormal, worldTangent);
        const float length = glm::length(orthogonal);
        if (length > 0 && std::isfinite(length)) hit.tangent = glm::vec4(orthogonal / length, determinant < 0 ? -handedness : handedness);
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
    if (!self->textures_) return;
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned instanceIndex = RTCHitN_instID(args->hit, args->N, i, 0);
        const Instance& instance = self->instances_[instanceIndex];
        if (!self->textures_->hasAlpha(instance.object)) continue;
        const unsigned primitive = RTCHitN_primID(args->hit, args->N, i);
        glm::vec2 uv[2];
        surfaceUv(self->prototypes_[std::size_t(instance.prototype)].mesh, primitive, RTCHitN_u(args->hit, args->N, i),
                  RTCHitN_v(args->hit, args->N, i), uv);
        const float u = rayHash(RTCRayN_org_x(args->ray, args->N, i), RTCRayN_org_y(args->ray, args->N, i), RTCRayN_org_z(args->ray, args->N, i),
                                RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i), RTCRayN_dir_z(args->ray, args->N, i),
                                instanceIndex, primitive);
        if (!self->textures_->present(instance.object, uv, u)) args->valid[i] = 0;
    }
}

bool RenderScene::reaches(const glm::vec3& origin, const glm::vec3& direction, float distance, unsigned target, int primitive,
                          float time) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = rayHit(origin, direction, distance * (1 + 1e-3f));
    rh.ray.time = time;
    rtcIntersect1(top_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;
    return rh.hit.instID[0] == target && (primitive < 0 || rh.hit.primID == unsigned(primitive));
}

bool RenderScene::occluded(const glm::vec3& origin, const glm::vec3& direction, float tfar, float time) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray = rayHit(origin, direction, tfar).ray;
    ray.time = time;
    rtcOccluded1(top_, &context, &ray);
    return ray.tfar < 0;
}

}  // namespace keyray::render
