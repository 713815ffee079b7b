#pragma once
/// \file
/// Light selection by a light tree (Conty Estevez and Kulla 2018, "Importance Sampling of Many Lights
/// with Adaptive Tree Splitting"), as pbrt-v4's BVHLightSampler builds and walks it: a binary tree over
/// the frame's bounded lights, each node holding the bounds of the lights below it (a box, a cone of
/// emission directions and their total power); from a shading point, each step down picks a child in
/// proportion to its importance (power over squared distance, times the cosines the cones allow at
/// best), so a light is chosen by how much it can send there. Infinite lights (environment, sun,
/// directional) are chosen beside the tree: each with probability 1 / (infinite lights + 1), the tree
/// taking the rest, as pbrt does. The pmf of a given light walks up from its leaf (every light knows
/// its leaf, every node its parent), so a BSDF ray's MIS weight uses the same probability the light
/// sample had. Built once per frame (LightSet is), deterministically: the same lights give the same
/// tree and the same choices.
///
/// The importance follows pbrt-v4's LightBounds::Importance (src/pbrt/lights.cpp; Apache License 2.0,
/// Copyright (c) 1998-2020 Matt Pharr, Wenzel Jakob and Greg Humphreys), with Cycles' one-sided
/// surface term: a shading normal n (non-zero) keeps only lights in front of the surface, as an opaque
/// surface sees them; a zero n (transmissive surfaces, media) weighs every direction alike.

#include <glm/vec3.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace keyray::render {

/// What the tree knows of a bounded light: where it can be, where it can emit, and how much.
struct LightBounds {
    glm::vec3 lo{0}, hi{0};  ///< world box of its emitting surface (a point: lo = hi)
    glm::vec3 axis{0, 0, 1};  ///< unit: the centre of its cone of normals (emission directions)
    float cosThetaO = -1;     ///< the cone of normals' half-angle: -1 for every direction
    float cosThetaE = 0;      ///< how far past its normals it emits: 0 (90 degrees) for a surface
    float phi = 0;            ///< emitted power (any consistent scale; only ratios matter)
    bool twoSided = false;    ///< it emits along -normals too

    glm::vec3 centre() const { return 0.5f * (lo + hi); }
    /// The importance of these lights at point p with normal n (zero n: no surface term): an upper
    /// bound on what they can send there, 0 only where they send nothing.
    float importance(const glm::vec3& p, const glm::vec3& n) const;
};

/// The union of two bounds (cones by Union of DirectionCone, as pbrt-v4); a zero-power side is ignored.
LightBounds unite(const LightBounds& a, const LightBounds& b);

/// A chosen light and the probability of choosing it.
struct SelectedLight {
    std::size_t index = 0;
    float pmf = 0;
};

class LightTree {
public:
    LightTree() = default;
    /// One entry per light of the set, in its order: its bounds, or nullopt for an infinite light.
    /// Lights of zero power are never chosen.
    explicit LightTree(const std::vector<std::optional<LightBounds>>& lights);

    /// Chooses a light for point p with normal n (zero: any direction) from u in [0, 1); nullopt when
    /// no light can light p.
    std::optional<SelectedLight> sample(const glm::vec3& p, const glm::vec3& n, float u) const;
    /// The probability that sample(p, n, .) chooses light \p index.
    float pmf(const glm::vec3& p, const glm::vec3& n, std::size_t index) const;
    /// The probability of each infinite light (the same for all of them; 0 when there is none).
    float infinitePmf() const { return infinite_.empty() ? 0 : infinitePmf_; }

    std::size_t nodeCount() const { return nodes_.size(); }
    std::size_t depth() const { return depth_; }

private:
    struct Node {
        LightBounds bounds;
        int parent = -1;
        int second = -1;     ///< inner: the second child (the first is the next node); -1 for a leaf
        std::size_t light = 0;  ///< leaf: the light
    };
    int build(std::vector<std::pair<std::size_t, LightBounds>>& lights, std::size_t begin, std::size_t end, int parent, std::size_t depth);

    std::vector<Node> nodes_;
    std::vector<std::size_t> infinite_;  ///< light indices
    std::vector<int> leafOf_;            ///< per light: its leaf, or -1 (infinite, or no power)
    std::vector<bool> isInfinite_;
    float infinitePmf_ = 0;
    std::size_t depth_ = 0;
};

}  // namespace keyray::render
