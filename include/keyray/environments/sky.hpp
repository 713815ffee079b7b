#pragma once
/// \file
/// `environment: {type: sky}`: a clear daylight sky by Preetham, Shirley and Smits, "A Practical
/// Analytic Model for Daylight" (SIGGRAPH 1999), with a sun disc, and a ground below the horizon.
///
/// The sky: the Perez luminance distribution F(theta, gamma) = (1 + A e^(B / cos theta)) (1 + C e^(D
/// gamma) + E cos^2 gamma) for Y, x and y, scaled by the paper's zenith values (Y in kcd/m^2, x and y
/// from its chromaticity polynomials in turbidity and the sun's zenith angle), xyY -> XYZ -> linear
/// Rec. 709 RGB. The sun: a disc 0.533 degrees across, of extraterrestrial luminance 1.6e9 cd/m^2 times
/// the transmittance of the paper's appendix (Rayleigh and aerosol optical depths at 680, 550 and 440
/// nm over the Kasten-Young air mass). The ground: a Lambertian plane of albedo `ground` lit by the sky
/// and the sun. Radiance = luminance in kcd/m^2 x kScale x intensity (docs/rendering.md, "Sky").
///
/// Known limits of Preetham's model: it is fitted for turbidity 2-10 and for the sun above the horizon
/// (below it the sky here fades out over 6 degrees of twilight instead of going on to the night sky),
/// it is too bright and too saturated near the horizon at low sun and at high turbidity (Hosek and
/// Wilkie 2012, "An Analytic Model for Full Spectral Sky-Dome Radiance", section 2), it has no
/// multiple-scattering reddening of the whole sky at sunset, and no ground-reflected light in the sky.

#include <keyray/core/math.hpp>
#include <keyray/scene/params.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::environments {

struct Sky {
    static constexpr std::string_view kName = "sky";
    static constexpr std::string_view kDoc =
        "A clear daylight sky (Preetham et al. 1999) with a sun disc towards `sun_direction`, over a ground of albedo `ground`.";

    /// keyray radiance per kcd/m^2 of luminance: a clear noon sky and sun (about 100 klux on the ground)
    /// give a horizontal irradiance of about 2.5, so a white diffuse surface in the sun is near 0.8.
    static constexpr double kScale = 0.025;
    /// The sun's angular radius (0.533 degrees across) and extraterrestrial luminance, kcd/m^2.
    static constexpr double kSunRadius = 0.2665 * pi<double> / 180;
    static constexpr double kSunLuminance = 1.6e6;

    scene::Vec3Channel sunDirection{glm::dvec3(0.3, 0.8, 0.5)};
    scene::ScalarChannel turbidity{3.0};
    scene::ScalarChannel intensity{1.0};
    scene::ScalarChannel sunIntensity{1.0};
    scene::ColorChannel ground{glm::dvec3(0.3)};

    static constexpr auto parameters() {
        return std::make_tuple(
            scene::direction("sun_direction", &Sky::sunDirection, "towards the sun (any length); below the horizon the sky fades out"),
            scene::number("turbidity", &Sky::turbidity, "haze: 2 very clear, 3 clear, 6 hazy, 10 thin fog", {1.7, 10, "a turbidity in [1.7, 10]"}),
            scene::number("intensity", &Sky::intensity, "multiplies sky, sun and ground", {0, 1e12, "an intensity >= 0"}),
            scene::number("sun_intensity", &Sky::sunIntensity, "multiplies the sun disc alone (0: no disc)", {0, 1e12, "an intensity >= 0"}),
            scene::color("ground", &Sky::ground, "albedo of the ground below the horizon, lit by sky and sun"));
    }

    /// The Perez distribution's five coefficients for one quantity.
    struct Perez {
        double a, b, c, d, e;
        double operator()(double cosTheta, double gamma, double cosGamma) const {
            return (1 + a * std::exp(b / cosTheta)) * (1 + c * std::exp(d * gamma) + e * cosGamma * cosGamma);
        }
    };

    struct State {
        glm::dvec3 sun{0, 1, 0};       ///< unit, towards the sun
        Perez perezY{}, perezX{}, perezYc{};
        double zenithY = 0, zenithX = 0, zenithYc = 0;  ///< zenith luminance (kcd/m^2) and chromaticity over F(0, theta_s)
        double scale = 0;              ///< kScale x intensity x twilight fade
        glm::vec3 sunRadiance{0};      ///< the disc's radiance (0 when hidden)
        double cosSunRadius = 1;       ///< of the disc's angular radius
        float sunCone = 0;             ///< 1 - cosSunRadius, computed without cancellation
        glm::vec3 groundRadiance{0};

        /// The sky alone (no sun disc) seen looking along unit d; the ground below the horizon.
        glm::vec3 skyRadiance(const glm::vec3& d) const {
            if (d.y < 0) return groundRadiance;
            return glm::vec3(skyAbove(glm::dvec3(d)));
        }
        glm::vec3 radiance(const glm::vec3& d) const {
            glm::vec3 l = skyRadiance(d);
            if (glm::dot(glm::dvec3(d), sun) >= cosSunRadius && d.y >= 0) l += sunRadiance;
            return l;
        }
        bool emits() const { return scale > 0; }

        /// Linear Rec. 709 radiance of the sky above the horizon along unit d.
        glm::dvec3 skyAbove(const glm::dvec3& d) const {
            const double cosTheta = std::max(d.y, 0.01);  // the fit diverges at the horizon
            const double cosGamma = std::clamp(glm::dot(d, sun), -1.0, 1.0), gamma = std::acos(cosGamma);
            const double luminance = zenithY * perezY(cosTheta, gamma, cosGamma);
            const double x = zenithX * perezX(cosTheta, gamma, cosGamma), y = zenithYc * perezYc(cosTheta, gamma, cosGamma);
            return scale * xyYToRgb(x, y, luminance);
        }
    };

    /// Linear Rec. 709 RGB of chromaticity (x, y) and luminance Y.
    static glm::dvec3 xyYToRgb(double x, double y, double luminance) {
        if (!(y > 1e-6)) return glm::dvec3(0);
        const double X = x / y * luminance, Z = (1 - x - y) / y * luminance;
        const glm::dvec3 rgb(3.2404542 * X - 1.5371385 * luminance - 0.4985314 * Z, -0.9692660 * X + 1.8760108 * luminance + 0.0415560 * Z,
                             0.0556434 * X - 0.2040259 * luminance + 1.0572252 * Z);
        return glm::max(rgb, glm::dvec3(0));
    }

    /// The sun's transmittance through the atmosphere at zenith angle thetaS, per channel (Preetham et
    /// al., appendix: Rayleigh 0.008735 lambda^-4.08, aerosols beta lambda^-1.3 with beta = 0.04608 T -
    /// 0.04586, lambda in micrometres; Kasten and Young's air mass).
    static glm::dvec3 sunTransmittance(double thetaS, double t) {
        const double elevationDegrees = 90 - thetaS * 180 / pi<double>;
        const double airMass = 1 / (std::cos(thetaS) + 0.50572 * std::pow(std::max(elevationDegrees + 6.07995, 1e-3), -1.6364));
        const double beta = 0.04608 * t - 0.04586;
        const double lambda[3] = {0.680, 0.550, 0.440};
        glm::dvec3 out;
        for (int c = 0; c < 3; ++c)
            out[c] = std::exp(-airMass * (0.008735 * std::pow(lambda[c], -4.08) + beta * std::pow(lambda[c], -1.3)));
        return out;
    }

    State evaluate(double time) const {
        State s;
        s.sun = safeNormalize(sunDirection.value(time), glm::dvec3(0, 1, 0));
        const double t = turbidity.value(time);
        // The model holds for the sun above the horizon: below, its horizon values fade out over 6 degrees
        const double elevation = std::asin(std::clamp(s.sun.y, -1.0, 1.0));
        const double twilight = std::clamp(1 + elevation / (6 * pi<double> / 180), 0.0, 1.0);
        const double thetaS = std::min(std::acos(std::clamp(s.sun.y, -1.0, 1.0)), pi<double> / 2);
        s.scale = kScale * intensity.value(time) * twilight * twilight * (3 - 2 * twilight);
        s.perezY = {0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771, -0.0670 * t + 0.3703};
        s.perezX = {-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989, -0.0033 * t + 0.0452};
        s.perezYc = {-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537, -0.0109 * t + 0.0529};
        const double chi = (4.0 / 9 - t / 120) * (pi<double> - 2 * thetaS);
        const double zenithLuminance = std::max(0.0, (4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192);
        const double th2 = thetaS * thetaS, th3 = th2 * thetaS, t2 = t * t;
        const double zx = (0.00166 * th3 - 0.00375 * th2 + 0.00209 * thetaS) * t2 + (-0.02903 * th3 + 0.06377 * th2 - 0.03202 * thetaS + 0.00394) * t +
                          (0.11693 * th3 - 0.21196 * th2 + 0.06052 * thetaS + 0.25886);
        const double zy = (0.00275 * th3 - 0.00610 * th2 + 0.00317 * thetaS) * t2 + (-0.04214 * th3 + 0.08970 * th2 - 0.04153 * thetaS + 0.00516) * t +
                          (0.15346 * th3 - 0.26756 * th2 + 0.06670 * thetaS + 0.26688);
        // Each quantity is its zenith value times F(theta, gamma) / F(0, theta_s)
        const double cosS = std::cos(thetaS);
        s.zenithY = zenithLuminance / s.perezY(1, thetaS, cosS);
        s.zenithX = zx / s.perezX(1, thetaS, cosS);
        s.zenithYc = zy / s.perezYc(1, thetaS, cosS);
        s.cosSunRadius = std::cos(kSunRadius);
        s.sunCone = float(2 * std::sin(kSunRadius / 2) * std::sin(kSunRadius / 2));
        const glm::dvec3 sunRadiance = s.scale * sunIntensity.value(time) * kSunLuminance * sunTransmittance(thetaS, t);
        s.sunRadiance = glm::vec3(sunRadiance);
        // The ground: albedo / pi times the horizontal irradiance of sky (midpoint rule, 16 x 32) and sun
        glm::dvec3 irradiance = sunRadiance * (2 * pi<double> * (1 - std::cos(kSunRadius))) * std::max(s.sun.y, 0.0);
        constexpr int kTheta = 16, kPhi = 32;
        for (int i = 0; i < kTheta; ++i) {
            const double theta = (i + 0.5) / kTheta * pi<double> / 2;
            for (int j = 0; j < kPhi; ++j) {
                const double phi = (j + 0.5) / kPhi * 2 * pi<double>;
                const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
                irradiance += s.skyAbove(d) * std::cos(theta) * std::sin(theta) * (pi<double> / 2 / kTheta) * (2 * pi<double> / kPhi);
            }
        }
        s.groundRadiance = glm::vec3(ground.value(time) * irradiance / pi<double>);
        return s;
    }
};

}  // namespace keyray::environments
