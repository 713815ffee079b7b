#pragma once
/// \file
/// Animation clips of imported models, format-neutral: which clip of a model plays, and where it sits in
/// the scene's timeline. An importer (glTF, Assimp) maps a clip's key times t to the scene's
/// offset + t / speed (tangents, per second, times speed) and, with loop, repeats it with the clip's
/// length as the period.
///
/// Several clips on one model (a list played one after the other with cross-fades, or a weighted blend)
/// are a ClipMix: each clip is a layer with its own timing and a weight over scene time, and every
/// object of the model holds its channels in each layer (ObjectClips, in clip time). The pose at a scene
/// time is the layers' poses mixed with the normalised weights, as Blender's NLA (replace strips) and
/// three.js' AnimationMixer mix them:
///   translation and scale: sum_i w_i v_i;
///   rotation: sum_i w_i s_i q_i normalised, s_i = +-1 putting q_i in the hemisphere of the first layer
///             with a weight (for two clips this is nlerp, equal to slerp at 50/50 and at the ends);
///   morph weights: sum_i w_i m_i.
/// A layer that does not animate a value contributes its rest value, so the weights always sum to 1.

#include <keyray/anim/channel.hpp>
#include <keyray/anim/quaternion_channel.hpp>
#include <keyray/core/error.hpp>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace keyray::scene {

struct ObjectDesc;
struct LightDesc;
struct ModelCamera;

/// One clip of a list or a blend (`animation: [{clip, speed, loop, blend}]`, `{blend: [{clip, weight,
/// speed, offset, loop}]}`).
struct ClipLayer {
    std::string animation;  ///< the clip's name, or its index as text; empty: the file's first
    double speed = 1;       ///< clip seconds per scene second (> 0)
    double offset = 0;      ///< scene time at which the clip's time 0 plays
    int repeats = 1;        ///< times the clip plays before its last pose is held; 0: forever
    double blend = 0;       ///< in a list: seconds of cross-fade from the clip before
    anim::ScalarChannel weight{1.0};  ///< relative weight over scene time (>= 0)
};

/// How one animation clip of a model is placed in the scene's timeline (`gltf: {file, animation, speed,
/// offset, loop}`).
struct ClipPlacement {
    std::string animation;  ///< the clip's name, or its index as text; empty: the first; "none": no animation
    double speed = 1;       ///< clip seconds per scene second (> 0)
    double offset = 0;      ///< scene time (seconds from the first frame) at which the clip's time 0 plays
    bool loop = false;      ///< repeat the clip after its end, period = its length
    /// Several clips: a list (one after the other) or a blend (all at once); empty: only `animation` plays.
    enum class Mix { One, Sequence, Blend } mix = Mix::One;
    std::vector<ClipLayer> layers;  ///< with Sequence or Blend: the clips, in the scene file's order
};

/// A clip of a model, as `keyray validate` lists it.
struct ClipInfo {
    std::string name;     ///< the file's name for it, or "animation N"
    double length = 0;    ///< seconds: the latest key time of any of its channels
    bool playing = false; ///< the clip the scene plays
};

/// A clip that does not fit: an animation the model file does not have (an unknown name or index), or a
/// list's cross-fade that does not fit. The loader locates it at the scene's value: the `animation`
/// value, or \p key ("clip", "blend") of the clip's place \p layer in a list or blend.
class ClipError : public Error {
public:
    explicit ClipError(const std::string& message, std::size_t layer = 0, std::string key = "clip")
        : Error(ErrorKind::Data, message), layer_(layer), key_(std::move(key)) {}
    std::size_t layer() const { return layer_; }
    const std::string& key() const { return key_; }

private:
    std::size_t layer_;
    std::string key_;
};

/// The clips that play together on one model, their timing and weights; shared by its objects.
struct ClipMix {
    std::vector<ClipLayer> layers;  ///< offsets and weights in scene time (a list's already placed)
    std::vector<double> lengths;    ///< seconds of clip time, one per layer

    /// Layer \p i's clip time at scene time \p t: held at 0 before its offset, wrapped by its length
    /// while it repeats, held at its end after its last repeat.
    double clipTime(std::size_t i, double t) const;
    /// The layers' weights at \p t, normalised to sum 1 (negative values count as 0).
    std::vector<double> weights(double t) const;
};

/// The channels of one object in one layer, in the layer's clip time.
struct ClipTrack {
    anim::Vec3Channel position{glm::dvec3(0)};
    anim::Vec3Channel rotation{glm::dvec3(0)};  ///< Euler degrees, as ObjectDesc::rotation
    std::optional<anim::QuatChannel> orientation;
    anim::Vec3Channel scale{glm::dvec3(1)};
};

/// An object of a model whose clips mix: its track in each layer of the mix.
struct ObjectClips {
    std::shared_ptr<const ClipMix> mix;
    std::vector<ClipTrack> tracks;  ///< one per layer
};

/// The mixed local pose of an object at scene time \p t.
struct ClipPose {
    glm::dvec3 position{0};
    glm::dquat rotation{1, 0, 0, 0};
    glm::dvec3 scale{1};
};
ClipPose mixedPose(const ObjectClips& clips, double t);

/// The rotation of a track at clip time \p u (its orientation, else its Euler angles).
glm::dquat trackRotation(const ClipTrack& track, double u);

/// What does not fit in a list or a blend: the clip's place, the key at fault, why.
struct ClipProblem {
    std::size_t layer = 0;
    std::string key;
    std::string message;
};

/// Places a list's layers one after the other from \p start: layer k + 1 starts `blend` seconds before
/// layer k ends, and the weights cross-fade linearly over that time (a jump where blend is 0). Each
/// layer's offset and weight are set; a layer that repeats forever must be the last. Returns the first
/// blend that does not fit (negative, longer than a clip it fades between, or overlapping the next fade),
/// or nothing.
std::optional<ClipProblem> placeSequence(std::vector<ClipLayer>& layers, const std::vector<double>& lengths, double start);

/// Checks a blend's weights: every key >= 0, linear or step keys with held ends (so that the sum at any
/// time is at least its least value at a key), and a sum above 0 at every key time. Returns the first
/// problem (key "weight"; "" for a sum of 0), or nothing.
std::optional<ClipProblem> checkBlendWeights(const std::vector<ClipLayer>& layers);

/// A model's objects with \p placement's clips mixed: \p importLayer(i, length) imports the model with
/// layer i's clip alone at clip time (speed 1, offset 0, no loop) and sets \p length to the clip's
/// length; every import must give the same objects. The first import's objects are returned, each with
/// an ObjectClips (ObjectDesc::clipTracks), and each deforming mesh's morph weights per layer.
/// A list's layers are placed (placeSequence); a blend's weights are the caller's to check
/// (checkBlendWeights). A ClipError of layer i's import is thrown again with its layer set.
std::vector<ObjectDesc> mixClips(const ClipPlacement& placement,
                                 const std::function<std::vector<ObjectDesc>(std::size_t layer, double& length)>& importLayer);

/// Which of a model's clips, named \p names in the file's order, a scene's `animation` value chooses: by
/// name first, then by index (`2`, or `clip2` as unnamed clips are listed); none when nothing matches.
std::optional<std::size_t> findClip(const std::vector<std::string>& names, const std::string& animation);

/// The objects of any model file keyray imports (glTF by importGltf, the rest by importAssimp: see their
/// headers for \p prefix, \p parentIndex and \p firstIndex) with \p placement's clips: one placed clip,
/// or a list or blend mixed by mixClips. \p clips, when given, receives the file's clips with their
/// lengths, those that play marked. An animation the file lacks is a ClipError. \p lights and \p cameras,
/// when given, receive a glTF file's lights and cameras (importGltf). Throws keyray::Error.
std::vector<ObjectDesc> importModel(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex,
                                    const ClipPlacement& placement, std::vector<ClipInfo>* clips = nullptr,
                                    std::vector<std::string>* warnings = nullptr, std::vector<LightDesc>* lights = nullptr,
                                    std::vector<ModelCamera>* cameras = nullptr);

}  // namespace keyray::scene
