// The pbr material's BSDF (glTF 2.0 metallic-roughness): reciprocity, its delta lobes, and white
// furnace measurements of the energy that single-scattering GGX loses. Its sampling against its
// density (pdf consistency, chi-squared) is tested with the other BSDFs in test_sampling.cpp.

#include <keyray/render/bsdf.hpp>
#include <keyray/render/sampling.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace keyray::render {
namespace {

constexpr double kPiD = 3.14159265358979323846;

materials::Pbr::State pbr(glm::dvec3 base, double metallic, double roughness, double transmission = 0, double ior = 1.5) {
    materials::Pbr::State s;
    s.baseColor = base;
    s.metallic = metallic;
    s.roughness = roughness;
    s.transmission = transmission;
    s.ior = ior;
    return s;
}

glm::vec3 direction(double thetaDegrees, double phi, bool upper = true) {
    const double t = thetaDegrees * kPiD / 180;
    return glm::vec3(glm::dvec3(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi), (upper ? 1 : -1) * std::cos(t)));
}

/// Single-scattering GGX albedo of a white metal, E(mu, alpha) = integral of D G2 / (4 mu_o) over the
/// directions above the surface, by a deterministic rule independent of the BSDF code: in the
/// half-vector space, with h distributed as D(h) cos(theta_h) (u -> tan^2 theta_h = alpha^2 u / (1 - u)),
/// E = mean of G2 (wo.h) / (mu_o cos theta_h) over reflections that stay above the surface.
double whiteMetalAlbedoReference(double mu, double alpha) {
    constexpr int kU = 2000, kPhi = 256;
    const glm::dvec3 wo(std::sqrt(1 - mu * mu), 0, mu);
    auto lambda = [&](const glm::dvec3& w) {
        const double tan2 = (w.x * w.x + w.y * w.y) / (w.z * w.z);
        return 0.5 * (std::sqrt(1 + alpha * alpha * tan2) - 1);
    };
    double sum = 0;
    for (int i = 0; i < kU; ++i) {
        const double u = (i + 0.5) / kU, tanTheta = alpha * std::sqrt(u / (1 - u)), cosTheta = 1 / std::sqrt(1 + tanTheta * tanTheta);
        const double sinTheta = tanTheta * cosTheta;
        for (int j = 0; j < kPhi; ++j) {
            const double phi = 2 * kPiD * (j + 0.5) / kPhi;
            const glm::dvec3 h(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
            const double woh = glm::dot(wo, h);
            if (woh <= 0) continue;
            const glm::dvec3 wi = 2 * woh * h - wo;
            if (wi.z <= 0) continue;
            sum += woh / (mu * cosTheta * (1 + lambda(wo) + lambda(wi)));
        }
    }
    return sum / (double(kU) * kPhi);
}

/// The directional albedo of a BSDF (integral of f |cos| over all directions) by importance sampling:
/// the mean sample weight, and the standard error of that mean.
struct Albedo {
    glm::dvec3 mean{0};
    double sigma = 0;  // of the first channel
};
Albedo albedoOf(const Bsdf& bsdf, const glm::vec3& wo, int samples, std::uint64_t seed) {
    Rng rng(seed, 7, 0, 0);
    glm::dvec3 sum(0);
    double sum2 = 0;
    for (int i = 0; i < samples; ++i) {
        BsdfSample s;
        const glm::vec2 u = rng.uniform2();
        if (!bsdf.sample(wo, u, rng.uniform(), s)) continue;
        sum += glm::dvec3(s.weight);
        sum2 += double(s.weight.x) * double(s.weight.x);
    }
    Albedo a;
    a.mean = sum / double(samples);
    a.sigma = std::sqrt(std::max(0.0, sum2 / samples - a.mean.x * a.mean.x) / samples);
    return a;
}

TEST(Pbr, EvalIsReciprocal) {
    // f(wo, wi) |cos wi| / |cos wi| = f(wi, wo): eval() includes the cosine of its second direction
    Rng rng(11, 0, 0, 0);
    const std::vector<materials::Pbr::State> states = {pbr(glm::dvec3(0.8, 0.5, 0.2), 0, 0.3), pbr(glm::dvec3(0.9, 0.6, 0.3), 1, 0.6),
                                                       pbr(glm::dvec3(0.7), 0.4, 0.1, 0.5), pbr(glm::dvec3(0.6, 0.9, 0.4), 0.2, 1.0, 1.0, 1.8)};
    for (const auto& state : states) {
        const Bsdf bsdf(state);
        const bool transmits = bsdf.isTransmissive();
        int compared = 0;
        for (int i = 0; i < 2000; ++i) {
            const glm::vec3 wo = glm::normalize(cosineHemisphere(rng.uniform2()));
            glm::vec3 wi = cosineHemisphere(rng.uniform2());
            if (transmits && rng.uniform() < 0.5f) wi.z = -wi.z;
            if (wo.z < 1e-3f || std::fabs(wi.z) < 1e-3f) continue;
            const glm::vec3 forward = bsdf.eval(wo, wi) / std::fabs(wi.z), backward = bsdf.eval(wi, wo) / std::fabs(wo.z);
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(forward[k], backward[k], 2e-4f * (1 + forward[k])) << "wo " << wo.z << " wi " << wi.z;
            ++compared;
        }
        EXPECT_GT(compared, 1500);
    }
}

TEST(Pbr, FlagsFollowTheLobes) {
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 0, 0.5)).flags(), BsdfFlags::Reflection);
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 0, 0.5, 0.5)).flags(), BsdfFlags::Reflection | BsdfFlags::Transmission);
    // A smooth metal is a mirror: delta only; a smooth dielectric keeps its diffuse lobe
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 1, 0)).flags(), BsdfFlags::Reflection | BsdfFlags::Specular);
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 0, 0)).flags(), BsdfFlags::Reflection);
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 0, 0, 1)).flags(), BsdfFlags::Reflection | BsdfFlags::Transmission | BsdfFlags::Specular);
    // Transmission belongs to the dielectric: a metal lets nothing through
    EXPECT_EQ(Bsdf(pbr(glm::dvec3(1), 1, 0.5, 1)).flags(), BsdfFlags::Reflection);
}

TEST(Pbr, SmoothMetalIsAMirrorWithSchlickWeight) {
    const glm::dvec3 base(0.9, 0.6, 0.3);
    const Bsdf bsdf(pbr(base, 1, 0));
    const glm::vec3 wo = direction(50, 0.4);
    BsdfSample s;
    ASSERT_TRUE(bsdf.sample(wo, {0.3f, 0.7f}, 0.5f, s));
    EXPECT_TRUE(s.specular);
    EXPECT_NEAR(s.wi.x, -wo.x, 1e-6);
    EXPECT_NEAR(s.wi.y, -wo.y, 1e-6);
    EXPECT_NEAR(s.wi.z, wo.z, 1e-6);
    const double m = std::pow(1 - std::cos(50 * kPiD / 180), 5);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.weight[k], base[k] + (1 - base[k]) * m, 1e-5);
    EXPECT_EQ(bsdf.pdf(wo, s.wi), 0.0f);
    EXPECT_EQ(bsdf.eval(wo, s.wi), glm::vec3(0));
}

TEST(Pbr, SmoothDielectricMixesAMirrorAndItsDiffuseLobe) {
    // Roughness 0, metallic 0: some samples are the delta mirror (flagged specular), the others the
    // diffuse lobe, whose pdf() is its selection probability times cos / pi
    const Bsdf bsdf(pbr(glm::dvec3(0.5), 0, 0));
    const glm::vec3 wo = direction(30, 1.0);
    Rng rng(3, 0, 0, 0);
    int mirror = 0, diffuse = 0;
    for (int i = 0; i < 4000; ++i) {
        BsdfSample s;
        ASSERT_TRUE(bsdf.sample(wo, rng.uniform2(), rng.uniform(), s));
        if (s.specular) {
            ++mirror;
            EXPECT_NEAR(s.wi.z, wo.z, 1e-6);
        } else {
            ++diffuse;
            EXPECT_NEAR(s.pdf, bsdf.pdf(wo, s.wi), 1e-5 * s.pdf);
            EXPECT_NEAR(bsdf.pdf(wo, s.wi) / (s.wi.z / kPiD), bsdf.pdf(wo, wo) / (wo.z / kPiD), 1e-4);
        }
    }
    EXPECT_GT(mirror, 100);
    EXPECT_GT(diffuse, 1000);
}

TEST(Pbr, SmoothThinWallLetsLightStraightThroughFromEitherSide) {
    const glm::dvec3 base(0.2, 0.6, 0.9);
    const Bsdf bsdf(pbr(base, 0, 0, 1, 1.5));
    for (bool front : {true, false}) {
        const glm::vec3 wo = direction(40, 2.0, front);
        const float f = (1.5f - 1) / (1.5f + 1), f0 = f * f, m = std::pow(1 - std::fabs(wo.z), 5.0f), fresnel = f0 + (1 - f0) * m;
        int through = 0, reflected = 0;
        double weightThrough = 0;
        Rng rng(front ? 5 : 6, 0, 0, 0);
        for (int i = 0; i < 20000; ++i) {
            BsdfSample s;
            ASSERT_TRUE(bsdf.sample(wo, rng.uniform2(), rng.uniform(), s));
            ASSERT_TRUE(s.specular);
            if (s.wi.z * wo.z < 0) {
                ++through;
                EXPECT_NEAR(glm::distance(s.wi, -wo), 0, 1e-6) << "a thin wall does not bend light";
                weightThrough += s.weight.z;
            } else {
                ++reflected;
                EXPECT_NEAR(s.wi.z, wo.z, 1e-6);
            }
        }
        // Expected throughput through the wall: (1 - F) x base colour, whatever the lobe choice
        EXPECT_NEAR(weightThrough / 20000, (1 - fresnel) * base.z, 0.01);
        EXPECT_GT(reflected, 0);
        EXPECT_GT(through, reflected);
    }
}

TEST(Pbr, ALobeOfProbabilityZeroIsNeverChosen) {
    // uLobe just below 1: with no transmission lobe the sample must not fall into it by rounding (its
    // weight would be 0 / 0); the same for smooth and rough, dielectric and metal
    for (const auto& state : {pbr(glm::dvec3(0.5), 0, 0), pbr(glm::dvec3(0.5), 0, 0.5), pbr(glm::dvec3(0.5), 1, 0),
                              pbr(glm::dvec3(0.5), 0.3, 0.2)}) {
        const Bsdf bsdf(state);
        for (float uLobe : {0.0f, 0.5f, 0.99999994f}) {
            BsdfSample s;
            if (!bsdf.sample(direction(30, 0.5), {0.3f, 0.6f}, uLobe, s)) continue;
            EXPECT_GT(s.wi.z, 0) << "uLobe " << uLobe;
            EXPECT_TRUE(std::isfinite(s.weight.x) && std::isfinite(s.weight.y) && std::isfinite(s.weight.z)) << "uLobe " << uLobe;
        }
    }
}

TEST(Pbr, EmissionIsColourTimesStrength) {
    materials::Pbr kind;
    kind.emission = scene::ColorChannel(glm::dvec3(1, 0.5, 0.25));
    kind.emissionStrength = scene::ScalarChannel(4.0);
    const materials::Pbr::State s = kind.evaluate(0);
    EXPECT_EQ(s.emission(), glm::dvec3(4, 2, 1));
    EXPECT_TRUE(s.emitsBothSides());
    EXPECT_EQ(materials::Pbr::State{}.emission(), glm::dvec3(0));
}

// --- White furnace: the energy that single-scattering GGX loses ---

constexpr double kRoughness[] = {0.1, 0.25, 0.5, 0.75, 1.0};
constexpr double kCosines[] = {1.0, 0.7, 0.4, 0.1};

TEST(PbrFurnace, WhiteMetalReflectsTheSingleScatteringAlbedo) {
    // Metallic 1, base colour 1 (F = 1): the specular lobe alone. Its albedo by sampling must match
    // the deterministic reference, never exceed 1, and fall with roughness; the numbers are the
    // energy-loss table in docs/rendering.md
    std::printf("white metal: energy lost by single-scattering GGX (1 - E), rows roughness, columns cos(theta_o)\n");
    for (double roughness : kRoughness) {
        std::printf("  roughness %.2f:", roughness);
        for (double mu : kCosines) {
            const Bsdf bsdf(pbr(glm::dvec3(1), 1, roughness));
            const glm::vec3 wo(float(std::sqrt(1 - mu * mu)), 0, float(mu));
            const Albedo sampled = albedoOf(bsdf, wo, 100000, std::uint64_t(roughness * 100 + mu * 10));
            const double reference = whiteMetalAlbedoReference(mu, roughness * roughness);
            EXPECT_NEAR(sampled.mean.x, reference, 5 * sampled.sigma + 2e-3) << "roughness " << roughness << ", cos " << mu;
            EXPECT_LE(reference, 1 + 1e-3);
            EXPECT_NEAR(sampled.mean.x, sampled.mean.y, 1e-6);  // white in, white out
            std::printf(" %.3f", 1 - reference);
        }
        std::printf("\n");
    }
    // Closed-form bounds: seen head-on, a reflection stays above the horizon only for half vectors within
    // 45 degrees of the normal, whose share of D(h) cos(theta_h) is 1 / (1 + alpha^2), and G2 < 1 takes
    // more; at roughness 0.1 (alpha 0.01) almost nothing is lost
    EXPECT_GT(whiteMetalAlbedoReference(1.0, 0.01), 0.999);
    EXPECT_LT(whiteMetalAlbedoReference(1.0, 1.0), 0.5);
    EXPECT_LT(whiteMetalAlbedoReference(1.0, 0.25), 1 / (1 + 0.25 * 0.25));
}

TEST(PbrFurnace, WhiteDielectricConservesEnergyUnlessGrazing) {
    // Metallic 0, base colour 1, ior 1.5: diffuse weighted by 1 - F(v.h) plus the specular lobe
    // weighted by F(v.h), as the spec's fresnel_mix. Seen along the normal the total is at most 1;
    // at grazing angles the spec's model gains energy (the diffuse lobe's half vectors see a smaller
    // Fresnel term than the specular lobe's): the table in docs/rendering.md, printed here as 1 - albedo
    std::printf("white dielectric (ior 1.5): energy lost (1 - albedo), rows roughness, columns cos(theta_o)\n");
    for (double roughness : {0.0, 0.1, 0.25, 0.5, 0.75, 1.0}) {
        std::printf("  roughness %.2f:", roughness);
        for (double mu : kCosines) {
            const Bsdf bsdf(pbr(glm::dvec3(1), 0, roughness));
            const glm::vec3 wo(float(std::sqrt(1 - mu * mu)), 0, float(mu));
            const Albedo a = albedoOf(bsdf, wo, 100000, std::uint64_t(roughness * 100 + mu * 10) + 1000);
            if (mu == 1.0) {
                EXPECT_LE(a.mean.x, 1 + 5 * a.sigma) << "roughness " << roughness;
            }
            EXPECT_LT(a.mean.x, 1.6) << "roughness " << roughness << ", cos " << mu;
            EXPECT_GT(a.mean.x, 0.95) << "roughness " << roughness << ", cos " << mu;
            std::printf(" %.3f", 1 - a.mean.x);
        }
        std::printf("\n");
    }
}

TEST(PbrFurnace, DiffuseLobeAloneIsLambertTimesOneMinusFresnel) {
    // Roughness 0 makes the specular lobe a delta, so eval() is the diffuse lobe alone: its albedo by
    // quadrature over the hemisphere is below Lambert's 1 by the Fresnel weighting; with the mirror's
    // F(mu_o) added, the total exceeds 1 at grazing angles (printed; docs/rendering.md)
    std::printf("smooth white dielectric: diffuse lobe albedo + mirror F(mu_o), columns cos(theta_o)\n");
    for (double ior : {1.0, 1.5}) {
        const Bsdf bsdf(pbr(glm::dvec3(1), 0, 0, 0, ior));
        const double f0 = std::pow((ior - 1) / (ior + 1), 2);
        for (double mu : kCosines) {
            const glm::vec3 wo(float(std::sqrt(1 - mu * mu)), 0, float(mu));
            double diffuse = 0;
            constexpr int kTheta = 400, kPhi = 200;
            for (int i = 0; i < kTheta; ++i)
                for (int j = 0; j < kPhi; ++j) {
                    // Uniform in cos(theta): d omega = d cos d phi
                    const double c = (i + 0.5) / kTheta, sn = std::sqrt(1 - c * c), phi = 2 * kPiD * (j + 0.5) / kPhi;
                    diffuse += bsdf.eval(wo, glm::vec3(float(sn * std::cos(phi)), float(sn * std::sin(phi)), float(c))).x;
                }
            diffuse *= 2 * kPiD / (kTheta * kPhi);
            const double mirror = f0 + (1 - f0) * std::pow(1 - mu, 5);
            EXPECT_LE(diffuse, 1 - f0 + 1e-3) << "ior " << ior << ", cos " << mu;
            EXPECT_GT(diffuse, ior == 1.0 ? 0.95 : 0.88) << "ior " << ior << ", cos " << mu;
            if (mu == 1.0) {
                EXPECT_LE(diffuse + mirror, 1 + 1e-3) << "ior " << ior;
            }
            std::printf(" %.3f + %.3f", diffuse, mirror);
        }
        std::printf("  (ior %.1f)\n", ior);
    }
}

}  // namespace
}  // namespace keyray::render
