#pragma once
/// \file
/// The scene description: plain structs whose animated values are spline channels. Built by the YAML
/// loader or in code; knows nothing of Embree. Times are seconds from the first frame.

#include <keyray/anim/channel.hpp>
#include <keyray/anim/quaternion_channel.hpp>
#include <keyray/core/view_transform.hpp>
#include <keyray/environments/registry.hpp>
#include <keyray/scene/clips.hpp>
#include <keyray/scene/deform.hpp>
#include <keyray/lights/registry.hpp>
#include <keyray/materials/registry.hpp>
#include <keyray/scene/textures.hpp>
#include <keyray/shapes/registry.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace keyray::scene {

using anim::ColorChannel;
using anim::QuatChannel;
using anim::ScalarChannel;
using anim::Vec3Channel;

enum class PixelFilter { Box, Gaussian };
/// `render.sampler`: where a pixel sample's numbers come from (render/sampler.hpp).
enum class SamplerKind { ZSobol, Independent };
/// `render.light_sampler`: how next-event estimation chooses lights (render/light_tree.hpp): `auto`
/// samples every light while there are at most 8 and uses the tree above; `tree`, `uniform` (one light,
/// uniformly) and `all` (every light at every shading point) as named.
enum class LightSamplerKind { Auto, Tree, Uniform, All };
/// The names of the light samplers, as the scene file and the command line spell them.
inline const std::vector<std::pair<std::string_view, LightSamplerKind>>& lightSamplerNames() {
    static const std::vector<std::pair<std::string_view, LightSamplerKind>> names{
        {"auto", LightSamplerKind::Auto}, {"tree", LightSamplerKind::Tree}, {"uniform", LightSamplerKind::Uniform}, {"all", LightSamplerKind::All}};
    return names;
}

/// `render.shutter`: when the shutter opens and closes, in frames relative to the frame's time. Closed
/// (open == close, the default) means no motion blur: every ray sees the frame's instant.
struct Shutter {
    double open = 0;
    double close = 0;
    bool isOpen() const { return close > open; }
};

/// The `render:` section.
struct RenderSettings {
    int width = 640;
    int height = 360;
    int firstFrame = 1;
    int lastFrame = 1;
    double fps = 24;
    int spp = 16;
    int maxBounces = 4;
    std::uint64_t seed = 0;
    /// The animation is cyclic: frame lastFrame + 1 would equal frame firstFrame.
    bool loop = false;
    /// Output path pattern, resolved against the scene file's folder; a '#' run is the frame number.
    std::string output;
    PixelFilter filter = PixelFilter::Gaussian;
    /// Exposure in stops, applied before the PNG tone curve.
    double exposure = 0;
    /// The view transform and look of 8-bit output (PNG, video); EXR stays scene-linear.
    ViewTransform view = ViewTransform::Standard;
    Look look = Look::None;
    /// Denoise the beauty pass (the noisy one is kept in EXR as the noisy.R/G/B layer).
    bool denoise = false;
    /// Image textures on (false: every material keeps its factors, as if untextured).
    bool textures = true;
    /// The texture cache's limit in MiB: tiles beyond it are dropped and read again when needed.
    double textureCacheMb = 256;
    /// Motion blur: the shutter interval around each frame (closed: none).
    Shutter shutter;
    /// Transforms per moving object across the shutter (2 to kMaxMotionSteps), or 0: `auto`, from how
    /// far each object moves and turns.
    int motionSteps = 0;
    static constexpr int kMaxMotionSteps = 64;
    SamplerKind sampler = SamplerKind::ZSobol;
    LightSamplerKind lightSampler = LightSamplerKind::Auto;
    /// Adaptive sampling: a pixel stops once its estimated relative error is below this (Cycles'
    /// meaning; 0: off, every pixel takes spp samples), after at least minSpp samples (0: automatic).
    double noiseThreshold = 0;
    int minSpp = 0;
    /// Biased firefly controls, 0 = off: the largest channel of a sample's indirect light (after the
    /// first bounce) is clamped to clampIndirect; glossy lobes after a diffuse or rough bounce are
    /// roughened to at least filterGlossy (a roughness).
    double clampIndirect = 0;
    double filterGlossy = 0;

    /// Seconds from the first frame to \p frame (fractional frames allowed).
    double timeOfFrame(double frame) const { return (frame - firstFrame) / fps; }
    /// Frame number at \p time seconds.
    double frameOfTime(double time) const { return firstFrame + time * fps; }
};

/// `camera.orbit`: a turntable camera circling a centre.
struct OrbitRig {
    Vec3Channel center{glm::dvec3(0)};
    int centerObject = -1;        ///< follow this object's world position instead of `center`
    ScalarChannel radius{5.0};
    ScalarChannel height{1.0};    ///< above the centre
    ScalarChannel startAngle{0.0};  ///< degrees; 0 puts the camera on the centre's -Z side
    ScalarChannel turns{1.0};     ///< over the frame range (one step short of it with render.loop)
};

/// Samples of a path by arc length, built once when the scene is loaded.
struct PathTable {
    std::vector<double> times;    ///< channel times, increasing
    std::vector<double> lengths;  ///< arc length from the start at each time
    std::vector<glm::dvec3> ups;  ///< a rotation-minimising up vector at each time
    double total() const { return lengths.empty() ? 0 : lengths.back(); }
};

/// `camera.path`: a flythrough along a spline through waypoints.
struct PathRig {
    Vec3Channel points{glm::dvec3(0)};  ///< the waypoints as keys; any interpolation
    std::shared_ptr<const PathTable> table;
    bool constantSpeed = true;    ///< false: the keys' own timing
    ScalarChannel ease{0.15};     ///< fraction of the range spent speeding up, and slowing down, at each end
    ScalarChannel lookAhead{2.0}; ///< distance along the path to look at, when there is no look_at
    ScalarChannel bank{15.0};     ///< largest bank angle in turns, degrees
};

enum class CameraRig { Free, Orbit, Path, Gltf };

/// The `camera:` section: a pinhole camera looking from a position at a point or an object, or a rig.
struct CameraDesc {
    CameraRig rig = CameraRig::Free;
    Vec3Channel position{glm::dvec3(0, 1, -5)};
    Vec3Channel lookAt{glm::dvec3(0, 0, 0)};
    int lookAtObject = -1;  ///< index into SceneDesc::objects, or -1 to use lookAt
    bool lookAtGiven = false;  ///< rigs: look_at was given (else an orbit looks at its centre, a path ahead)
    Vec3Channel up{glm::dvec3(0, 1, 0)};
    ScalarChannel fov{40.0};  ///< vertical field of view, degrees
    // Depth of field (a thin lens): none while the lens radius is 0
    std::optional<ScalarChannel> aperture;     ///< f-number, with focalLength; or
    ScalarChannel focalLength{50.0};            ///< millimetres (only to turn the f-number into a radius)
    std::optional<ScalarChannel> lensRadius;   ///< scene units
    std::optional<ScalarChannel> focusDistance;  ///< along the view; default: the look-at point's distance
    int focusObject = -1;                       ///< keep this object's origin in focus instead
    int blades = 0;                             ///< polygonal bokeh with this many blades (0: round)
    ScalarChannel bladeRotation{0.0};           ///< degrees
    OrbitRig orbit;
    PathRig path;
    int gltfObject = -1;  ///< CameraRig::Gltf: the camera node's object (its origin, looking down its -Z, up its +Y)
};

using shapes::MeshData;

/// A shape in its own object space: one of the kinds in shapes/registry.hpp. Shapes are not animated;
/// objects move, turn and scale them. An Empty is no shape at all: the object is only a transform.
struct ShapeDesc {
    shapes::ShapeKinds kind{shapes::Sphere{}};

    template <typename K>
    K* as() { return std::get_if<K>(&kind); }
    template <typename K>
    const K* as() const { return std::get_if<K>(&kind); }
    bool isEmpty() const { return std::holds_alternative<shapes::Empty>(kind); }
    /// The triangles read from the shape's file, or null for shapes built from numbers.
    std::shared_ptr<const MeshData> mesh() const {
        return std::visit([](const auto& k) -> std::shared_ptr<const MeshData> {
            if constexpr (std::decay_t<decltype(k)>::kSource != shapes::MeshSource::None) return k.mesh;
            else return nullptr;
        }, kind);
    }
    bool operator==(const ShapeDesc& o) const { return kind == o.kind; }
};

/// A material: one of the kinds in materials/registry.hpp, each with its own animatable parameters.
struct MaterialDesc {
    std::string name;
    materials::MaterialKinds::Desc kind;  ///< default: diffuse
    MaterialTextures textures;            ///< parameters driven by image textures, and a normal map

    /// The kind's parameters, when it is \p K.
    template <typename K>
    K* as() { return std::get_if<K>(&kind); }
    template <typename K>
    const K* as() const { return std::get_if<K>(&kind); }
    /// The kind's `color` parameter (what an object's `color:` overrides), or null when it has none.
    ColorChannel* color();
    const ColorChannel* color() const { return const_cast<MaterialDesc*>(this)->color(); }
};

/// A camera of an imported glTF file (`camera: {gltf: MODEL/NAME}` picks one).
struct ModelCamera {
    std::string name;         ///< the file's name for it, or "camera N"
    int index = 0;            ///< in the file's cameras
    std::vector<int> objects; ///< the objects of the scene's nodes that carry it
    bool orthographic = false;
    double yfov = 0;          ///< perspective: vertical field of view, radians
    double aspectRatio = 0;   ///< perspective: width / height, 0 when the file gives none
};

struct ObjectDesc {
    std::string name;
    ShapeDesc shape;
    /// The object's own copy of its material, with the object's overrides (`color`) applied.
    MaterialDesc material;
    Vec3Channel position{glm::dvec3(0)};
    Vec3Channel rotation{glm::dvec3(0)};     ///< Euler degrees, X then Y then Z about the parent's axes
    std::optional<QuatChannel> orientation;  ///< replaces rotation when set
    Vec3Channel scale{glm::dvec3(1)};
    ScalarChannel visible{1.0};              ///< visible where >= 0.5; step interpolated
    int parent = -1;                         ///< index into SceneDesc::objects
    std::string gltf;                        ///< a glTF file whose nodes are imported as this empty's children
    ClipPlacement clip;                      ///< with gltf or model: which of its animations plays, and when
    std::vector<ClipInfo> clips;             ///< with gltf: the file's animations (filled by the import)
    std::vector<ModelCamera> cameras;        ///< with gltf: the file's cameras (filled by the import)
    /// An imported object whose model plays several clips mixed: its channels per clip (clips.hpp), which
    /// then place it instead of position, rotation, orientation and scale.
    std::shared_ptr<const ObjectClips> clipTracks;
    /// Morph targets and skin of a mesh shape whose vertices move (deform.hpp), or null for a rigid shape.
    std::shared_ptr<const Deformer> deformer;
};

/// A light: one of the kinds in lights/registry.hpp.
struct LightDesc {
    std::string name;
    lights::LightKinds::Desc kind;
    /// An object that carries the light (glTF's KHR_lights_punctual), or -1: its position and direction
    /// are then in that object's space, placed by its world transform at each time.
    int object = -1;

    template <typename K>
    K* as() { return std::get_if<K>(&kind); }
    template <typename K>
    const K* as() const { return std::get_if<K>(&kind); }
};

/// The environment: one of the kinds in environments/registry.hpp (default: constant black).
struct EnvironmentDesc {
    environments::EnvironmentKinds::Desc kind;

    template <typename K>
    K* as() { return std::get_if<K>(&kind); }
    template <typename K>
    const K* as() const { return std::get_if<K>(&kind); }
};

/// A whole scene.
struct SceneDesc {
    std::string sourcePath;  ///< the file it was loaded from, or empty
    RenderSettings render;
    CameraDesc camera;
    EnvironmentDesc environment;
    std::vector<MaterialDesc> materials;  ///< the named materials (objects hold copies)
    std::vector<LightDesc> lights;
    std::vector<ObjectDesc> objects;
    /// Load-time warnings, one line each (parts of a model file not imported), for the commands to print.
    std::vector<std::string> warnings;

    int findObject(const std::string& name) const;
};

}  // namespace keyray::scene
