#include <keyray/render/light_tree.hpp>

#include <keyray/core/math.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace keyray::render {
namespace {

float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
float safeAcos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }

/// cos(max(0, a - b)) and sin(max(0, a - b)) of angles given by their sines and cosines.
float cosSubClamped(float sinA, float cosA, float sinB, float cosB) { return cosA > cosB ? 1 : cosA * cosB + sinA * sinB; }
float sinSubClamped(float sinA, float cosA, float sinB, float cosB) { return cosA > cosB ? 0 : sinA * cosB - cosA * sinB; }

/// The smallest cone holding cones (a, cosA) and (b, cosB) (pbrt-v4's Union of DirectionCone).
void uniteCones(const glm::vec3& a, float cosA, const glm::vec3& b, float cosB, glm::vec3& axis, float& cosTheta) {
    const float thetaA = safeAcos(cosA), thetaB = safeAcos(cosB), thetaD = safeAcos(glm::dot(a, b));
    axis = a;
    cosTheta = cosA;
    if (std::min(thetaD + thetaB, kPi) <= thetaA) return;
    axis = b;
    cosTheta = cosB;
    if (std::min(thetaD + thetaA, kPi) <= thetaB) return;
    const float thetaO = (thetaA + thetaD + thetaB) / 2;
    const glm::vec3 wr = glm::cross(a, b);
    cosTheta = -1;  // the whole sphere, unless a narrower cone is found
    if (thetaO >= kPi || glm::dot(wr, wr) == 0) return;
    // a rotated by thetaO - thetaA about wr (perpendicular to a), towards b
    const float thetaR = thetaO - thetaA;
    axis = glm::normalize(a * std::cos(thetaR) + glm::cross(glm::normalize(wr), a) * std::sin(thetaR));
    cosTheta = std::cos(thetaO);
}

float surfaceArea(const glm::vec3& d) { return 2 * (d.x * d.y + d.y * d.z + d.z * d.x); }

/// The surface area heuristic of a light tree split side (pbrt-v4's BVHLightSampler::EvaluateCost):
/// power x the solid angle its cones reach x its box's area, the box stretched along \p dim as the
/// node's box is flat across it. Boxes at least 1e-3 of the node's extent on every side, so that a row
/// or grid of point lights (flat boxes) still has costs to compare.
float splitCost(const LightBounds& b, const glm::vec3& nodeExtent, int dim) {
    const float thetaO = safeAcos(b.cosThetaO), thetaE = safeAcos(b.cosThetaE);
    const float thetaW = std::min(thetaO + thetaE, kPi);
    const float sinThetaO = safeSqrt(1 - b.cosThetaO * b.cosThetaO);
    const float mOmega = 2 * kPi * (1 - b.cosThetaO) +
                         kPi / 2 * (2 * thetaW * sinThetaO - std::cos(thetaO - 2 * thetaW) - 2 * thetaO * sinThetaO + b.cosThetaO);
    const float largest = std::max({nodeExtent.x, nodeExtent.y, nodeExtent.z});
    const float kr = nodeExtent[dim] > 0 ? largest / nodeExtent[dim] : 1;
    const glm::vec3 extent = glm::max(b.hi - b.lo, glm::vec3(1e-3f * largest));
    return b.phi * mOmega * kr * surfaceArea(extent);
}

}  // namespace

float LightBounds::importance(const glm::vec3& p, const glm::vec3& n) const {
    if (!(phi > 0)) return 0;
    // The squared distance to the centre, clamped as pbrt-v4 does so that points inside the box do not
    // blow up
    const glm::vec3 pc = centre();
    const glm::vec3 fromCentre = p - pc;
    const float distance2 = glm::dot(fromCentre, fromCentre);
    const float d2 = std::max({distance2, glm::length(hi - lo) / 2, 1e-12f});
    const glm::vec3 wi = distance2 > 0 ? fromCentre / std::sqrt(distance2) : axis;
    // The angle from the cone's axis to p, less the cone's half-angle, less what the box subtends
    float cosThetaW = glm::dot(axis, wi);
    if (twoSided) cosThetaW = std::fabs(cosThetaW);
    const float sinThetaW = safeSqrt(1 - cosThetaW * cosThetaW);
    const float radius2 = glm::dot(hi - pc, hi - pc);
    const float cosThetaB = distance2 <= radius2 ? -1 : safeSqrt(1 - radius2 / distance2);
    const float sinThetaB = safeSqrt(1 - cosThetaB * cosThetaB);
    const float sinThetaO = safeSqrt(1 - cosThetaO * cosThetaO);
    const float cosThetaX = cosSubClamped(sinThetaW, cosThetaW, sinThetaO, cosThetaO);
    const float sinThetaX = sinSubClamped(sinThetaW, cosThetaW, sinThetaO, cosThetaO);
    const float cosThetaP = cosSubClamped(sinThetaX, cosThetaX, sinThetaB, cosThetaB);
    if (cosThetaP <= cosThetaE) return 0;
    float result = phi * cosThetaP / d2;
    // The surface's cosine at best, one-sided: lights wholly behind the surface get nothing
    if (n != glm::vec3(0)) {
        const float cosThetaI = glm::dot(-wi, n);
        const float sinThetaI = safeSqrt(1 - cosThetaI * cosThetaI);
        result *= cosSubClamped(sinThetaI, cosThetaI, sinThetaB, cosThetaB);
    }
    return std::isfinite(result) ? std::max(result, 0.0f) : 0;
}

LightBounds unite(const LightBounds& a, const LightBounds& b) {
    if (!(a.phi > 0)) return b;
    if (!(b.phi > 0)) return a;
    LightBounds u;
    u.lo = glm::min(a.lo, b.lo);
    u.hi = glm::max(a.hi, b.hi);
    uniteCones(a.axis, a.cosThetaO, b.axis, b.cosThetaO, u.axis, u.cosThetaO);
    u.cosThetaE = std::min(a.cosThetaE, b.cosThetaE);
    u.phi = a.phi + b.phi;
    u.twoSided = a.twoSided || b.twoSided;
    return u;
}

LightTree::LightTree(const std::vector<std::optional<LightBounds>>& lights) : leafOf_(lights.size(), -1), isInfinite_(lights.size(), false) {
    std::vector<std::pair<std::size_t, LightBounds>> bounded;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (!lights[i]) {
            infinite_.push_back(i);
            isInfinite_[i] = true;
        } else if (lights[i]->phi > 0 && std::isfinite(lights[i]->phi)) {
            bounded.emplace_back(i, *lights[i]);
        }
    }
    if (!bounded.empty()) {
        nodes_.reserve(2 * bounded.size() - 1);
        build(bounded, 0, bounded.size(), -1, 0);
    }
    if (!infinite_.empty()) infinitePmf_ = 1.0f / float(infinite_.size() + (nodes_.empty() ? 0 : 1));
}

int LightTree::build(std::vector<std::pair<std::size_t, LightBounds>>& lights, std::size_t begin, std::size_t end, int parent, std::size_t depth) {
    const int index = int(nodes_.size());
    nodes_.push_back(Node{});
    nodes_[std::size_t(index)].parent = parent;
    depth_ = std::max(depth_, depth);
    if (end - begin == 1) {
        nodes_[std::size_t(index)].bounds = lights[begin].second;
        nodes_[std::size_t(index)].light = lights[begin].first;
        leafOf_[lights[begin].first] = index;
        return index;
    }
    // Split where the cost (pbrt-v4's modified surface area heuristic) of 12 buckets along each axis of
    // the centroids' box is least; else at the median of the longest axis; else in the middle
    LightBounds all;
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (std::size_t i = begin; i < end; ++i) {
        all = unite(all, lights[i].second);
        lo = glm::min(lo, lights[i].second.centre());
        hi = glm::max(hi, lights[i].second.centre());
    }
    constexpr int kBuckets = 12;
    const glm::vec3 nodeExtent = all.hi - all.lo;
    float bestCost = std::numeric_limits<float>::infinity();
    int bestDim = -1, bestBucket = -1;
    const auto bucketOf = [&](const LightBounds& b, int dim) {
        return std::min(kBuckets - 1, int(float(kBuckets) * (b.centre()[dim] - lo[dim]) / (hi[dim] - lo[dim])));
    };
    for (int dim = 0; dim < 3; ++dim) {
        if (!(hi[dim] > lo[dim])) continue;
        std::array<LightBounds, kBuckets> buckets{};
        for (std::size_t i = begin; i < end; ++i) {
            const int b = bucketOf(lights[i].second, dim);
            buckets[std::size_t(b)] = unite(buckets[std::size_t(b)], lights[i].second);
        }
        for (int split = 0; split < kBuckets - 1; ++split) {
            LightBounds below, above;
            for (int b = 0; b <= split; ++b) below = unite(below, buckets[std::size_t(b)]);
            for (int b = split + 1; b < kBuckets; ++b) above = unite(above, buckets[std::size_t(b)]);
            if (!(below.phi > 0) || !(above.phi > 0)) continue;
            const float cost = splitCost(below, nodeExtent, dim) + splitCost(above, nodeExtent, dim);
            if (cost > 0 && cost < bestCost) {
                bestCost = cost;
                bestDim = dim;
                bestBucket = split;
            }
        }
    }
    std::size_t mid = begin + (end - begin) / 2;
    if (bestDim >= 0) {
        mid = std::size_t(std::partition(lights.begin() + std::ptrdiff_t(begin), lights.begin() + std::ptrdiff_t(end),
                                         [&](const auto& light) { return bucketOf(light.second, bestDim) <= bestBucket; }) -
                          lights.begin());
    } else {
        const glm::vec3 extent = hi - lo;
        const int dim = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
        if (extent[dim] > 0)
            std::nth_element(lights.begin() + std::ptrdiff_t(begin), lights.begin() + std::ptrdiff_t(mid), lights.begin() + std::ptrdiff_t(end),
                             [&](const auto& a, const auto& b) { return a.second.centre()[dim] < b.second.centre()[dim]; });
    }
    if (mid == begin || mid == end) mid = begin + (end - begin) / 2;
    build(lights, begin, mid, index, depth + 1);
    const int second = build(lights, mid, end, index, depth + 1);
    Node& node = nodes_[std::size_t(index)];
    node.second = second;
    node.bounds = unite(nodes_[std::size_t(index) + 1].bounds, nodes_[std::size_t(second)].bounds);
    return index;
}

std::optional<SelectedLight> LightTree::sample(const glm::vec3& p, const glm::vec3& n, float u) const {
    // An infinite light, or the tree
    const float infiniteTotal = infinitePmf_ * float(infinite_.size());
    if (u < infiniteTotal) {
        const std::size_t i = std::min(infinite_.size() - 1, std::size_t(u / infinitePmf_));
        return SelectedLight{infinite_[i], infinitePmf_};
    }
    if (nodes_.empty()) return std::nullopt;
    u = std::min((u - infiniteTotal) / (1 - infiniteTotal), 0x1.fffffep-1f);
    float pmf = 1 - infiniteTotal;
    std::size_t index = 0;
    if (nodes_[0].second < 0 && !(nodes_[0].bounds.importance(p, n) > 0)) return std::nullopt;
    while (nodes_[index].second >= 0) {
        // Down to the child chosen by importance, u stretched back to [0, 1)
        const std::size_t children[2] = {index + 1, std::size_t(nodes_[index].second)};
        const float first = nodes_[children[0]].bounds.importance(p, n), second = nodes_[children[1]].bounds.importance(p, n);
        if (!(first + second > 0)) return std::nullopt;
        const float pFirst = first / (first + second);
        if (u < pFirst) {
            u = std::min(u / pFirst, 0x1.fffffep-1f);
            pmf *= pFirst;
            index = children[0];
        } else {
            u = std::min((u - pFirst) / (1 - pFirst), 0x1.fffffep-1f);
            pmf *= 1 - pFirst;
            index = children[1];
        }
    }
    if (!(pmf > 0)) return std::nullopt;
    return SelectedLight{nodes_[index].light, pmf};
}

float LightTree::pmf(const glm::vec3& p, const glm::vec3& n, std::size_t index) const {
    if (index >= leafOf_.size()) return 0;
    if (isInfinite_[index]) return infinitePmf_;
    int node = leafOf_[index];
    if (node < 0) return 0;
    float pmf = 1 - infinitePmf_ * float(infinite_.size());
    if (node == 0) return nodes_[0].bounds.importance(p, n) > 0 ? pmf : 0;
    // Up from the leaf: the probability of each step down
    while (nodes_[std::size_t(node)].parent >= 0) {
        const int parent = nodes_[std::size_t(node)].parent;
        const float first = nodes_[std::size_t(parent) + 1].bounds.importance(p, n);
        const float second = nodes_[std::size_t(nodes_[std::size_t(parent)].second)].bounds.importance(p, n);
        if (!(first + second > 0)) return 0;
        const float pFirst = first / (first + second);
        pmf *= node == parent + 1 ? pFirst : 1 - pFirst;
        node = parent;
    }
    return pmf;
}

}  // namespace keyray::render
