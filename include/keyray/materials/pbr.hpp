#pragma once
/// \file
/// `type: pbr`: the glTF 2.0 metallic-roughness material (glTF 2.0 specification, Appendix B), with
/// KHR_materials_emissive_strength, KHR_materials_transmission (thin-walled) and KHR_materials_ior.
///
///     f = mix(dielectric, metal, metallic)
///     metal      = F_schlick(base_color, v.h) D G2 / (4 |n.v| |n.l|)
///     dielectric = fresnel_mix(ior, mix(base_color / pi, thin_btdf, transmission), D G2 / (4 |n.v| |n.l|))
///     fresnel_mix(ior, base, layer) = (1 - F) base + F layer,  F = F_schlick(((ior - 1) / (ior + 1))^2, v.h)
///
/// D is GGX (Trowbridge-Reitz) with alpha = roughness^2 and G2 the height-correlated Smith term. The
/// transmission lobe is the thin-walled one of KHR_materials_transmission (no KHR_materials_volume):
/// light enters and leaves a wall of no thickness, so it is not bent; a rough wall spreads it by the
/// same microfacet lobe as reflection, mirrored through the surface (thin_btdf(v, l) = base_color x
/// the specular lobe at (v, l mirrored)). The surface is the same seen from either side.
///
/// Sampling: the specular and transmission lobes by visible normals (Heitz 2018), the diffuse lobe by
/// the cosine; a lobe is chosen with a probability proportional to its Fresnel-weighted albedo at the
/// view angle, and pdf() is the mixture density. Below GGX alpha kMirrorAlpha (roughness < 0.032) the
/// specular and transmission lobes are delta lobes: their samples are flagged specular and eval()/pdf()
/// hold only the diffuse lobe, so the integrator's multiple importance sampling stays correct.

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::materials {

struct Pbr {
    static constexpr std::string_view kName = "pbr";
    static constexpr std::string_view kDoc =
        "glTF 2.0 metallic-roughness: GGX specular, Lambert diffuse, thin-walled transmission, emission.";

    scene::ColorChannel baseColor{glm::dvec3(1)};
    scene::ScalarChannel metallic{0.0};
    scene::ScalarChannel roughness{0.5};
    scene::ColorChannel emission{glm::dvec3(0)};
    scene::ScalarChannel emissionStrength{1.0};
    scene::ScalarChannel transmission{0.0};
    scene::ScalarChannel ior{1.5};
    scene::ScalarChannel doubleSided{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(
            scene::color("base_color", &Pbr::baseColor, "albedo of the diffuse lobe, F0 of the metal, tint of transmission"),
            scene::number("metallic", &Pbr::metallic, "0 dielectric, 1 metal (glTF metallicFactor; default 0 here, 1 in glTF)",
                          {0, 1, "a metallic factor in [0, 1]"}),
            scene::number("roughness", &Pbr::roughness, "perceptual roughness: GGX alpha = roughness^2 (default 0.5 here, 1 in glTF)",
                          {0, 1, "a roughness in [0, 1]"}),
            scene::color("emission", &Pbr::emission, "emitted radiance before emission_strength (glTF emissiveFactor)"),
            scene::number("emission_strength", &Pbr::emissionStrength,
                          "radiance = emission x emission_strength, W/(m^2 sr) (KHR_materials_emissive_strength)",
                          {0, 1e9, "an emission strength >= 0"}),
            scene::number("transmission", &Pbr::transmission,
                          "share of the dielectric's non-reflected light let through a thin wall (KHR_materials_transmission)",
                          {0, 1, "a transmission factor in [0, 1]"}),
            scene::number("ior", &Pbr::ior, "index of refraction: dielectric F0 = ((ior - 1) / (ior + 1))^2 (KHR_materials_ior)",
                          {1, 10, "an index of refraction in [1, 10]"}),
            scene::number("double_sided", &Pbr::doubleSided,
                          "emission from both sides where >= 0.5 (glTF doubleSided), else from the front only",
                          {0, 1, "0 (one-sided) or 1 (double-sided)"}));
    }

    struct State {
        glm::dvec3 baseColor{1};
        double metallic = 0;
        double roughness = 0.5;
        glm::dvec3 emissionColor{0};
        double emissionStrength = 1;
        double transmission = 0;
        double ior = 1.5;
        double doubleSided = 1;
        glm::dvec3 emission() const {
            return emissionStrength > 0 ? glm::max(emissionColor, glm::dvec3(0)) * emissionStrength : glm::dvec3(0);
        }
        /// Whether the surface emits from its back side too.
        bool emitsBothSides() const { return doubleSided >= 0.5; }
    };
    State evaluate(double t) const {
        return {baseColor.value(t),    metallic.value(t), roughness.value(t), emission.value(t),
                emissionStrength.value(t), transmission.value(t), ior.value(t), doubleSided.value(t)};
    }
    /// The parameters image textures may drive (base colour first: vertex colours multiply it).
    static constexpr auto textureSlots() {
        return std::make_tuple(scene::textureSlot("base_color", &State::baseColor), scene::textureSlot("metallic", &State::metallic),
                               scene::textureSlot("roughness", &State::roughness), scene::textureSlot("emission", &State::emissionColor),
                               scene::textureSlot("emission_strength", &State::emissionStrength),
                               scene::textureSlot("transmission", &State::transmission));
    }

    class Bsdf {
    public:
        explicit Bsdf(const State& s)
            : base_(reflectance(s.baseColor)), metallic_(std::clamp(float(s.metallic), 0.0f, 1.0f)),
              transmission_(std::clamp(float(s.transmission), 0.0f, 1.0f)) {
            const float r = std::clamp(float(s.roughness), 0.0f, 1.0f);
            alpha_ = r * r;
            delta_ = alpha_ < kMirrorAlpha;
            const float eta = std::max(1.0f, float(s.ior)), f = (eta - 1) / (eta + 1);
            f0_ = f * f;
        }
        BsdfFlags flags() const {
            BsdfFlags out = BsdfFlags::Reflection;
            if (transmits()) out = out | BsdfFlags::Transmission;
            if (delta_ && diffuseWeight() == 0) out = out | BsdfFlags::Specular;
            return out;
        }
        glm::vec3 albedo() const { return base_; }

        glm::vec3 eval(glm::vec3 wo, glm::vec3 wi) const {
            if (!upperSide(wo, wi)) return glm::vec3(0);
            if (wi.z > 0) {
                const glm::vec3 h = glm::normalize(wo + wi);
                const float voh = std::max(0.0f, glm::dot(wo, h)), fd = dielectricFresnel(voh);
                const glm::vec3 fresnel = (1 - metallic_) * glm::vec3(fd) + metallic_ * schlick(base_, voh);
                const glm::vec3 diffuse = diffuseWeight() * (1 - fd) / kPi * base_;
                return (specularLobe(wo, wi, h) * fresnel + diffuse) * wi.z;
            }
            if (wi.z < 0 && transmits()) {
                const glm::vec3 wr = mirrored(wi), h = glm::normalize(wo + wr);
                const float fd = dielectricFresnel(std::max(0.0f, glm::dot(wo, h)));
                return (transmissionWeight() * (1 - fd) * specularLobe(wo, wr, h)) * base_ * wr.z;
            }
            return glm::vec3(0);
        }

        float pdf(glm::vec3 wo, glm::vec3 wi) const {
            if (!upperSide(wo, wi)) return 0;
            const Lobes p = lobes(wo);
            if (wi.z > 0) return p.specular * specularPdf(wo, wi) + p.diffuse * wi.z / kPi;
            if (wi.z < 0) return p.transmission * specularPdf(wo, mirrored(wi));
            return 0;
        }

        bool sample(glm::vec3 wo, glm::vec2 u, float uLobe, BsdfSample& out) const {
            const bool below = wo.z < 0;
            if (below) {
                if (!transmits()) return false;
                wo = mirrored(wo);  // the thin wall is the same from both sides
            }
            if (wo.z <= 0) return false;
            const Lobes p = lobes(wo);
            // (a lobe of probability 0 is never chosen, whatever the rounding of the sums)
            const bool diffuse = p.diffuse > 0 && uLobe >= p.specular && uLobe < p.specular + p.diffuse;
            const bool transmitted = p.transmission > 0 && uLobe >= p.specular + p.diffuse;
            if (delta_ && !diffuse) {
                // A mirror reflection, or straight through the wall
                const float fd = dielectricFresnel(wo.z);
                out.specular = true;
                out.pdf = 0;
                if (transmitted) {
                    out.wi = -wo;
                    out.weight = transmissionWeight() * (1 - fd) / p.transmission * base_;
                } else {
                    out.wi = glm::vec3(-wo.x, -wo.y, wo.z);
                    out.weight = ((1 - metallic_) * glm::vec3(fd) + metallic_ * schlick(base_, wo.z)) / p.specular;
                }
            } else {
                if (diffuse) {
                    out.wi = cosineHemisphere(u);
                } else {
                    out.wi = glm::reflect(-wo, sampleVisibleNormal(wo, alpha_, u));
                    if (out.wi.z <= 0) return false;
                    if (transmitted) out.wi = mirrored(out.wi);
                }
                out.specular = false;
                out.pdf = pdf(wo, out.wi);
                if (!(out.pdf > 0)) return false;
                out.weight = eval(wo, out.wi) / out.pdf;
            }
            if (below) out.wi = mirrored(out.wi);
            return true;
        }

    private:
        struct Lobes {
            float specular, diffuse, transmission;
        };

        static glm::vec3 mirrored(const glm::vec3& w) { return {w.x, w.y, -w.z}; }
        static float mean(const glm::vec3& c) { return (c.x + c.y + c.z) / 3; }

        bool transmits() const { return transmissionWeight() > 0; }
        float diffuseWeight() const { return (1 - metallic_) * (1 - transmission_); }
        float transmissionWeight() const { return (1 - metallic_) * transmission_; }
        float dielectricFresnel(float cosTheta) const { return schlick(glm::vec3(f0_), cosTheta).x; }

        /// Brings wo to the upper side (a transmissive wall is symmetric); false when nothing scatters.
        bool upperSide(glm::vec3& wo, glm::vec3& wi) const {
            if (wo.z < 0 && transmits()) {
                wo = mirrored(wo);
                wi = mirrored(wi);
            }
            return wo.z > 0;
        }

        /// D G2 / (4 cos_o cos_i), 0 when the lobe is a delta.
        float specularLobe(const glm::vec3& wo, const glm::vec3& wi, const glm::vec3& h) const {
            if (delta_) return 0;
            return ggxD(h, alpha_) * smithG2(wo, wi, alpha_) / (4 * wo.z * wi.z);
        }
        float specularPdf(const glm::vec3& wo, const glm::vec3& wi) const {
            return delta_ ? 0 : visibleNormalReflectionPdf(wo, glm::normalize(wo + wi), alpha_);
        }

        /// The lobe probabilities at wo (upper side): each lobe's albedo estimated by its Fresnel term at
        /// the view angle. The specular lobe keeps a small share even where that estimate is 0 (a black
        /// metal seen head-on still reflects at grazing half vectors), so its density never vanishes
        /// where eval() does not.
        Lobes lobes(const glm::vec3& wo) const {
            const float fd = dielectricFresnel(wo.z);
            const float specular = std::max(0.02f, (1 - metallic_) * fd + metallic_ * mean(schlick(base_, wo.z)));
            const float diffuse = diffuseWeight() * (1 - fd) * mean(base_);
            const float transmitted = transmissionWeight() * (1 - fd) * mean(base_);
            const float total = specular + diffuse + transmitted;
            return {specular / total, diffuse / total, transmitted / total};
        }

        glm::vec3 base_;
        float metallic_, transmission_;
        float alpha_ = 0, f0_ = 0.04f;
        bool delta_ = false;
    };
};

}  // namespace keyray::materials
