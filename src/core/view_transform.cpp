#include <keyray/core/view_transform.hpp>

#include <keyray/core/color.hpp>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>

namespace keyray {

const std::vector<std::pair<std::string_view, ViewTransform>>& viewTransformNames() {
    static const std::vector<std::pair<std::string_view, ViewTransform>> names{
        {"standard", ViewTransform::Standard}, {"filmic", ViewTransform::Filmic}, {"agx", ViewTransform::Agx},
        {"khronos-neutral", ViewTransform::KhronosNeutral}};
    return names;
}

const std::vector<std::pair<std::string_view, Look>>& lookNames() {
    static const std::vector<std::pair<std::string_view, Look>> names{
        {"none", Look::None}, {"punchy", Look::Punchy}, {"high-contrast", Look::HighContrast}, {"low-contrast", Look::LowContrast}};
    return names;
}

namespace {

template <typename T>
std::string nameOf(const std::vector<std::pair<std::string_view, T>>& names, T value) {
    for (const auto& [name, v] : names)
        if (v == value) return std::string(name);
    return "unknown";
}

/// A polynomial's value, coefficients from the lowest power.
template <std::size_t N>
float polynomial(const double (&c)[N], double x) {
    double y = 0;
    for (std::size_t i = N; i-- > 0;) y = y * x + c[i];
    return float(y);
}

/// ASC CDL slope 1 with \p power and \p saturation, on display-encoded values: AgX's looks.
glm::vec3 cdl(glm::vec3 v, float power, float saturation) {
    v = glm::max(v, glm::vec3(0));
    const float luma = glm::dot(v, glm::vec3(0.2126f, 0.7152f, 0.0722f));
    v = glm::vec3(std::pow(v.x, power), std::pow(v.y, power), std::pow(v.z, power));
    return glm::vec3(luma) + saturation * (v - glm::vec3(luma));
}

glm::vec3 clamp01(glm::vec3 v) { return glm::clamp(v, glm::vec3(0), glm::vec3(1)); }

}  // namespace

std::string viewTransformName(ViewTransform view) { return nameOf(viewTransformNames(), view); }
std::string lookName(Look look) { return nameOf(lookNames(), look); }

bool lookFitsView(Look look, ViewTransform view) {
    return look == Look::None || look == Look::Punchy || view == ViewTransform::Filmic;
}

glm::vec3 khronosNeutral(glm::vec3 color) {
    // The Khronos PBR Neutral reference (KhronosGroup/ToneMapping, PBR_Neutral), line for line
    constexpr float startCompression = 0.8f - 0.04f;
    constexpr float desaturation = 0.15f;
    const float x = std::min(color.r, std::min(color.g, color.b));
    const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    color -= offset;
    const float peak = std::max(color.r, std::max(color.g, color.b));
    if (peak < startCompression) return color;
    constexpr float d = 1 - startCompression;
    const float newPeak = 1 - d * d / (peak + d - startCompression);
    color *= newPeak / peak;
    const float g = 1 - 1 / (desaturation * (peak - newPeak) + 1);
    return color * (1 - g) + glm::vec3(newPeak) * g;
}

glm::vec3 agx(glm::vec3 linear, Look look) {
    // Benjamin Wrensch's minimal AgX (iolite-engine.com, "Minimal AgX implementation"); the matrices are
    // column-major, as in its GLSL
    static const glm::mat3 inset(0.842479062253094, 0.0423282422610123, 0.0423756549057051, 0.0784335999999992, 0.878468636469772,
                                 0.0784336, 0.0792237451477643, 0.0791661274605434, 0.879142973793104);
    static const glm::mat3 outset(1.19687900512017, -0.0528968517574562, -0.0529716355144438, -0.0980208811401368, 1.15190312990417,
                                  -0.0980434501171241, -0.0990297440797205, -0.0989611768448433, 1.15107367264116);
    constexpr float minEv = -12.47393f, maxEv = 4.026069f;
    // AgX's default contrast curve, a 6th-order fit (the reference's coefficients, lowest power first)
    static constexpr double contrast[7] = {-0.00232, 0.1191, 0.4298, -6.868, 31.96, -40.14, 15.5};
    glm::vec3 v = inset * linear;
    for (int c = 0; c < 3; ++c) {
        const float ev = v[c] > 0 ? std::clamp(std::log2(v[c]), minEv, maxEv) : minEv;
        v[c] = polynomial(contrast, (ev - minEv) / (maxEv - minEv));
    }
    if (look == Look::Punchy) v = cdl(v, 1.35f, 1.4f);
    return clamp01(outset * v);
}

namespace {

/// A monotone cubic (Fritsch-Carlson) through uniform knots on [0, 1]: never overshoots, so the curve it
/// samples stays monotone.
class MonotoneCurve {
public:
    explicit MonotoneCurve(std::vector<float> y) : y_(std::move(y)), m_(y_.size()) {
        const std::size_t n = y_.size();
        const float h = 1.0f / float(n - 1);
        std::vector<float> d(n - 1);
        for (std::size_t k = 0; k + 1 < n; ++k) d[k] = (y_[k + 1] - y_[k]) / h;
        m_[0] = d[0];
        m_[n - 1] = d[n - 2];
        for (std::size_t k = 1; k + 1 < n; ++k) m_[k] = d[k - 1] * d[k] <= 0 ? 0 : (d[k - 1] + d[k]) / 2;
        for (std::size_t k = 0; k + 1 < n; ++k) {
            if (d[k] == 0) {
                m_[k] = m_[k + 1] = 0;
                continue;
            }
            const float a = m_[k] / d[k], b = m_[k + 1] / d[k];
            if (a * a + b * b > 9) {
                const float t = 3 / std::sqrt(a * a + b * b);
                m_[k] = t * a * d[k];
                m_[k + 1] = t * b * d[k];
            }
        }
    }
    float operator()(float x) const {
        const std::size_t n = y_.size();
        const float h = 1.0f / float(n - 1);
        const std::size_t k = std::min(std::size_t(std::max(0.0f, x) / h), n - 2);
        const float t = (x - float(k) * h) / h, t2 = t * t, t3 = t2 * t;
        return (2 * t3 - 3 * t2 + 1) * y_[k] + (t3 - 2 * t2 + t) * h * m_[k] + (-2 * t3 + 3 * t2) * y_[k + 1] + (t3 - t2) * h * m_[k + 1];
    }

private:
    std::vector<float> y_, m_;
};

}  // namespace

float filmic(float linear, Look look) {
    // Blender's "Filmic Log": log2 over [-12.473931188, 12.526068812] stops, then x / 0.66, so 16.5 stops
    constexpr double minEv = -12.473931188, range = 25 * 0.66;
    // Blender 3.4's base-contrast LUTs sampled at 33 knots of that log value (scripts/fit-filmic.py, within
    // 0.14/255 of the LUTs): filmic_to_0-70_1-03 (the base, "Medium Contrast"), 0.99_1-0075 (High
    // Contrast), 0-48_1-09 (Low Contrast)
    static const MonotoneCurve base({0.0f, 0.00196469f, 0.00447888f, 0.00769295f, 0.0117963f, 0.0170262f, 0.0236774f, 0.0321127f, 0.0427724f, 0.0561824f, 0.0729555f, 0.0937838f, 0.119414f, 0.150602f, 0.188031f, 0.232207f, 0.283321f, 0.341102f, 0.404705f, 0.47267f, 0.542399f, 0.611745f, 0.678693f, 0.741089f, 0.797267f, 0.846183f, 0.887421f, 0.921105f, 0.947749f, 0.968106f, 0.983034f, 0.993397f, 1.0f});
    static const MonotoneCurve high({0.0f, 0.000426322f, 0.00103299f, 0.00189596f, 0.00312278f, 0.00486544f, 0.00733791f, 0.01084f, 0.0157886f, 0.022758f, 0.0325266f, 0.0461281f, 0.0648911f, 0.0904446f, 0.124643f, 0.169352f, 0.226041f, 0.295188f, 0.375632f, 0.464203f, 0.555846f, 0.644868f, 0.726158f, 0.796175f, 0.853424f, 0.898175f, 0.931832f, 0.956301f, 0.973525f, 0.985236f, 0.992858f, 0.9975f, 1.0f});
    static const MonotoneCurve low({0.0f, 0.00529516f, 0.0115391f, 0.0188921f, 0.027537f, 0.0376812f, 0.0495576f, 0.063424f, 0.0795612f, 0.0982691f, 0.119859f, 0.144643f, 0.172917f, 0.204938f, 0.240903f, 0.28091f, 0.32493f, 0.372773f, 0.424062f, 0.478217f, 0.532579f, 0.586824f, 0.641115f, 0.69437f, 0.745522f, 0.793589f, 0.837743f, 0.877352f, 0.912005f, 0.94151f, 0.965875f, 0.985272f, 1.0f});
    const float x = linear > 0 ? float(std::clamp((std::log2(double(linear)) - minEv) / range, 0.0, 1.0)) : 0.0f;
    const float y = look == Look::HighContrast ? high(x) : look == Look::LowContrast ? low(x) : base(x);
    return std::clamp(y, 0.0f, 1.0f);
}

glm::vec3 toDisplay(glm::vec3 linear, const ViewSettings& settings) {
    linear *= float(std::exp2(settings.exposure));
    glm::vec3 encoded;
    switch (settings.view) {
        case ViewTransform::Agx: return agx(linear, settings.look);
        case ViewTransform::Filmic: encoded = {filmic(linear.x, settings.look), filmic(linear.y, settings.look), filmic(linear.z, settings.look)}; break;
        case ViewTransform::KhronosNeutral: linear = khronosNeutral(linear); [[fallthrough]];
        case ViewTransform::Standard: encoded = {linearToSrgb(linear.x), linearToSrgb(linear.y), linearToSrgb(linear.z)}; break;
    }
    if (settings.look == Look::Punchy) encoded = clamp01(cdl(encoded, 1.35f, 1.4f));
    return encoded;
}

namespace {

/// A 32-bit integer hash (Chris Wellons' lowbias32).
std::uint32_t hash32(std::uint32_t v) {
    v ^= v >> 16;
    v *= 0x7feb352du;
    v ^= v >> 15;
    v *= 0x846ca68bu;
    v ^= v >> 16;
    return v;
}

}  // namespace

float ditherOffset(std::uint32_t x, std::uint32_t y, std::uint32_t c) {
    const std::uint32_t h1 = hash32(x * 0x9e3779b9u ^ hash32(y * 3u + c)), h2 = hash32(h1 ^ 0x5bd1e995u);
    // two uniforms on the centres of 2^24 bins, summed: triangular on (-1, 1)
    const float u1 = (float(h1 >> 8) + 0.5f) / 16777216.0f, u2 = (float(h2 >> 8) + 0.5f) / 16777216.0f;
    return u1 + u2 - 1;
}

std::uint8_t quantiseDithered(float encoded, std::uint32_t x, std::uint32_t y, std::uint32_t c) {
    if (!(encoded > 0)) return 0;
    if (encoded >= 1) return 255;
    const float q = std::floor(encoded * 255 + 0.5f + ditherOffset(x, y, c));
    return std::uint8_t(std::clamp(q, 0.0f, 255.0f));
}

}  // namespace keyray
