#include <keyray/scene/clips.hpp>

#include <keyray/core/text.hpp>
#include <keyray/scene/assimp_import.hpp>
#include <keyray/scene/gltf_import.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace keyray::scene {

double ClipMix::clipTime(std::size_t i, double t) const {
    const ClipLayer& layer = layers[i];
    const double length = lengths[i];
    const double u = (t - layer.offset) * layer.speed;
    if (!(u > 0) || !(length > 0)) return 0;
    if (layer.repeats > 0 && u >= layer.repeats * length) return length;
    return std::fmod(u, length);
}

std::vector<double> ClipMix::weights(double t) const {
    std::vector<double> w(layers.size());
    double largest = 0, sum = 0;
    for (std::size_t i = 0; i < layers.size(); ++i) largest = std::max(largest, w[i] = std::max(0.0, layers[i].weight.value(t)));
    // Scaled by the largest first, so that weights near the largest double do not sum to infinity
    if (largest > 0 && std::isfinite(largest))
        for (double& x : w) sum += x /= largest;
    if (!(sum > 0)) {
        // Not reachable from a scene file (checkBlendWeights): the first clip alone
        std::fill(w.begin(), w.end(), 0.0);
        if (!w.empty()) w[0] = 1;
        return w;
    }
    for (double& x : w) x /= sum;
    return w;
}

glm::dquat trackRotation(const ClipTrack& track, double u) {
    if (track.orientation) return track.orientation->value(u);
    // X, then Y, then Z, about the parent's axes (localTransform's order): q = qz qy qx
    const glm::dvec3 r = glm::radians(track.rotation.value(u));
    return glm::angleAxis(r.z, glm::dvec3(0, 0, 1)) * glm::angleAxis(r.y, glm::dvec3(0, 1, 0)) * glm::angleAxis(r.x, glm::dvec3(1, 0, 0));
}

ClipPose mixedPose(const ObjectClips& clips, double t) {
    const ClipMix& mix = *clips.mix;
    const std::vector<double> w = mix.weights(t);
    ClipPose pose;
    pose.position = glm::dvec3(0);
    pose.scale = glm::dvec3(0);
    glm::dquat sum(0, 0, 0, 0);
    std::optional<glm::dquat> hemisphere;
    for (std::size_t i = 0; i < w.size(); ++i) {
        if (w[i] == 0) continue;
        const ClipTrack& track = clips.tracks[i];
        const double u = mix.clipTime(i, t);
        pose.position += w[i] * track.position.value(u);
        pose.scale += w[i] * track.scale.value(u);
        const glm::dquat q = glm::normalize(trackRotation(track, u));
        if (!hemisphere) hemisphere = q;
        sum += (glm::dot(q, *hemisphere) < 0 ? -w[i] : w[i]) * q;
    }
    const double norm = glm::length(sum);
    pose.rotation = norm > 1e-12 ? sum / norm : hemisphere.value_or(glm::dquat(1, 0, 0, 0));
    return pose;
}

std::optional<ClipProblem> placeSequence(std::vector<ClipLayer>& layers, const std::vector<double>& lengths, double start) {
    const double forever = std::numeric_limits<double>::infinity();
    std::vector<double> duration(layers.size());
    for (std::size_t k = 0; k < layers.size(); ++k) {
        duration[k] = layers[k].repeats == 0 ? forever : layers[k].repeats * lengths[k] / layers[k].speed;
        if (layers[k].repeats == 0 && k + 1 < layers.size()) return ClipProblem{k, "loop", "a clip that loops forever must be the last of the list"};
        if (!(duration[k] > 0)) return ClipProblem{k, "clip", "a clip of a list must last: this one has no length (no animation, or keys at time 0 only)"};
    }
    double begin = start;
    for (std::size_t k = 0; k < layers.size(); ++k) {
        const double fadeIn = k > 0 ? layers[k].blend : 0;
        const double fadeOut = k + 1 < layers.size() ? layers[k + 1].blend : 0;
        if (k == 0 && layers[k].blend != 0) return ClipProblem{k, "blend", "the first clip of a list has nothing to blend from"};
        if (!(fadeIn >= 0) || !std::isfinite(fadeIn)) return ClipProblem{k, "blend", "a blend is seconds of cross-fade: expected a number of 0 or more"};
        if (fadeIn > duration[k - (k > 0)] || fadeIn > duration[k])
            return ClipProblem{k, "blend", "a " + formatNumber(fadeIn) + " s cross-fade is longer than the clip " + (fadeIn > duration[k] ? "it fades to" : "it fades from") +
                                         " (" + formatNumber(std::min(duration[k - 1], duration[k])) + " s)"};
        if (fadeIn + fadeOut > duration[k])
            return ClipProblem{k + 1, "blend", "the cross-fades into and out of clip " + std::to_string(k) + " ('" + layers[k].animation + "') overlap (" + formatNumber(fadeIn) + " + " + formatNumber(fadeOut) +
                                             " s in a clip of " + formatNumber(duration[k]) + " s)"};
        if (k > 0) begin -= fadeIn;
        layers[k].offset = begin;
        // Weight 1 while the clip plays alone, linear ramps over the fades, 0 before and after
        std::vector<anim::Key<double>> keys;
        if (k > 0) keys.push_back({begin, 0.0, {}, {}, {}, {}, {}}), keys.push_back({begin + fadeIn, 1.0, {}, {}, {}, {}, {}});
        const double end = begin + duration[k];
        if (k + 1 < layers.size()) keys.push_back({end - fadeOut, 1.0, {}, {}, {}, {}, {}}), keys.push_back({end, 0.0, {}, {}, {}, {}, {}});
        // A fade of 0 s is a jump: the two keys at one time (keep one of the 1 keys where both fades are 0)
        if (keys.size() == 4 && keys[1].time == keys[2].time) keys.erase(keys.begin() + 2);
        layers[k].weight = keys.empty() ? anim::ScalarChannel(1.0) : anim::ScalarChannel(keys, {anim::Interpolation::Linear, anim::Extrapolation::Hold, anim::Extrapolation::Hold});
        begin = end;
    }
    return std::nullopt;
}

std::optional<ClipProblem> checkBlendWeights(const std::vector<ClipLayer>& layers) {
    std::vector<double> times;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        const anim::ScalarChannel& w = layers[i].weight;
        for (const auto& key : w.keys()) {
            if (!(key.value >= 0)) return ClipProblem{i, "weight", "a clip's weight must be 0 or more, not " + formatNumber(key.value)};
            if (!std::isfinite(key.value)) return ClipProblem{i, "weight", "a clip's weight must be finite"};
            const anim::Interpolation kind = anim::segmentInterpolation(key, w.options());
            if (w.keys().size() > 1 && kind != anim::Interpolation::Linear && kind != anim::Interpolation::Step)
                return ClipProblem{i, "weight", "an animated clip weight takes linear or step keys (a curve could dip below 0)"};
            times.push_back(key.time);
        }
        if (w.keys().size() > 1 && (w.options().before != anim::Extrapolation::Hold || w.options().after != anim::Extrapolation::Hold))
            return ClipProblem{i, "weight", "an animated clip weight holds its ends (extrapolate: hold)"};
    }
    // Each weight is piecewise linear (or constant) between the key times: the sum's least value is at one
    for (double t : times) {
        double sum = 0;
        for (const ClipLayer& layer : layers) sum += layer.weight.value(t);
        // The left limit too, where a key time is a jump or a step
        double left = 0;
        for (const ClipLayer& layer : layers) left += layer.weight.value(std::nextafter(t, -std::numeric_limits<double>::infinity()));
        if (!(sum > 0) || !(left > 0))
            return ClipProblem{0, "", "the clips' weights sum to 0 at time " + formatNumber(t) + " s: at least one must be above 0 at every time"};
    }
    return std::nullopt;
}

std::vector<ObjectDesc> mixClips(const ClipPlacement& placement,
                                 const std::function<std::vector<ObjectDesc>(std::size_t layer, double& length)>& importLayer) {
    auto mix = std::make_shared<ClipMix>();
    mix->layers = placement.layers;
    std::vector<std::vector<ObjectDesc>> imports;
    for (std::size_t i = 0; i < mix->layers.size(); ++i) {
        double length = 0;
        try {
            imports.push_back(importLayer(i, length));
        } catch (const ClipError& e) {
            throw ClipError(e.what(), i, e.key());
        }
        mix->lengths.push_back(length);
        if (imports.back().size() != imports.front().size())
            throw Error(ErrorKind::Internal, "a model's imports for two of its clips differ in their objects");
    }
    if (placement.mix == ClipPlacement::Mix::Sequence) {
        if (const auto problem = placeSequence(mix->layers, mix->lengths, placement.offset)) throw ClipError(problem->message, problem->layer, problem->key);
    }

    std::vector<ObjectDesc> objects = std::move(imports.front());
    // Deformers shared alike in every import stay shared
    std::map<std::vector<const Deformer*>, std::shared_ptr<const Deformer>> deformers;
    for (std::size_t k = 0; k < objects.size(); ++k) {
        auto clips = std::make_shared<ObjectClips>();
        clips->mix = mix;
        std::vector<const Deformer*> sources;
        for (std::size_t i = 0; i < imports.size(); ++i) {
            const ObjectDesc& o = i == 0 ? objects[k] : imports[i][k];
            clips->tracks.push_back({o.position, o.rotation, o.orientation, o.scale});
            sources.push_back(o.deformer.get());
        }
        objects[k].clipTracks = clips;
        if (!objects[k].deformer || !objects[k].deformer->morph) continue;
        auto& mixed = deformers[sources];
        if (!mixed) {
            auto d = std::make_shared<Deformer>(*objects[k].deformer);
            d->mix = mix;
            for (std::size_t i = 0; i < imports.size(); ++i) d->layerWeights.push_back(sources[i] ? sources[i]->weights : std::vector<anim::ScalarChannel>{});
            d->weights.clear();
            mixed = d;
        }
        objects[k].deformer = mixed;
    }
    return objects;
}

std::optional<std::size_t> findClip(const std::vector<std::string>& names, const std::string& animation) {
    for (std::size_t a = 0; a < names.size(); ++a)
        if (names[a] == animation) return a;
    for (std::size_t a = 0; a < names.size(); ++a)
        if ("clip" + std::to_string(a) == animation || std::to_string(a) == animation) return a;
    return std::nullopt;
}

std::vector<ObjectDesc> importModel(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex,
                                    const ClipPlacement& placement, std::vector<ClipInfo>* clips, std::vector<std::string>* warnings,
                                    std::vector<LightDesc>* lights, std::vector<ModelCamera>* cameras) {
    const std::string ext = lowerExtension(path);
    const bool gltf = ext == ".gltf" || ext == ".glb";
    std::vector<ClipInfo> infos;
    if (!gltf) {
        // Assimp's clips, by their names (or clip<N>), as importAssimp chooses them
        const std::vector<ModelClip> files = assimpClips(path);
        for (std::size_t a = 0; a < files.size(); ++a) infos.push_back({files[a].name, files[a].seconds, false});
    }
    auto playing = [&](const std::string& animation) -> ClipInfo* {
        if (animation == "none" || infos.empty()) return nullptr;
        if (animation.empty()) return &infos[0];
        std::vector<std::string> names;
        for (const ClipInfo& info : infos) names.push_back(info.name);
        const std::optional<std::size_t> a = findClip(names, animation);
        return a ? &infos[*a] : nullptr;
    };
    std::vector<ObjectDesc> objects;
    const bool placed = placement.speed != 1 || placement.offset != 0 || placement.loop;
    if (placement.mix == ClipPlacement::Mix::One && (gltf || !placed)) {
        objects = gltf ? importGltf(path, prefix, parentIndex, firstIndex, placement, &infos, warnings, lights, cameras)
                       : importAssimp(path, prefix, parentIndex, firstIndex, placement.animation);
        if (ClipInfo* clip = gltf ? nullptr : playing(placement.animation)) clip->playing = true;
    } else {
        // Several clips, or one placed clip of a format whose importer does not place clips: a mix
        ClipPlacement mix = placement;
        if (mix.mix == ClipPlacement::Mix::One) {
            ClipLayer layer;
            layer.animation = placement.animation;
            layer.speed = placement.speed;
            layer.offset = placement.offset;
            layer.repeats = placement.loop ? 0 : 1;
            mix.mix = ClipPlacement::Mix::Blend;
            mix.layers = {layer};
        }
        std::vector<bool> plays;
        objects = mixClips(mix, [&](std::size_t i, double& length) {
            const std::string& animation = mix.layers[i].animation;
            std::vector<ObjectDesc> layer;
            if (gltf) {
                std::vector<ClipInfo> layerInfos;
                ClipPlacement alone;
                alone.animation = animation;
                // The lights and cameras of the first import, whose objects are the mix's
                layer = importGltf(path, prefix, parentIndex, firstIndex, alone, &layerInfos, i == 0 ? warnings : nullptr,
                                   i == 0 ? lights : nullptr, i == 0 ? cameras : nullptr);
                if (i == 0) infos = layerInfos;
                for (std::size_t a = 0; a < layerInfos.size(); ++a)
                    if (layerInfos[a].playing) {
                        length = layerInfos[a].length;
                        infos[a].playing = true;
                    }
            } else {
                layer = importAssimp(path, prefix, parentIndex, firstIndex, animation);
                if (ClipInfo* clip = playing(animation)) {
                    length = clip->length;
                    clip->playing = true;
                }
            }
            return layer;
        });
    }
    if (clips) *clips = infos;
    return objects;
}

}  // namespace keyray::scene
