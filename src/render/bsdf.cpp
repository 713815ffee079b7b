#include <keyray/render/bsdf.hpp>
#include <keyray/render/sampling.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::render {
namespace {

constexpr float kMirrorAlpha = 1e-3f;  // below this GGX is a perfect mirror

glm::vec3 schlick(const glm::vec3& f0, float cosTheta) {
    const float m = std::clamp(1 - cosTheta, 0.0f, 1.0f), m2 = m * m;
    return f0 + (glm::vec3(1) - f0) * (m2 * m2 * m);
}

float ggxD(const glm::vec3& h, float alpha) {
    const float a2 = alpha * alpha;
    const float d = h.z * h.z * (a2 - 1) + 1;
    return a2 / (kPi * d * d);
}

float smithLambda(const glm::vec3& w, float alpha) {
    const float cos2 = w.z * w.z, tan2 = std::max(0.0f, 1 - cos2) / std::max(cos2, 1e-12f);
    return 0.5f * (std::sqrt(1 + alpha * alpha * tan2) - 1);
}

float smithG1(const glm::vec3& w, float alpha) { return 1 / (1 + smithLambda(w, alpha)); }

/// Heitz 2018: sample a visible normal of the GGX distribution for the view direction wo (wo.z > 0).
glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u) {
    const glm::vec3 vh = glm::normalize(glm::vec3(alpha * wo.x, alpha * wo.y, wo.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const glm::vec3 t1 = lensq > 0 ? glm::vec3(-vh.y, vh.x, 0) / std::sqrt(lensq) : glm::vec3(1, 0, 0);
    const glm::vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    const float p1 = r * std::cos(phi);
    const float s = 0.5f * (1 + vh.z);
    const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
    const glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace

float fresnelDielectric(float cosThetaI, float eta) {
    const float sin2T = std::max(0.0f, 1 - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2T >= 1) return 1;  // total internal reflection
    const float cosT = std::sqrt(1 - sin2T);
    const float rs = (cosThetaI - eta * cosT) / (cosThetaI + eta * cosT);
    const float rp = (eta * cosThetaI - cosT) / (eta * cosThetaI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}

Bsdf::Bsdf(const scene::MaterialState& material)
    : type_(material.type), color_(glm::clamp(glm::vec3(material.color), 0.0f, 1.0f)) {
    switch (type_) {
        case scene::MaterialType::Metal: {
            const float r = std::clamp(float(material.roughness), 0.0f, 1.0f);
            alpha_ = r * r;
            specular_ = alpha_ < kMirrorAlpha;
            break;
        }
        case scene::MaterialType::Glass:
            ior_ = std::max(1.0001f, float(material.ior));
            specular_ = true;
            break;
        default: break;
    }
}

glm::vec3 Bsdf::eval(const glm::vec3& wo, const glm::vec3& wi) const {
    if (specular_ || wo.z <= 0 || wi.z <= 0) return glm::vec3(0);
    if (type_ == scene::MaterialType::Diffuse) return color_ * (wi.z / kPi);
    if (type_ == scene::MaterialType::Metal) {
        const glm::vec3 h = glm::normalize(wo + wi);
        const float g = smithG1(wo, alpha_) * smithG1(wi, alpha_);
        return schlick(color_, glm::dot(wo, h)) * (ggxD(h, alpha_) * g / (4 * wo.z));
    }
    return glm::vec3(0);
}

float Bsdf::pdf(const glm::vec3& wo, const glm::vec3& wi) const {
    if (specular_ || wo.z <= 0 || wi.z <= 0) return 0;
    if (type_ == scene::MaterialType::Diffuse) return wi.z / kPi;
    if (type_ == scene::MaterialType::Metal) {
        const glm::vec3 h = glm::normalize(wo + wi);
        return smithG1(wo, alpha_) * ggxD(h, alpha_) / (4 * wo.z);
    }
    return 0;
}

bool Bsdf::sample(const glm::vec3& wo, glm::vec2 u, float uLobe, BsdfSample& out) const {
    switch (type_) {
        case scene::MaterialType::Diffuse: {
            if (wo.z <= 0) return false;
            out.wi = cosineHemisphere(u);
            out.pdf = out.wi.z / kPi;
            out.weight = color_;
            out.specular = false;
            return out.wi.z > 0;
        }
        case scene::MaterialType::Metal: {
            if (wo.z <= 0) return false;
            if (specular_) {
                out.wi = glm::vec3(-wo.x, -wo.y, wo.z);
                out.weight = schlick(color_, wo.z);
                out.pdf = 0;
                out.specular = true;
                return true;
            }
            const glm::vec3 h = sampleVisibleNormal(wo, alpha_, u);
            out.wi = glm::reflect(-wo, h);
            if (out.wi.z <= 0) return false;
            out.pdf = smithG1(wo, alpha_) * ggxD(h, alpha_) / (4 * wo.z);
            // f cos / pdf = F G2 / G1(wo)
            out.weight = schlick(color_, glm::dot(wo, h)) * smithG1(out.wi, alpha_);
            out.specular = false;
            return true;
        }
        case scene::MaterialType::Glass: {
            const bool entering = wo.z > 0;
            const float eta = entering ? ior_ : 1 / ior_;  // n_transmitted / n_incident
            const float cosI = std::fabs(wo.z);
            const float f = fresnelDielectric(cosI, eta);
            out.specular = true;
            out.pdf = 0;
            if (uLobe < f) {
                out.wi = glm::vec3(-wo.x, -wo.y, wo.z);
                out.weight = glm::vec3(1);
                return true;
            }
            const float sin2T = (1 - cosI * cosI) / (eta * eta);
            const float cosT = std::sqrt(std::max(0.0f, 1 - sin2T));
            out.wi = glm::vec3(-wo.x / eta, -wo.y / eta, entering ? -cosT : cosT);
            // Radiance is compressed entering a denser medium (1 / eta^2); tint on transmission
            out.weight = color_ / (eta * eta);
            return true;
        }
        case scene::MaterialType::Emissive: return false;
    }
    return false;
}

}  // namespace keyray::render
