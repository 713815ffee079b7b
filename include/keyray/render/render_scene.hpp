#pragma once
/// \file
/// The Embree side of a scene. Built once per scene: one Embree scene per distinct shape (prototype),
/// and every object, and every area light, an instance in a dynamic top-level scene attached with its
/// own index as geometry ID. Per frame only the instance transforms that changed are set, hidden objects
/// are disabled rather than removed, and only the top level is recommitted.

#include <keyray/render/shapes.hpp>
#include <keyray/scene/snapshot.hpp>

#include <embree3/rtcore.h>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace keyray::render {

class SceneTextures;

/// An Embree device that records the first error its callback reports; check() throws it (as
/// keyray::Error) after the call that caused it, never from inside the callback.
class EmbreeDevice {
public:
    explicit EmbreeDevice(const std::string& config = "");
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;
    RTCDevice get() const { return device_; }
    void check(const char* what) const;
    /// Bytes Embree holds now, and the most it has held, by its memory monitor.
    std::int64_t bytes() const { return bytes_; }
    std::int64_t peakBytes() const { return peak_; }

private:
    static void onError(void* self, RTCError code, const char* message);
    static bool onMemory(void* self, ssize_t bytes, bool post);
    std::atomic<std::int64_t> bytes_{0}, peak_{0};
    RTCDevice device_;
    mutable std::mutex mutex_;
    mutable std::string error_;
};

/// One instance of the top-level scene: an object, or an area light (quad or sphere).
struct Instance {
    int prototype = 0;
    int object = -1;      ///< index into the scene's objects, or -1 for an area light
    int areaLight = -1;   ///< index into the scene's lights, or -1 for an object
    bool visible = true;
    glm::mat4 worldFromObject{1.0f};
    glm::mat4 objectFromWorld{1.0f};
    glm::mat3 normalFromObject{1.0f};  ///< inverse transpose of the linear part
    float determinant = 1;             ///< of the linear part: volume scale
    /// Transforms Embree has across the shutter (1: it does not move, or there is no motion blur; the
    /// fields above are then its transform, else its transform at the frame's time)
    int motionSteps = 1;
};

/// An open shutter, for motion blur: ray time 0 is \p open, 1 is \p close (seconds).
struct ShutterTimes {
    double open = 0, close = 0;
    int steps = 0;  ///< transforms per moving object; 0: as many as its motion needs (`auto`)
};

/// What a ray hit.
struct SurfaceHit {
    glm::vec3 position;
    glm::vec3 geometricNormal;  ///< unit, world space, as wound (outward for closed shapes)
    glm::vec3 shadingNormal;    ///< unit, world space, on the same side as geometricNormal
    glm::vec3 objectNormal;     ///< unit, object space (for emitter pdfs)
    float distance;
    unsigned instance;
    unsigned primitive;
    bool twoSided;
    // Texturing: the shape's UV sets (zero where it has none), the world-space derivatives of the
    // position along set 0 (zero where it has no UVs), and the vertex colour (1 where it has none)
    glm::vec2 uv[2];
    glm::vec3 dpdu, dpdv;
    glm::vec4 color;
    /// World-space unit tangent for normal maps (xyz; zero where the shape has no UVs) and its
    /// handedness w: bitangent = w cross(shading normal, tangent)
    glm::vec4 tangent;
};

struct UpdateStats {
    double updateSeconds = 0;  ///< setting transforms and flags, and deformSeconds
    double commitSeconds = 0;  ///< rtcCommitScene of the top level
    std::size_t changed = 0;   ///< instances whose transform or visibility changed
    double deformSeconds = 0;  ///< writing deformed vertices and refitting their BVHs (part of updateSeconds)
    std::size_t deformed = 0;  ///< deforming prototypes refitted
    int deformedSteps = 0;     ///< the most vertex buffers a deforming mesh got across an open shutter
};

class RenderScene {
public:
    RenderScene(const scene::SceneDesc& scene, EmbreeDevice& device);
    ~RenderScene();
    RenderScene(const RenderScene&) = delete;
    RenderScene& operator=(const RenderScene&) = delete;

    /// Brings the instances to \p frame and recommits the top level. Deforming meshes (objects with a
    /// scene::Deformer) get \p frame's vertices written into their Embree buffers and their BVHs refitted
    /// (RTC_BUILD_QUALITY_REFIT: the topology is fixed); objects sharing a Deformer share one prototype.
    UpdateStats update(const scene::FrameSnapshot& frame);
    /// The same with the shutter open: every object that moves inside it gets its transforms at
    /// \p shutter's time steps (rotations interpolated along arcs: Embree's quaternion decomposition).
    /// Area lights stay at the frame's time.
    UpdateStats update(const scene::FrameSnapshot& frame, const ShutterTimes& shutter);
    /// How many bytes Embree holds now (BVHs and buffers), from its memory monitor.
    std::int64_t embreeBytes() const;
    /// Instance \p index's world-from-object transform at shutter time \p time (for a moving one, as
    /// Embree interpolates it).
    glm::mat4 worldFromObjectAt(unsigned index, float time) const;

    /// Closest hit along origin + t dir for t in (0, tfar); direction need not be unit. \p coherent tells
    /// Embree the ray is one of a coherent set (camera rays).
    /// \p time is the ray's time in the shutter, in [0, 1] (0 with the shutter closed).
    bool intersect(const glm::vec3& origin, const glm::vec3& direction, float tfar, SurfaceHit& hit, bool coherent = false,
                   float time = 0) const;
    /// Eight rays at once (a coherent packet: camera rays of a 4 x 2 pixel block). Lanes with
    /// valid[i] == 0 are not traced. found[i] tells whether hits[i] was filled.
    void intersect8(const glm::vec3 origins[8], const glm::vec3 directions[8], const int valid[8], SurfaceHit hits[8],
                    bool found[8], const float* times = nullptr) const;
    /// Any hit for t in (0, tfar).
    bool occluded(const glm::vec3& origin, const glm::vec3& direction, float tfar, float time = 0) const;
    /// Whether a point on instance \p target at distance \p distance along direction is seen from origin:
    /// nothing else lies in front of it. The target itself never occludes, so no margin has to absorb the
    /// float error of its intersection (which near a sphere's silhouette exceeds any fixed epsilon).
    /// With \p primitive >= 0 only that triangle of the target counts as the target (a mesh can hide
    /// its own triangles); with -1 any part of it does (spheres and quads are convex).
    bool reaches(const glm::vec3& origin, const glm::vec3& direction, float distance, unsigned target, int primitive, float time = 0) const;

    const std::vector<Instance>& instances() const { return instances_; }
    const Prototype& prototype(int index) const { return prototypes_[std::size_t(index)]; }
    std::size_t prototypeCount() const { return prototypes_.size(); }
    /// Seconds spent building the prototypes' BVHs.
    double buildSeconds() const { return buildSeconds_; }
    /// The scene's textures: where cut-out and blended surfaces get their alpha (scenes with such
    /// materials: every triangle shape then has an Embree filter that asks it, for camera, bounce and
    /// shadow rays alike), and which objects have textures or vertex colours. A hit on any other object
    /// is not given texture coordinates, derivatives, tangent or colour (nothing would read them).
    /// Without it every hit has them.
    void setTextures(const SceneTextures* textures) { textures_ = textures; }
    /// The UV sets of a triangle shape's point (u, v) on triangle \p primitive (zero where it has none).
    static void surfaceUv(const TriangleMesh& mesh, unsigned primitive, float u, float v, glm::vec2 uv[2]);

private:
    int addPrototype(const scene::ShapeDesc& shape, const scene::Deformer* deformer = nullptr);
    /// Writes the frame's deformed vertices of every deforming prototype and refits it.
    /// With \p shutter, a mesh that deforms inside it gets vertex buffers at the shutter's steps.
    void updateDeformed(const scene::FrameSnapshot& frame, UpdateStats& stats, const ShutterTimes* shutter);
    /// Writes \p steps (vertices of the prototype at each time step; one step: no deformation blur).
    void setDeformedSteps(int prototype, const std::vector<std::vector<glm::vec3>>& steps);
    /// Fills \p hit from Embree's answer for a ray that hit.
    void completeHit(const glm::vec3& origin, const glm::vec3& direction, float t, unsigned instance, unsigned primitive,
                     glm::vec3 ng, float u, float v, SurfaceHit& hit, float time) const;
    void setTransform(std::size_t index, const glm::dmat4& worldFromObject);
    /// Sets instance \p index's transforms at the shutter's steps (none: back to one transform).
    void setMotion(std::size_t index, const std::vector<glm::dmat4>& steps);
    UpdateStats updateInstances(const scene::FrameSnapshot& frame, const ShutterTimes* shutter);
    /// Embree's filter: rejects the hits on surfaces that alpha says are not there.
    static void alphaFilter(const RTCFilterFunctionNArguments* args);

    EmbreeDevice& device_;
    const scene::SceneDesc& scene_;
    std::vector<scene::ShapeDesc> shapes_;  // parallel to prototypes_, for sharing
    std::vector<Prototype> prototypes_;
    std::vector<RTCScene> prototypeScenes_;
    /// A deforming prototype: its Deformer, an object that uses it (where the snapshot has its
    /// vertices), the base-mesh vertex of each prototype vertex, and the vertices last written
    struct DeformingPrototype {
        int prototype = 0;
        const scene::Deformer* deformer = nullptr;
        int object = -1;
        std::vector<unsigned> baseVertex;
        bool flat = false;  ///< the base mesh has no normals: one vertex per corner, normals per triangle
        std::shared_ptr<const scene::DeformedMesh> last;
        int motionSteps = 1;  ///< vertex buffers Embree has across the shutter
    };
    std::vector<DeformingPrototype> deforming_;
    std::vector<const scene::Deformer*> prototypeDeformers_;  // parallel to prototypes_; null for rigid shapes
    RTCScene top_ = nullptr;
    std::vector<RTCGeometry> instanceGeometries_;
    std::vector<Instance> instances_;
    std::vector<glm::dmat4> lastTransforms_;
    bool committed_ = false;
    double buildSeconds_ = 0;
    bool alphaFilters_ = false;             // some object has a cut-out or blended material
    const SceneTextures* textures_ = nullptr;
};

/// The world-from-object transform of an area light's instance: the unit quad (in XZ, normal +Y) or
/// unit-radius sphere moved to the light.
glm::dmat4 areaLightTransform(const scene::LightState& light);

/// A sphere's texture coordinates at unit object-space normal \p n: longitude u once round Y from +X
/// towards -Z, latitude v from the north pole down.
glm::vec2 sphereUv(const glm::vec3& n);

}  // namespace keyray::render
