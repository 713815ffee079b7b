// Sampling against density, as pbrt-v4 (src/pbrt/bsdfs_test.cpp) and Mitsuba 3 (mitsuba.chi2) test it.
// For every non-delta BSDF and light: the density that a sample reports is the density the integrator
// computes for the same direction (multiple importance sampling needs both to agree), the weight is
// f |cos| / pdf, and a chi-squared goodness-of-fit test compares a histogram of sampled directions
// with the counts that the density predicts. Delta BSDFs and lights are checked against closed forms.
//
// Every chi-squared test has a fixed seed, so the suite is deterministic; its significance level 0.01
// is Sidak-corrected over all chi-squared tests in this file, as pbrt-v4 does.

#include <keyray/render/bsdf.hpp>
#include <keyray/render/lights.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/scene/snapshot.hpp>

#include "../common/chi2.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace keyray::render {
namespace {

using testing_support::chi2PValue;
using testing_support::chi2Test;
using testing_support::sidak;

/// The material kinds the tests build (a local name for each, so test cases can be tabulated).
enum class MaterialType { Diffuse, Metal, Glass, Emissive, Pbr };
enum class ShapeType { Empty, Sphere, Box, Disk };

constexpr double kPiD = 3.14159265358979323846;
constexpr float kFar = std::numeric_limits<float>::infinity();

// --- Scene construction: the only code here that knows the description structs ---

scene::MaterialState material(MaterialType type, glm::dvec3 color, double roughness = 0, double ior = 1.5) {
    switch (type) {
        case MaterialType::Diffuse: return materials::Diffuse::State{color};
        case MaterialType::Metal: return materials::Metal::State{color, roughness};
        case MaterialType::Glass: return materials::Glass::State{color, ior};
        case MaterialType::Emissive: return materials::Emissive::State{color, 1};
        case MaterialType::Pbr: return materials::Pbr::State{color, 0, roughness, glm::dvec3(0), 1, 0, ior};
    }
    return materials::Diffuse::State{color};
}

scene::LightDesc sphereLight(glm::dvec3 position, double radius, double radiance) {
    lights::Sphere light;
    light.position = scene::Vec3Channel(position);
    light.radius = scene::ScalarChannel(radius);
    light.intensity = scene::ScalarChannel(radiance);
    return {"sphere", light};
}

scene::LightDesc quadLight(glm::dvec3 position, glm::dvec3 direction, glm::dvec2 size, double radiance) {
    lights::Quad light;
    light.position = scene::Vec3Channel(position);
    light.direction = scene::Vec3Channel(direction);
    light.size = scene::Vec2Channel(size);
    light.intensity = scene::ScalarChannel(radiance);
    return {"quad", light};
}

scene::LightDesc pointLight(glm::dvec3 position, double intensity, double radius = 0) {
    lights::Point light;
    light.position = scene::Vec3Channel(position);
    light.intensity = scene::ScalarChannel(intensity);
    light.radius = scene::ScalarChannel(radius);
    return {"point", light};
}

scene::LightDesc spotLight(glm::dvec3 position, glm::dvec3 direction, double angleDegrees, double blend, double intensity,
                           double radius = 0) {
    lights::Spot light;
    light.position = scene::Vec3Channel(position);
    light.intensity = scene::ScalarChannel(intensity);
    light.radius = scene::ScalarChannel(radius);
    light.direction = scene::Vec3Channel(direction);
    light.angle = scene::ScalarChannel(angleDegrees);
    light.blend = scene::ScalarChannel(blend);
    return {"spot", light};
}

scene::LightDesc directionalLight(glm::dvec3 direction, double irradiance, double angleDegrees = 0) {
    lights::Directional light;
    light.direction = scene::Vec3Channel(direction);
    light.intensity = scene::ScalarChannel(irradiance);
    light.angle = scene::ScalarChannel(angleDegrees);
    return {"directional", light};
}

scene::ShapeDesc shape(ShapeType type, glm::dvec3 size = glm::dvec3(1), double radius = 0.5) {
    switch (type) {
        case ShapeType::Empty: return {shapes::Empty{}};
        case ShapeType::Sphere: {
            shapes::Sphere s;
            s.radius = radius;
            return {s};
        }
        case ShapeType::Box: {
            shapes::Box s;
            s.size = size;
            return {s};
        }
        case ShapeType::Disk: {
            shapes::Disk s;
            s.radius = radius;
            return {s};
        }
    }
    return {shapes::Empty{}};
}

/// An object placed by translate x rotate (Euler degrees, X then Y then Z) x scale, under \p parent.
scene::ObjectDesc object(const scene::ShapeDesc& s, glm::dvec3 position, glm::dvec3 rotation, glm::dvec3 scale, int parent = -1) {
    scene::ObjectDesc o;
    o.shape = s;
    o.position = scene::Vec3Channel(position);
    o.rotation = scene::Vec3Channel(rotation);
    o.scale = scene::Vec3Channel(scale);
    o.parent = parent;
    return o;
}

/// An emissive object of radiance \p radiance (white).
scene::ObjectDesc emissiveObject(const scene::ShapeDesc& s, glm::dvec3 position, glm::dvec3 rotation, glm::dvec3 scale,
                                 double radiance, int parent = -1) {
    scene::ObjectDesc o = object(s, position, rotation, scale, parent);
    materials::Emissive emissive;
    emissive.color = scene::ColorChannel(glm::dvec3(1));
    emissive.intensity = scene::ScalarChannel(radiance);
    o.material.kind = emissive;
    return o;
}

/// A transform only, to parent other objects under (non-uniform scale above a rotation shears them).
scene::ObjectDesc pivot(glm::dvec3 position, glm::dvec3 rotation, glm::dvec3 scale) {
    return object(shape(ShapeType::Empty), position, rotation, scale);
}

scene::SceneDesc sceneWith(std::vector<scene::LightDesc> lights, std::vector<scene::ObjectDesc> objects = {}) {
    scene::SceneDesc s;
    s.lights = std::move(lights);
    s.objects = std::move(objects);
    return s;
}

void setConstantEnvironment(scene::SceneDesc& s, glm::dvec3 color) {
    environments::Constant c;
    c.color = scene::ColorChannel(color);
    s.environment.kind = c;
}

/// What a ray from p would report hitting an emitter at an exact point: for evaluating the light set's
/// densities where a traced hit's own float error (large near a silhouette) must not enter.
SurfaceHit hitAt(unsigned instance, unsigned primitive, const glm::dvec3& p, const glm::dvec3& position,
                 const glm::dvec3& worldNormal, const glm::dvec3& objectNormal, bool twoSided) {
    SurfaceHit hit;
    hit.position = glm::vec3(position);
    hit.geometricNormal = hit.shadingNormal = glm::vec3(glm::normalize(worldNormal));
    hit.objectNormal = glm::vec3(glm::normalize(objectNormal));
    hit.distance = float(glm::distance(p, position));
    hit.instance = instance;
    hit.primitive = primitive;
    hit.twoSided = twoSided;
    return hit;
}

// --- Quadrature ---

/// Five-point Gauss-Legendre nodes and weights on [-1, 1]: interior nodes only, so no node lies on a
/// cell's edge (a horizon, a silhouette, a triangle edge).
constexpr double kGaussNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
constexpr double kGaussWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                     0.2369268850561891};

/// The 5 x 5 Gauss-Legendre rule on a rectangle.
template <typename F>
double gauss5x5(const F& f, double x0, double x1, double y0, double y1) {
    const double mx = 0.5 * (x0 + x1), hx = 0.5 * (x1 - x0), my = 0.5 * (y0 + y1), hy = 0.5 * (y1 - y0);
    double sum = 0;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) sum += kGaussWeights[i] * kGaussWeights[j] * f(mx + hx * kGaussNodes[i], my + hy * kGaussNodes[j]);
    return sum * hx * hy;
}

/// The integral of f over a rectangle by globally adaptive cubature (as QUADPACK's QAG, in 2D): the
/// piece whose four quarters disagree most with it is quartered next, until the estimated error is
/// below \p eps or 1e-5 of the integral, or after kMaxSplits quarterings. The budget bounds the cost
/// where the integrand is noisy: float densities near a sharp peak are staircases at the 1e-3 level.
template <typename F>
double integrate2D(const F& f, double x0, double x1, double y0, double y1, double eps) {
    constexpr int kMaxSplits = 24;
    struct Piece {
        double x0, x1, y0, y1, quarters[4], value, error;
    };
    auto make = [&](double a0, double a1, double b0, double b1, double coarse) {
        Piece p{a0, a1, b0, b1, {}, 0, 0};
        const double am = 0.5 * (a0 + a1), bm = 0.5 * (b0 + b1);
        p.quarters[0] = gauss5x5(f, a0, am, b0, bm);
        p.quarters[1] = gauss5x5(f, am, a1, b0, bm);
        p.quarters[2] = gauss5x5(f, a0, am, bm, b1);
        p.quarters[3] = gauss5x5(f, am, a1, bm, b1);
        p.value = p.quarters[0] + p.quarters[1] + p.quarters[2] + p.quarters[3];
        p.error = std::fabs(p.value - coarse);
        return p;
    };
    std::vector<Piece> pieces{make(x0, x1, y0, y1, gauss5x5(f, x0, x1, y0, y1))};
    for (int split = 0; split < kMaxSplits; ++split) {
        double value = 0, error = 0;
        for (const Piece& p : pieces) {
            value += p.value;
            error += p.error;
        }
        if (error <= std::max(eps, 1e-5 * std::fabs(value))) break;
        const auto worst = std::max_element(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.error < b.error; });
        const Piece p = *worst;
        pieces.erase(worst);
        const double am = 0.5 * (p.x0 + p.x1), bm = 0.5 * (p.y0 + p.y1);
        pieces.push_back(make(p.x0, am, p.y0, bm, p.quarters[0]));
        pieces.push_back(make(am, p.x1, p.y0, bm, p.quarters[1]));
        pieces.push_back(make(p.x0, am, bm, p.y1, p.quarters[2]));
        pieces.push_back(make(am, p.x1, bm, p.y1, p.quarters[3]));
    }
    double value = 0;
    for (const Piece& p : pieces) value += p.value;
    return value;
}

/// Absolute accuracy of the density's integral over each cell: far below one expected sample.
constexpr double kCellEps = 1e-9;

// --- Histograms of directions ---
//
// Cell edges are placed on every discontinuity of a density (the horizon of a BSDF, the edge of a
// light's cone, an emitter's silhouette), so that the density is smooth inside each cell and the
// quadrature converges: adaptive rules cannot be trusted with a jump inside a cell (for a step
// function the coarse and refined estimates agree, wrongly, for whole ranges of jump positions).

/// An orthonormal basis in double precision.
struct Basis {
    glm::dvec3 x, y, z;
    /// Any basis about an axis.
    explicit Basis(const glm::dvec3& axis) : z(glm::normalize(axis)) {
        const glm::dvec3 helper = std::fabs(z.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        x = glm::normalize(glm::cross(helper, z));
        y = glm::cross(z, x);
    }
    /// The shading frame of a BSDF.
    Basis() : x(1, 0, 0), y(0, 1, 0), z(0, 0, 1) {}
};

/// n cells of equal width between lo and hi.
std::vector<double> uniformEdges(double lo, double hi, int n) {
    std::vector<double> edges;
    for (int i = 0; i <= n; ++i) edges.push_back(i == n ? hi : lo + (hi - lo) * i / n);
    return edges;
}

/// n cells between lo and hi, about \p scale wide near \p centre and growing geometrically away from it
/// (uniform in asinh((x - centre) / scale)): fine cells across a narrow lobe, coarse ones far from it.
std::vector<double> concentratedEdges(double lo, double hi, double centre, double scale, int n) {
    const double v0 = std::asinh((lo - centre) / scale), v1 = std::asinh((hi - centre) / scale);
    std::vector<double> edges;
    for (int i = 0; i <= n; ++i) edges.push_back(i == 0 ? lo : i == n ? hi : centre + scale * std::sinh(v0 + (v1 - v0) * i / n));
    return edges;
}

/// Theta edges of a cone of half-angle \p thetaMax: \p inside cells of equal solid angle, then
/// \p outside cells out to pi (where nothing should land).
std::vector<double> coneEdges(double thetaMax, int inside, int outside) {
    std::vector<double> edges;
    const double cosMax = std::cos(thetaMax);
    for (int i = 0; i < inside; ++i) edges.push_back(std::acos(1 - (1 - cosMax) * i / inside));
    for (int i = 0; i <= outside; ++i) edges.push_back(i == outside ? kPiD : thetaMax + (kPiD - thetaMax) * i / outside);
    return edges;
}

/// Edges of the upper hemisphere, then of the lower one from pi / 2 to pi.
std::vector<double> withLowerHemisphere(std::vector<double> upper, int lowerCells) {
    for (int i = 1; i <= lowerCells; ++i) upper.push_back(i == lowerCells ? kPiD : 0.5 * kPiD * (1 + double(i) / lowerCells));
    return upper;
}

/// Cells in theta (from basis.z) x phi (about it, from basis.x) covering the whole sphere of
/// directions. Phi edges span one turn from any start.
class DirectionHistogram {
public:
    DirectionHistogram(const Basis& basis, std::vector<double> thetaEdges, std::vector<double> phiEdges)
        : basis_(basis), theta_(std::move(thetaEdges)), phi_(std::move(phiEdges)) {}

    std::size_t cells() const { return (theta_.size() - 1) * (phi_.size() - 1); }

    std::size_t cellOf(const glm::dvec3& w) const {
        const double lx = glm::dot(w, basis_.x), ly = glm::dot(w, basis_.y), lz = glm::dot(w, basis_.z);
        const double theta = std::atan2(std::sqrt(lx * lx + ly * ly), lz);
        double phi = std::atan2(ly, lx);
        phi -= 2 * kPiD * std::floor((phi - phi_.front()) / (2 * kPiD));  // into [phi_.front(), + 2 pi)
        return bin(theta_, theta) * (phi_.size() - 1) + bin(phi_, phi);
    }

    glm::dvec3 direction(double theta, double phi) const {
        return std::sin(theta) * (std::cos(phi) * basis_.x + std::sin(phi) * basis_.y) + std::cos(theta) * basis_.z;
    }

    /// The integral of a solid-angle density over each cell.
    std::vector<double> integrate(const std::function<double(const glm::dvec3&)>& density) const {
        std::vector<double> mass(cells());
        for (std::size_t i = 0; i + 1 < theta_.size(); ++i)
            for (std::size_t j = 0; j + 1 < phi_.size(); ++j)
                mass[i * (phi_.size() - 1) + j] = integrate2D(
                    [&](double theta, double phi) { return density(direction(theta, phi)) * std::sin(theta); }, theta_[i],
                    theta_[i + 1], phi_[j], phi_[j + 1], kCellEps);
        return mass;
    }

    std::string describe(std::size_t cell) const {
        const std::size_t i = cell / (phi_.size() - 1), j = cell % (phi_.size() - 1);
        std::ostringstream s;
        s << "theta [" << theta_[i] << ", " << theta_[i + 1] << "] phi [" << phi_[j] << ", " << phi_[j + 1] << "] about ("
          << basis_.z.x << ", " << basis_.z.y << ", " << basis_.z.z << ")";
        return s.str();
    }

private:
    static std::size_t bin(const std::vector<double>& edges, double x) {
        const auto it = std::upper_bound(edges.begin(), edges.end(), x);
        return std::size_t(std::clamp<std::ptrdiff_t>(it - edges.begin() - 1, 0, std::ptrdiff_t(edges.size()) - 2));
    }

    Basis basis_;
    std::vector<double> theta_, phi_;
};

// --- Histograms on an emitter's surface ---

/// A piece of an emitter's object-space surface, parameterised by (s, t) in [0, 1]^2.
struct Patch {
    enum class Kind { Parallelogram, Triangle, SphereCap };
    Kind kind;
    glm::dvec3 a{0}, b{0}, c{0};  // parallelogram: corner and two edges; triangle: vertices; cap: radius a.x
    Basis cap;                    // cap: z from cap.z, from zMin to 1, phi about cap.z
    double zMin = -1;

    Patch(Kind k, const glm::dvec3& pa, const glm::dvec3& pb = glm::dvec3(0), const glm::dvec3& pc = glm::dvec3(0))
        : kind(k), a(pa), b(pb), c(pc) {}

    glm::dvec3 point(double s, double t) const {
        switch (kind) {
            case Kind::Parallelogram: return a + s * b + t * c;
            case Kind::Triangle: return (1 - s) * a + s * (1 - t) * b + s * t * c;  // s from a to the edge bc
            case Kind::SphereCap: break;
        }
        const double z = zMin + (1 - zMin) * s, rho = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPiD * t;
        return a.x * (rho * std::cos(phi) * cap.x + rho * std::sin(phi) * cap.y + z * cap.z);
    }

    /// d point / ds and d point / dt.
    void tangents(double s, double t, glm::dvec3& ds, glm::dvec3& dt) const {
        switch (kind) {
            case Kind::Parallelogram:
                ds = b;
                dt = c;
                return;
            case Kind::Triangle:
                ds = (b - a) + t * (c - b);
                dt = s * (c - b);
                return;
            case Kind::SphereCap: break;
        }
        const double z = zMin + (1 - zMin) * s, rho = std::sqrt(std::max(1e-300, 1 - z * z)), phi = 2 * kPiD * t;
        ds = (1 - zMin) * a.x * (-z / rho * std::cos(phi) * cap.x - z / rho * std::sin(phi) * cap.y + cap.z);
        dt = 2 * kPiD * a.x * (-rho * std::sin(phi) * cap.x + rho * std::cos(phi) * cap.y);
    }

    /// (s, t) of an object-space point on the patch.
    glm::dvec2 coordinates(const glm::dvec3& q) const {
        if (kind == Kind::SphereCap) {
            const glm::dvec3 n = glm::normalize(q);
            double phi = std::atan2(glm::dot(n, cap.y), glm::dot(n, cap.x));
            if (phi < 0) phi += 2 * kPiD;
            return {(glm::dot(n, cap.z) - zMin) / (1 - zMin), phi / (2 * kPiD)};
        }
        // Barycentric-style coordinates along two edges from a
        const glm::dvec3 e1 = kind == Kind::Parallelogram ? b : b - a, e2 = kind == Kind::Parallelogram ? c : c - a, v = q - a;
        const double d00 = glm::dot(e1, e1), d01 = glm::dot(e1, e2), d11 = glm::dot(e2, e2);
        const double d20 = glm::dot(v, e1), d21 = glm::dot(v, e2), denom = d00 * d11 - d01 * d01;
        const double u1 = (d11 * d20 - d01 * d21) / denom, u2 = (d00 * d21 - d01 * d20) / denom;
        if (kind == Kind::Parallelogram) return {u1, u2};
        const double s = u1 + u2;
        return {s, s > 0 ? u2 / s : 0};
    }
};

/// The patches of an emitter instance: its quad, one per triangle, or the cap of its sphere that p sees.
/// An affine map keeps lines tangent, so the silhouette of a transformed sphere seen from p is the
/// circle where the object-space sphere's tangent cone from p touches it: q . p' = r^2.
std::vector<Patch> patchesOf(const Instance& instance, const Prototype& prototype, const glm::vec3& p) {
    if (prototype.sphere) {
        const glm::dvec3 objectP(glm::dmat4(instance.objectFromWorld) * glm::dvec4(glm::dvec3(p), 1));
        Patch patch(Patch::Kind::SphereCap, glm::dvec3(prototype.radius, 0, 0));
        patch.cap = Basis(objectP);
        patch.zMin = double(prototype.radius) / glm::length(objectP);
        return {patch};
    }
    if (instance.areaLight >= 0)  // the unit quad of an area light, in XZ
        return {Patch{Patch::Kind::Parallelogram, glm::dvec3(-0.5, 0, -0.5), glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1)}};
    std::vector<Patch> patches;
    const TriangleMesh& m = prototype.mesh;
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        patches.push_back(Patch{Patch::Kind::Triangle, m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                m.positions[m.indices[3 * t + 2]]});
    return patches;
}

/// Below this |cos| a ray may miss the surface it aims at by float error alone (a sampled point off the
/// surface by 1e-7 of its size is missed by rays closer to tangent than about sqrt(2e-7)).
constexpr double kGrazing = 1e-3;

/// Cells on the surface of one emitter instance (side x side per patch), reached by tracing from a
/// shading point p; the last cell counts samples whose direction does not reach the emitter.
class SurfaceHistogram {
public:
    SurfaceHistogram(const RenderScene& scene, unsigned emitter, const glm::vec3& p, int side)
        : scene_(scene), emitter_(emitter), side_(side), instance_(scene.instances()[emitter]),
          patches_(patchesOf(instance_, scene.prototype(instance_.prototype), p)) {}

    std::size_t cells() const { return patches_.size() * std::size_t(side_ * side_) + 1; }
    std::size_t missCell() const { return cells() - 1; }

    /// The cell of the first hit along a sampled direction. A sample that grazes the emitter (|cos| below
    /// kGrazing at its sampled point) may miss it by float error alone: it is binned at its sampled point.
    std::size_t cellOf(const glm::vec3& p, const LightSample& sample) const {
        SurfaceHit hit;
        if (scene_.intersect(p, sample.wi, kFar, hit) && hit.instance == emitter_)
            return cellAt(glm::dvec3(hit.position), patches_.size() == 1 ? 0 : hit.primitive);
        if (grazes(p, sample)) return cellAt(sampledPoint(p, sample), patchOf(sample));
        return missCell();
    }

    /// Whether a sample meets the emitter at |cos| < kGrazing (by the emitter's own shape).
    bool grazes(const glm::vec3& p, const LightSample& sample) const {
        const std::size_t patch = patchOf(sample);
        const glm::dvec3 x = sampledPoint(p, sample);
        const glm::dvec3 q(glm::dmat4(instance_.objectFromWorld) * glm::dvec4(x, 1));
        const Patch& piece = patches_[patch];
        const glm::dvec3 objectNormal = piece.kind == Patch::Kind::SphereCap ? q
                                        : piece.kind == Patch::Kind::Triangle ? glm::cross(piece.b - piece.a, piece.c - piece.a)
                                                                              : glm::cross(piece.b, piece.c);
        const glm::dvec3 normal = glm::normalize(glm::inverseTranspose(glm::dmat3(instance_.worldFromObject)) * objectNormal);
        return std::fabs(glm::dot(normal, glm::dvec3(sample.wi))) < kGrazing;
    }

    /// For each cell, the integral over the cell of the solid-angle density of the direction from p to a
    /// point x, times dw/dA = |cos| / d^2 at x: the expected fraction of samples landing there. The
    /// density is evaluated at the exact point x (see hitAt); points hidden from p (the far side of a
    /// closed emitter) contribute nothing.
    std::vector<double> integrate(const glm::vec3& p, const std::function<double(const SurfaceHit&)>& density) const {
        std::vector<double> mass(cells(), 0.0);
        const glm::dmat4 worldFromObject(instance_.worldFromObject);
        const glm::dmat3 linear(worldFromObject);
        const glm::dvec3 origin(p);
        const bool twoSided = scene_.prototype(instance_.prototype).mesh.twoSided;
        for (std::size_t k = 0; k < patches_.size(); ++k) {
            const Patch& patch = patches_[k];
            auto integrand = [&](double s, double t) {
                glm::dvec3 ds, dt;
                patch.tangents(s, t, ds, dt);
                const glm::dvec3 normal = glm::cross(linear * ds, linear * dt);  // |normal| = dA_world / (ds dt)
                const glm::dvec3 q = patch.point(s, t), x(worldFromObject * glm::dvec4(q, 1));
                const glm::dvec3 d = x - origin;
                const double distance = glm::length(d);
                SurfaceHit traced;
                if (!scene_.intersect(p, glm::vec3(d / distance), kFar, traced) || traced.instance != emitter_ ||
                    std::fabs(double(traced.distance) - distance) > 1e-4 * distance)
                    return 0.0;
                const glm::dvec3 objectNormal = patch.kind == Patch::Kind::SphereCap ? q : glm::cross(ds, dt);
                const SurfaceHit exact = hitAt(emitter_, unsigned(patches_.size() == 1 ? traced.primitive : k), origin, x,
                                               normal, objectNormal, twoSided);
                return density(exact) * std::fabs(glm::dot(normal, d)) / (distance * distance * distance);
            };
            for (int i = 0; i < side_; ++i)
                for (int j = 0; j < side_; ++j)
                    mass[(k * std::size_t(side_) + std::size_t(i)) * std::size_t(side_) + std::size_t(j)] =
                        integrate2D(integrand, double(i) / side_, double(i + 1) / side_, double(j) / side_,
                                    double(j + 1) / side_, kCellEps);
        }
        return mass;
    }

    std::string describe(std::size_t cell) const {
        if (cell == missCell()) return "directions that miss the emitter (not grazing it)";
        const std::size_t perPatch = std::size_t(side_ * side_), patch = cell / perPatch, rest = cell % perPatch;
        std::ostringstream s;
        s << "patch " << patch << " cell (" << rest / std::size_t(side_) << ", " << rest % std::size_t(side_) << ") of " << side_
          << " x " << side_;
        return s.str();
    }

private:
    std::size_t patchOf(const LightSample& sample) const {
        return patches_.size() == 1 ? 0 : std::size_t(std::max(0, sample.primitive));
    }
    static glm::dvec3 sampledPoint(const glm::vec3& p, const LightSample& sample) {
        return glm::dvec3(p) + double(sample.distance) * glm::dvec3(sample.wi);
    }
    std::size_t cellAt(const glm::dvec3& x, std::size_t patch) const {
        const glm::dvec3 q(glm::dmat4(instance_.objectFromWorld) * glm::dvec4(x, 1));
        const glm::dvec2 st = patches_[patch].coordinates(q);
        auto index = [&](double v) { return std::size_t(std::clamp(int(std::floor(v * side_)), 0, side_ - 1)); };
        return (patch * std::size_t(side_) + index(st.x)) * std::size_t(side_) + index(st.y);
    }

    const RenderScene& scene_;
    unsigned emitter_;
    int side_;
    const Instance& instance_;
    std::vector<Patch> patches_;
};

// --- BSDFs ---

struct BsdfCase {
    std::string name;
    MaterialType type;
    double roughness;      // metal: GGX alpha = roughness^2
    double thetaDegrees;   // of wo from the normal
    double metallic = 0;   // pbr only
    double transmission = 0;
};

std::vector<BsdfCase> bsdfCases() {
    std::vector<BsdfCase> cases;
    for (double theta : {0.0, 60.0, 88.0}) cases.push_back({"diffuse", MaterialType::Diffuse, 0, theta});
    for (double roughness : {0.1, 0.3, 0.6, 1.0})
        for (double theta : {0.0, 30.0, 60.0, 80.0, 88.0}) cases.push_back({"metal", MaterialType::Metal, roughness, theta});
    for (double metallic : {0.0, 1.0})
        for (double roughness : {0.05, 0.3, 0.6, 1.0})
            for (double theta : {0.0, 45.0, 80.0}) cases.push_back({"pbr", MaterialType::Pbr, roughness, theta, metallic});
    for (double roughness : {0.3, 0.6})
        for (double theta : {0.0, 60.0}) cases.push_back({"pbr", MaterialType::Pbr, roughness, theta, 0.2, 0.6});
    for (BsdfCase& c : cases) {
        std::ostringstream name;
        name << c.name;
        if (c.type == MaterialType::Pbr) name << "_metallic" << int(std::lround(c.metallic * 100));
        if (c.transmission > 0) name << "_transmission" << int(std::lround(c.transmission * 100));
        if (c.type != MaterialType::Diffuse) name << "_roughness" << int(std::lround(c.roughness * 100));
        name << "_theta" << int(c.thetaDegrees);
        c.name = name.str();
    }
    return cases;
}

void PrintTo(const BsdfCase& c, std::ostream* os) { *os << c.name; }

struct LightCase;
std::vector<LightCase> lightCases();

/// Every chi-squared test in this file, for the Sidak correction.
std::size_t chi2TestCount();

double chi2Significance() { return sidak(0.01, chi2TestCount()); }

scene::MaterialState materialOf(const BsdfCase& c) {
    if (c.type == MaterialType::Pbr)
        return materials::Pbr::State{glm::dvec3(0.9, 0.6, 0.3), c.metallic, c.roughness, glm::dvec3(0), 1, c.transmission, 1.5};
    return c.type == MaterialType::Diffuse ? material(MaterialType::Diffuse, glm::dvec3(0.7, 0.5, 0.3))
                                           : material(MaterialType::Metal, glm::dvec3(0.95, 0.64, 0.54), c.roughness);
}

/// The azimuth of every view direction: off the x axis, so that no symmetry hides an error.
constexpr double kViewPhi = 0.6;

/// The view direction of a case.
glm::vec3 viewOf(const BsdfCase& c) {
    const double theta = c.thetaDegrees * kPiD / 180, phi = kViewPhi;
    return glm::vec3(glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
}

/// Histogram cells for a case in the shading frame, 20 x 40 over the upper hemisphere (the horizon is
/// an edge) and 2 x 40 below it. For metal the cells are concentrated about the mirror direction, about
/// as fine as the lobe (2 alpha) there.
DirectionHistogram histogramOf(const BsdfCase& c) {
    constexpr double kHalfPi = 0.5 * kPiD;
    if (c.type == MaterialType::Diffuse)
        return DirectionHistogram(Basis(), withLowerHemisphere(uniformEdges(0, kHalfPi, 20), 2), uniformEdges(0, 2 * kPiD, 40));
    const double alpha = c.roughness * c.roughness, theta = c.thetaDegrees * kPiD / 180, phi = kViewPhi + kPiD;
    const double phiScale = theta > 0 ? 2 * alpha / std::sin(theta) : 1e3;  // a lobe about the pole: uniform in phi
    std::vector<double> thetaEdges = concentratedEdges(0, kHalfPi, theta, 2 * alpha, 20);
    if (c.transmission > 0) {
        // The thin wall's transmitted lobe is the reflected one mirrored through the surface
        for (std::size_t i = thetaEdges.size() - 1; i-- > 0;) thetaEdges.push_back(kPiD - thetaEdges[i]);
    } else {
        thetaEdges = withLowerHemisphere(thetaEdges, 2);
    }
    return DirectionHistogram(Basis(), thetaEdges, concentratedEdges(phi - kPiD, phi + kPiD, phi, phiScale, 40));
}

std::vector<double> pdfMasses(const Bsdf& bsdf, const glm::vec3& wo, const DirectionHistogram& histogram) {
    return histogram.integrate([&](const glm::dvec3& wi) { return double(bsdf.pdf(wo, glm::normalize(glm::vec3(wi)))); });
}

/// A seed from a case's name (FNV-1a), the same with every standard library.
std::uint64_t seedOf(const std::string& name) {
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (char ch : name) hash = (hash ^ std::uint64_t(static_cast<unsigned char>(ch))) * 0x100000001b3ull;
    return hash;
}

double relativeError(double value, double reference) { return std::fabs(value - reference) / std::fabs(reference); }

class SamplingBsdf : public ::testing::TestWithParam<BsdfCase> {};

TEST_P(SamplingBsdf, SampledPdfEqualsPdf) {
    const BsdfCase& c = GetParam();
    const Bsdf bsdf(materialOf(c));
    const glm::vec3 wo = viewOf(c);
    Rng rng(seedOf(c.name), 1, 0, 0);
    double worst = 0, worstPdf = 0;
    glm::vec3 worstWi(0);
    int sampled = 0;
    for (int i = 0; i < 20000; ++i) {
        BsdfSample s;
        const glm::vec2 u = rng.uniform2();
        if (!bsdf.sample(wo, u, rng.uniform(), s)) continue;
        ++sampled;
        ASSERT_FALSE(s.specular);
        ASSERT_NEAR(glm::length(s.wi), 1, 1e-5);
        if (c.transmission == 0) {
            ASSERT_GT(s.wi.z, 0) << "a reflection below the surface was reported as sampled";
        }
        const double error = relativeError(s.pdf, bsdf.pdf(wo, s.wi));
        if (error > worst) {
            worst = error;
            worstWi = s.wi;
            worstPdf = s.pdf;
        }
    }
    EXPECT_GT(sampled, 1000);
    EXPECT_LE(worst, 1e-3) << "sample() reports a pdf that differs from pdf(wo, wi) for the same direction; worst at wi = ("
                           << worstWi.x << ", " << worstWi.y << ", " << worstWi.z << "): sampled pdf " << worstPdf
                           << ", pdf(wo, wi) " << bsdf.pdf(wo, worstWi);
}

TEST_P(SamplingBsdf, WeightIsEvalOverPdf) {
    const BsdfCase& c = GetParam();
    const Bsdf bsdf(materialOf(c));
    const glm::vec3 wo = viewOf(c);
    Rng rng(seedOf(c.name), 2, 0, 0);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        BsdfSample s;
        const glm::vec2 u = rng.uniform2();
        if (!bsdf.sample(wo, u, rng.uniform(), s)) continue;
        const glm::vec3 expected = bsdf.eval(wo, s.wi) / bsdf.pdf(wo, s.wi);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, relativeError(s.weight[k], expected[k]));
    }
    EXPECT_LE(worst, 1e-3) << "the sample weight is not eval(wo, wi) / pdf(wo, wi)";
}

TEST_P(SamplingBsdf, Chi2SampledDirectionsMatchPdf) {
    const BsdfCase& c = GetParam();
    const Bsdf bsdf(materialOf(c));
    const glm::vec3 wo = viewOf(c);
    const DirectionHistogram histogram = histogramOf(c);
    constexpr int kSamples = 500000;
    // One cell per direction cell, and the last for samples that sample() declines (below the horizon)
    std::vector<double> observed(histogram.cells() + 1, 0.0);
    Rng rng(seedOf(c.name), 3, 0, 0);
    for (int i = 0; i < kSamples; ++i) {
        BsdfSample s;
        const glm::vec2 u = rng.uniform2();
        observed[bsdf.sample(wo, u, rng.uniform(), s) ? histogram.cellOf(glm::dvec3(s.wi)) : histogram.cells()] += 1;
    }
    std::vector<double> expected = pdfMasses(bsdf, wo, histogram);
    const double total = std::accumulate(expected.begin(), expected.end(), 0.0);
    EXPECT_LE(total, 1 + 1e-4) << "pdf(wo, wi) integrates to more than 1: the cell of declined samples expects none";
    expected.push_back(std::max(0.0, 1 - total));
    for (double& e : expected) e *= kSamples;
    EXPECT_TRUE(chi2Test(observed, expected, kSamples, chi2Significance(), [&](std::size_t cell) {
        return cell == histogram.cells() ? std::string("declined samples") : histogram.describe(cell);
    }));
}

TEST_P(SamplingBsdf, PdfIntegratesToTheSampledFraction) {
    const BsdfCase& c = GetParam();
    const Bsdf bsdf(materialOf(c));
    const glm::vec3 wo = viewOf(c);
    const std::vector<double> masses = pdfMasses(bsdf, wo, histogramOf(c));
    const double integral = std::accumulate(masses.begin(), masses.end(), 0.0);
    EXPECT_LE(integral, 1 + 1e-4) << "the pdf integrates to more than 1 over the sphere";
    if (c.type == MaterialType::Diffuse) {
        EXPECT_NEAR(integral, 1, 1e-4);
    } else if (c.type == MaterialType::Metal && c.thetaDegrees == 0) {
        // Seen along the normal, visible normals are distributed as D(h) cos(theta_h), whose share below
        // theta_h is tan^2 / (alpha^2 + tan^2); a reflection stays above the horizon when theta_h < 45
        // degrees, so the pdf integrates to 1 / (1 + alpha^2)
        const double alpha = c.roughness * c.roughness;
        EXPECT_NEAR(integral, 1 / (1 + alpha * alpha), 1e-4);
    }
    // The rest is what sample() declines, below the horizon
    constexpr int kSamples = 200000;
    Rng rng(seedOf(c.name), 4, 0, 0);
    int accepted = 0;
    for (int i = 0; i < kSamples; ++i) {
        BsdfSample s;
        const glm::vec2 u = rng.uniform2();
        accepted += bsdf.sample(wo, u, rng.uniform(), s) ? 1 : 0;
    }
    const double fraction = double(accepted) / kSamples, sigma = std::sqrt(std::max(0.0, integral * (1 - integral)) / kSamples);
    EXPECT_NEAR(fraction, integral, 5 * sigma + 1e-4) << "the share of samples sample() returns is not the pdf's integral";
}

INSTANTIATE_TEST_SUITE_P(, SamplingBsdf, ::testing::ValuesIn(bsdfCases()),
                         [](const ::testing::TestParamInfo<BsdfCase>& param) { return param.param.name; });

// --- Delta BSDFs ---

/// Fresnel reflectance of unpolarised light from a medium of index n1 into n2, by Snell's law.
double fresnelReference(double cosI, double n1, double n2) {
    const double sinT = n1 / n2 * std::sqrt(std::max(0.0, 1 - cosI * cosI));
    if (sinT >= 1) return 1;
    const double cosT = std::sqrt(1 - sinT * sinT);
    const double rs = (n1 * cosI - n2 * cosT) / (n1 * cosI + n2 * cosT);
    const double rp = (n2 * cosI - n1 * cosT) / (n2 * cosI + n1 * cosT);
    return 0.5 * (rs * rs + rp * rp);
}

glm::vec3 direction(double thetaDegrees, double phi, bool upper = true) {
    const double theta = thetaDegrees * kPiD / 180;
    return glm::vec3(glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), (upper ? 1 : -1) * std::cos(theta)));
}

TEST(SamplingDeltaBsdf, MirrorMetalReflectsExactlyWithSchlickWeight) {
    const glm::dvec3 color(0.9, 0.6, 0.3);
    for (double roughness : {0.0, 0.03}) {  // alpha 0 and 9e-4, both below the 1e-3 mirror limit
        const Bsdf bsdf(material(MaterialType::Metal, color, roughness));
        EXPECT_TRUE(bsdf.isSpecular());
        for (double theta : {0.0, 30.0, 60.0, 85.0, 89.5}) {
            SCOPED_TRACE("roughness " + std::to_string(roughness) + ", theta " + std::to_string(theta));
            const glm::vec3 wo = direction(theta, 2.1);
            BsdfSample s;
            ASSERT_TRUE(bsdf.sample(wo, {0.3f, 0.7f}, 0.5f, s));
            EXPECT_TRUE(s.specular);
            EXPECT_EQ(s.wi, glm::vec3(-wo.x, -wo.y, wo.z));
            const double m = std::pow(1 - double(wo.z), 5);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.weight[k], color[k] + (1 - color[k]) * m, 1e-6);
            EXPECT_EQ(bsdf.pdf(wo, s.wi), 0.0f);
            EXPECT_EQ(bsdf.eval(wo, s.wi), glm::vec3(0));
        }
    }
}

TEST(SamplingDeltaBsdf, GlassReflectsWithFresnelProbabilityAndRefractsBySnell) {
    const glm::dvec3 tint(0.9, 0.8, 0.7);
    for (double ior : {1.33, 1.5, 2.4}) {
        const Bsdf bsdf(material(MaterialType::Glass, tint, 0, ior));
        EXPECT_TRUE(bsdf.isSpecular());
        for (bool entering : {true, false}) {
            const double n1 = entering ? 1 : ior, n2 = entering ? ior : 1, eta = n2 / n1;
            for (double theta : {0.0, 20.0, 40.0, 60.0, 80.0, 89.0}) {
                SCOPED_TRACE("ior " + std::to_string(ior) + (entering ? ", entering" : ", leaving") + ", theta " + std::to_string(theta));
                const glm::vec3 wo = direction(theta, 0.8, entering);
                const double cosI = std::fabs(double(wo.z));
                const double f = fresnelReference(cosI, n1, n2);
                EXPECT_NEAR(fresnelDielectric(float(cosI), float(eta)), f, 1e-5);
                EXPECT_EQ(bsdf.pdf(wo, glm::vec3(-wo.x, -wo.y, wo.z)), 0.0f);
                // Reflection below F
                BsdfSample s;
                ASSERT_TRUE(bsdf.sample(wo, {0.5f, 0.5f}, float(f * 0.999), s));
                EXPECT_TRUE(s.specular);
                EXPECT_EQ(s.wi, glm::vec3(-wo.x, -wo.y, wo.z));
                EXPECT_EQ(s.weight, glm::vec3(1));
                if (f >= 1) {  // total internal reflection: nothing else, whatever uLobe is
                    ASSERT_TRUE(bsdf.sample(wo, {0.5f, 0.5f}, 0.9999999f, s));
                    EXPECT_EQ(s.wi, glm::vec3(-wo.x, -wo.y, wo.z));
                    continue;
                }
                // Transmission above F: Snell's law, the opposite side, radiance scaled by 1 / eta^2
                ASSERT_TRUE(bsdf.sample(wo, {0.5f, 0.5f}, float(f + (1 - f) * 0.001), s));
                EXPECT_TRUE(s.specular);
                EXPECT_NEAR(glm::length(s.wi), 1, 1e-6);
                EXPECT_LT(s.wi.z * wo.z, 0) << "the transmitted direction is on the incident side";
                const double sinI = std::sqrt(std::max(0.0, 1 - cosI * cosI));
                const double sinT = std::sqrt(double(s.wi.x) * s.wi.x + double(s.wi.y) * s.wi.y);
                EXPECT_NEAR(n1 * sinI, n2 * sinT, 1e-6);
                if (sinI > 1e-3) {  // in the plane of incidence, on the other side of the normal
                    EXPECT_NEAR(s.wi.x * wo.y - s.wi.y * wo.x, 0, 1e-6);
                    EXPECT_LT(s.wi.x * wo.x + s.wi.y * wo.y, 0);
                }
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.weight[k], tint[k] / (eta * eta), 1e-5);
                EXPECT_EQ(bsdf.pdf(wo, s.wi), 0.0f);
                EXPECT_EQ(bsdf.eval(wo, s.wi), glm::vec3(0));
            }
        }
    }
}

TEST(SamplingDeltaBsdf, EmissiveDoesNotScatter) {
    const Bsdf bsdf(material(MaterialType::Emissive, glm::dvec3(1)));
    const glm::vec3 wo = direction(30, 0.2), wi = direction(50, 2.0);
    BsdfSample s;
    EXPECT_FALSE(bsdf.sample(wo, {0.3f, 0.6f}, 0.5f, s));
    EXPECT_EQ(bsdf.pdf(wo, wi), 0.0f);
    EXPECT_EQ(bsdf.eval(wo, wi), glm::vec3(0));
}

TEST(SamplingDeltaBsdf, NothingIsScatteredFromBelowAnOpaqueSurface) {
    const glm::vec3 below = direction(40, 1.0, false), wi = direction(20, 3.0);
    for (const scene::MaterialState& m : {material(MaterialType::Diffuse, glm::dvec3(0.5)),
                                          material(MaterialType::Metal, glm::dvec3(0.5), 0.5),
                                          material(MaterialType::Metal, glm::dvec3(0.5), 0),
                                          material(MaterialType::Pbr, glm::dvec3(0.5), 0.5),
                                          material(MaterialType::Pbr, glm::dvec3(0.5), 0)}) {
        const Bsdf bsdf(m);
        BsdfSample s;
        EXPECT_FALSE(bsdf.sample(below, {0.3f, 0.6f}, 0.5f, s));
        EXPECT_EQ(bsdf.pdf(below, wi), 0.0f);
        EXPECT_EQ(bsdf.eval(below, wi), glm::vec3(0));
    }
}

// --- Lights ---

/// A scene made ready for light sampling at frame 1: the Embree scene, the snapshot and the light set.
class LightWorld {
public:
    explicit LightWorld(scene::SceneDesc desc, scene::LightSamplerKind sampler = scene::LightSamplerKind::Auto, double time = 1)
        : desc_(std::move(desc)), scene_(desc_, device_), frame_(scene::evaluate(desc_, time)) {
        scene_.update(frame_);
        lights_ = std::make_unique<LightSet>(frame_, scene_, nullptr, nullptr, sampler);
    }
    const RenderScene& scene() const { return scene_; }
    const LightSet& lights() const { return *lights_; }
    /// The first instance that emits.
    unsigned emitter() const {
        for (unsigned i = 0; i < scene_.instances().size(); ++i)
            if (lights_->isEmitter(i)) return i;
        ADD_FAILURE() << "no emitting instance";
        return 0;
    }

private:
    scene::SceneDesc desc_;
    EmbreeDevice device_;
    RenderScene scene_;
    scene::FrameSnapshot frame_;
    std::unique_ptr<LightSet> lights_;
};

enum class LightHistogram {
    Cone,         ///< directions about the sphere's centre, theta cells of equal solid angle inside the cone
    Surface,      ///< the traced hit on the emitter's surface
    Environment,  ///< directions about the shading normal
    Disc,         ///< directions about a directional light's disc, theta cells of equal solid angle inside it
};

struct LightCase {
    std::string name;
    std::function<scene::SceneDesc()> scene;
    glm::vec3 p, n;             // the shading point and its normal
    LightHistogram histogram;
    int side = 0;               // surface histograms: cells per patch side
    glm::dvec3 discTowards{0};  // disc histograms: towards the disc's centre, and its angular radius
    double discRadius = 0;
};

std::vector<LightCase> lightCases() {
    const glm::vec3 origin(0), up(0, 1, 0);
    return {
        {"sphere_light", [] { return sceneWith({sphereLight({0.3, 2, 0.2}, 0.5, 10)}); }, origin, up, LightHistogram::Cone},
        {"sphere_light_near", [] { return sceneWith({sphereLight({0.2, 1.2, -0.4}, 1, 10)}); }, origin, up, LightHistogram::Cone},
        {"sphere_light_distant", [] { return sceneWith({sphereLight({3, 9, -4}, 0.05, 10)}); }, origin, up, LightHistogram::Cone},
        {"point_light_sized", [] { return sceneWith({pointLight({-0.4, 1.5, 0.3}, 10, 0.4)}); }, origin, up, LightHistogram::Cone},
        // The shading point well inside the cone's core: every direction to the sphere is emitted to
        {"spot_light_sized", [] { return sceneWith({spotLight({0.3, 2, -0.2}, {-0.1, -1, 0.1}, 40, 0.2, 10, 0.3)}); }, origin, up,
         LightHistogram::Cone},
        {"quad_light", [] { return sceneWith({quadLight({0.8, 2, -0.3}, {-0.4, -1, 0.3}, {1.5, 0.8}, 5)}); }, origin, up,
         LightHistogram::Surface, 20},
        {"emissive_sphere_uniform_scale",
         [] { return sceneWith({}, {emissiveObject(shape(ShapeType::Sphere, glm::dvec3(1), 1), {0.2, 1.5, 0.3}, {20, 30, 40}, glm::dvec3(0.4), 4)}); },
         origin, up, LightHistogram::Cone},
        {"emissive_ellipsoid",
         [] { return sceneWith({}, {emissiveObject(shape(ShapeType::Sphere), {0.3, 1.8, -0.2}, {10, 30, 50}, {1.6, 0.6, 1.0}, 4)}); },
         origin, up, LightHistogram::Surface, 16},
        {"emissive_box",
         [] { return sceneWith({}, {emissiveObject(shape(ShapeType::Box), {0.4, 2, 0.5}, {25, 40, 10}, glm::dvec3(0.7), 4)}); },
         origin, up, LightHistogram::Surface, 4},
        {"emissive_box_sheared",
         [] {
             // A rotated box under a non-uniformly scaled parent: a shear, with a different area scale per face
             return sceneWith({}, {pivot({0, 2, 0}, {0, 0, 30}, {1.5, 0.5, 1.0}),
                                   emissiveObject(shape(ShapeType::Box, {1, 0.8, 1.2}), {0.2, 0, 0.3}, {30, 45, 0}, {0.5, 1, 0.8}, 4, 0)});
         },
         origin, up, LightHistogram::Surface, 4},
        {"emissive_disk_back_side",
         [] {
             // A two-sided disk, non-uniformly scaled, whose front faces away from the shading point
             return sceneWith({}, {emissiveObject(shape(ShapeType::Disk, glm::dvec3(1), 0.6), {-0.3, 1.7, 0.4}, {15, 0, -20}, {1.5, 1, 0.7}, 4)});
         },
         origin, up, LightHistogram::Surface, 2},
        {"environment",
         [] {
             scene::SceneDesc s;
             setConstantEnvironment(s, glm::dvec3(0.5, 0.6, 0.7));
             return s;
         },
         origin, glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f)), LightHistogram::Environment},
        // A sun with an angle (Blender's default, 0.526 degrees: a cone whose 1 - cos is 1e-5) and a wide one
        {"directional_angle_sun", [] { return sceneWith({directionalLight({-0.3, -1, 0.4}, 2, 0.526)}); }, origin, up, LightHistogram::Disc, 0,
         glm::normalize(glm::dvec3(0.3, 1, -0.4)), 0.263 * kPiD / 180},
        {"directional_angle_wide", [] { return sceneWith({directionalLight({0.5, -1, 0.2}, 2, 12)}); }, origin, up, LightHistogram::Disc, 0,
         glm::normalize(glm::dvec3(-0.5, 1, -0.2)), 6 * kPiD / 180},
    };
}

void PrintTo(const LightCase& c, std::ostream* os) { *os << c.name; }

std::size_t chi2TestCount() { return bsdfCases().size() + lightCases().size(); }

/// The centre and radius of a spherical emitter instance, from its transform.
void sphereOf(const RenderScene& scene, unsigned emitter, glm::dvec3& centre, double& radius) {
    const Instance& instance = scene.instances()[emitter];
    centre = glm::dvec3(instance.worldFromObject[3]);
    radius = double(scene.prototype(instance.prototype).radius) * glm::length(glm::dvec3(instance.worldFromObject[0]));
}

class SamplingLight : public ::testing::TestWithParam<LightCase> {};

TEST_P(SamplingLight, SampledPdfEqualsPdfOfTheTracedHit) {
    const LightCase& c = GetParam();
    const LightWorld world(c.scene());
    const LightSet& lights = world.lights();
    ASSERT_EQ(lights.size(), 1u);
    std::unique_ptr<SurfaceHistogram> shape;
    const bool infinite = c.histogram == LightHistogram::Environment || c.histogram == LightHistogram::Disc;
    if (!infinite) shape = std::make_unique<SurfaceHistogram>(world.scene(), world.emitter(), c.p, 1);
    constexpr int kSamples = 20000;
    Rng rng(seedOf(c.name), 1, 0, 0);
    int sampled = 0, missed = 0, grazing = 0;
    double worst = 0, worstDistance = 0, worstCos = 0;
    glm::vec3 worstWi(0);
    for (int i = 0; i < kSamples; ++i) {
        LightSample s;
        if (!lights.sample(0, 1, c.p, c.n, rng.uniform2(), s)) continue;
        ++sampled;
        ASSERT_FALSE(s.delta);
        ASSERT_NEAR(glm::length(s.wi), 1, 1e-5);
        ASSERT_GT(s.pdf, 0);
        SurfaceHit hit;
        const bool found = world.scene().intersect(c.p, s.wi, kFar, hit);
        if (infinite) {
            EXPECT_FALSE(found);
            EXPECT_TRUE(std::isinf(s.distance));
            const bool disc = c.histogram == LightHistogram::Disc;
            // A disc's samples lie in its cone
            if (disc) {
                EXPECT_GE(glm::dot(glm::normalize(glm::dvec3(s.wi)), c.discTowards), std::cos(c.discRadius)) << "a sample outside the disc";
            }
            worst = std::max(worst, relativeError(s.pdf, disc ? lights.pdfDistant(s.wi) : lights.pdfEnvironment(s.wi, c.n)));
            continue;
        }
        // Near-tangent rays may miss by float error alone
        if (shape->grazes(c.p, s)) {
            ++grazing;
            continue;
        }
        if (!found || hit.instance != unsigned(s.instance)) {
            ++missed;
            continue;
        }
        // A traced hit's position and normal carry float error that grows about as 1 / cos^2 towards a
        // silhouette (an Embree sphere hit at |cos| 0.01 moves pdfHit by 4e-3): compare where the density
        // is well conditioned
        if (std::fabs(glm::dot(hit.geometricNormal, s.wi)) < 0.05) continue;
        const double error = relativeError(s.pdf, lights.pdfHit(c.p, glm::vec3(0), hit));
        if (error > worst) {
            worst = error;
            worstWi = s.wi;
            worstCos = std::fabs(glm::dot(hit.geometricNormal, s.wi));
        }
        worstDistance = std::max(worstDistance, relativeError(s.distance, hit.distance));
    }
    EXPECT_GT(sampled, kSamples / 10);
    EXPECT_LE(grazing, sampled / 100) << "an unexpected share of samples graze the emitter";
    EXPECT_EQ(missed, 0) << "sampled directions that do not reach the sampled emitter";
    EXPECT_LE(worst, 1e-3) << "sample() reports a pdf that differs from pdfHit / pdfEnvironment for the same direction; worst at wi = ("
                           << worstWi.x << ", " << worstWi.y << ", " << worstWi.z << "), |cos| " << worstCos << " at the hit";
    EXPECT_LE(worstDistance, 1e-3) << "sample() reports a distance that differs from the traced hit's";
}

TEST_P(SamplingLight, Chi2SampledDirectionsMatchPdf) {
    const LightCase& c = GetParam();
    const LightWorld world(c.scene());
    const LightSet& lights = world.lights();
    const RenderScene& scene = world.scene();
    constexpr int kSamples = 200000;
    Rng rng(seedOf(c.name), 2, 0, 0);

    // The cells, their expected masses from the densities the integrator uses, and a way to bin a sample
    std::vector<double> expected;
    std::function<std::size_t(const LightSample&)> cellOf;
    std::function<std::string(std::size_t)> describe;
    std::unique_ptr<DirectionHistogram> directions;
    std::unique_ptr<SurfaceHistogram> surface;
    if (c.histogram == LightHistogram::Surface) {
        const unsigned emitter = world.emitter();
        surface = std::make_unique<SurfaceHistogram>(scene, emitter, c.p, c.side);
        expected = surface->integrate(c.p, [&](const SurfaceHit& hit) { return double(lights.pdfHit(c.p, glm::vec3(0), hit)); });
        cellOf = [&](const LightSample& s) { return surface->cellOf(c.p, s); };
        describe = [&](std::size_t cell) { return surface->describe(cell); };
    } else {
        std::function<double(const glm::dvec3&)> density;
        if (c.histogram == LightHistogram::Cone) {
            glm::dvec3 centre;
            double radius;
            sphereOf(scene, world.emitter(), centre, radius);
            const glm::dvec3 toCentre = centre - glm::dvec3(c.p);
            directions = std::make_unique<DirectionHistogram>(
                Basis(toCentre), coneEdges(std::asin(radius / glm::length(toCentre)), 10, 4), uniformEdges(0, 2 * kPiD, 20));
            density = [&](const glm::dvec3& w) {
                SurfaceHit hit;
                if (!scene.intersect(c.p, glm::vec3(w), kFar, hit) || !lights.isEmitter(hit.instance)) return 0.0;
                return double(lights.pdfHit(c.p, glm::vec3(0), hit));
            };
        } else if (c.histogram == LightHistogram::Disc) {
            directions = std::make_unique<DirectionHistogram>(Basis(c.discTowards), coneEdges(c.discRadius, 10, 4), uniformEdges(0, 2 * kPiD, 20));
            density = [&](const glm::dvec3& w) { return double(lights.pdfDistant(glm::vec3(w))); };
        } else {
            directions = std::make_unique<DirectionHistogram>(
                Basis(glm::dvec3(c.n)), withLowerHemisphere(uniformEdges(0, 0.5 * kPiD, 10), 10), uniformEdges(0, 2 * kPiD, 40));
            density = [&](const glm::dvec3& w) { return double(lights.pdfEnvironment(glm::vec3(w), c.n)); };
        }
        expected = directions->integrate(density);
        cellOf = [&](const LightSample& s) { return directions->cellOf(glm::dvec3(s.wi)); };
        describe = [&](std::size_t cell) { return directions->describe(cell); };
    }
    const std::size_t declinedCell = expected.size();
    const double total = std::accumulate(expected.begin(), expected.end(), 0.0);
    EXPECT_LE(total, 1 + 1e-4) << "the solid-angle density integrates to more than 1";
    expected.push_back(std::max(0.0, 1 - total));
    for (double& e : expected) e *= kSamples;

    std::vector<double> observed(expected.size(), 0.0);
    for (int i = 0; i < kSamples; ++i) {
        LightSample s;
        observed[lights.sample(0, 1, c.p, c.n, rng.uniform2(), s) ? cellOf(s) : declinedCell] += 1;
    }
    EXPECT_TRUE(chi2Test(observed, expected, kSamples, chi2Significance(), [&](std::size_t cell) {
        return cell == declinedCell ? std::string("declined samples") : describe(cell);
    }));
}

INSTANTIATE_TEST_SUITE_P(, SamplingLight, ::testing::ValuesIn(lightCases()),
                         [](const ::testing::TestParamInfo<LightCase>& param) { return param.param.name; });

TEST(SamplingLights, SmallAndDistantSpheresAreSampledInTheirExactCone) {
    // The cone a sphere of radius r subtends at distance d: half-angle asin(r / d), solid angle
    // 2 pi (1 - cos), where 1 - cos = (r/d)^2 / (1 + sqrt(1 - (r/d)^2)) without cancellation. A sun
    // (r/d 4.7e-3) and smaller, farther lights still have to be sampled inside it, with its density
    constexpr double kDistance = 10;
    for (double ratio : {0.2, 4.7e-3, 1e-3, 1e-4}) {
        SCOPED_TRACE("radius / distance " + std::to_string(ratio));
        const glm::dvec3 centre = kDistance * glm::normalize(glm::dvec3(0.3, 0.9, -0.4));
        const LightWorld world(sceneWith({sphereLight(centre, ratio * kDistance, 10)}));
        const double sin2 = ratio * ratio, oneMinusCos = sin2 / (1 + std::sqrt(1 - sin2));
        const double exactPdf = 1 / (2 * kPiD * oneMinusCos);
        const glm::dvec3 axis = glm::normalize(centre);
        Rng rng(11, 0, 0, 0);
        constexpr int kSamples = 10000;
        int declined = 0, outside = 0;
        double worstPdf = 0, meanFraction = 0;
        for (int i = 0; i < kSamples; ++i) {
            LightSample s;
            if (!world.lights().sample(0, 1, glm::vec3(0), glm::vec3(0, 1, 0), rng.uniform2(), s)) {
                ++declined;
                continue;
            }
            worstPdf = std::max(worstPdf, relativeError(s.pdf, exactPdf));
            // 1 - cos(theta) from the centre direction, accurately: 2 sin^2(theta / 2)
            const double half = 0.5 * glm::length(glm::dvec3(s.wi) - axis), fraction = 2 * half * half / oneMinusCos;
            if (fraction > 1 + 1e-3) ++outside;
            meanFraction += fraction / kSamples;
        }
        EXPECT_EQ(declined, 0) << "a sphere light outside which the point lies declines to be sampled";
        EXPECT_LE(worstPdf, 1e-3) << "the cone density differs from 1 / (2 pi (1 - cos theta_max))";
        EXPECT_EQ(outside, 0) << "sampled directions outside the cone the sphere subtends (they miss it)";
        // Uniform in solid angle: (1 - cos theta) / (1 - cos theta_max) is uniform on [0, 1]
        EXPECT_NEAR(meanFraction, 0.5, 5 / std::sqrt(12.0 * kSamples)) << "directions are not uniform in the cone";
    }
}

class SamplingLightSelection : public ::testing::TestWithParam<scene::LightSamplerKind> {};

TEST_P(SamplingLightSelection, SelectionProbabilityIsInEveryDensity) {
    // Nine lights and the environment: more than kSampleAllLimit, so one light is chosen (by the tree
    // or uniformly), and each density carries the probability of choosing its light
    std::vector<scene::LightDesc> many;
    for (int i = 0; i < 8; ++i) many.push_back(pointLight({i, 5, 0}, 1 + i));
    many.push_back(sphereLight({0.5, 2, 0}, 0.5, 10));
    scene::SceneDesc s = sceneWith(many);
    setConstantEnvironment(s, glm::dvec3(1));
    const LightWorld world(s, GetParam());
    const LightSet& lights = world.lights();
    ASSERT_EQ(lights.size(), 10u);
    ASSERT_FALSE(lights.sampleAll());
    ASSERT_EQ(lights.sampler(), GetParam());
    const glm::vec3 p(0), n(0, 1, 0);
    const double cone = 1 / (2 * kPiD * (1 - std::sqrt(1 - 0.25 / (0.25 + 4))));
    int areaSamples = 0, environmentSamples = 0;
    double total = 0;
    for (std::size_t index = 0; index < lights.size(); ++index) {
        const float select = lights.selection(p, n, index);
        total += select;
        if (GetParam() == scene::LightSamplerKind::Uniform) {
            EXPECT_FLOAT_EQ(select, 0.1f);
        }
        LightSample sample;
        ASSERT_TRUE(lights.sample(index, select, p, n, {0.3f, 0.6f}, sample));
        if (sample.delta) {
            EXPECT_FLOAT_EQ(sample.pdf, select);
        } else if (sample.instance >= 0) {
            ++areaSamples;
            EXPECT_NEAR(sample.pdf, cone * select, 1e-4 * cone);
            SurfaceHit hit;
            ASSERT_TRUE(world.scene().intersect(p, sample.wi, kFar, hit));
            EXPECT_NEAR(lights.pdfHit(p, n, hit), sample.pdf, 1e-4 * sample.pdf);
        } else {
            ++environmentSamples;
            EXPECT_NEAR(sample.pdf, glm::dot(sample.wi, n) / kPiD * select, 1e-6);
            EXPECT_FLOAT_EQ(lights.pdfEnvironment(sample.wi, n), sample.pdf);
        }
    }
    EXPECT_NEAR(total, 1, 1e-5);
    EXPECT_EQ(areaSamples, 1);
    EXPECT_EQ(environmentSamples, 1);
}

INSTANTIATE_TEST_SUITE_P(Samplers, SamplingLightSelection, ::testing::Values(scene::LightSamplerKind::Tree, scene::LightSamplerKind::Uniform),
                         [](const auto& param) { return param.param == scene::LightSamplerKind::Tree ? std::string("tree") : std::string("uniform"); });

TEST(SamplingLights, AutoSamplesAllOfFewLightsAndUsesTheTreeForMany) {
    std::vector<scene::LightDesc> lights;
    for (int i = 0; i < 8; ++i) lights.push_back(pointLight({i, 5, 0}, 1));
    EXPECT_EQ(LightWorld(sceneWith(lights)).lights().sampler(), scene::LightSamplerKind::All);
    lights.push_back(pointLight({9, 5, 0}, 1));
    EXPECT_EQ(LightWorld(sceneWith(lights)).lights().sampler(), scene::LightSamplerKind::Tree);
    EXPECT_EQ(LightWorld(sceneWith(lights), scene::LightSamplerKind::All).lights().sampler(), scene::LightSamplerKind::All);
}

TEST(SamplingLights, TreeBoundsEveryLightKind) {
    // Each kind's bounds in the tree: a light is chosen only where it can send light; a quad facing
    // away, a spot aimed away, and an emissive panel facing away are never chosen above them
    std::vector<scene::LightDesc> lights;
    for (int i = 0; i < 6; ++i) lights.push_back(pointLight({i, -5, 0}, 1));  // below the floor: never chosen
    lights.push_back(spotLight({0, 3, 0}, {0, 1, 0}, 20, 0.1, 50));              // aimed up: never chosen from below it
    lights.push_back(quadLight({0, 2, 0}, {0, 1, 0}, {1, 1}, 5));                // faces up: never chosen
    lights.push_back(sphereLight({1, 2, 0}, 0.3, 10));
    lights.push_back(directionalLight({0, -1, 0}, 1));
    scene::SceneDesc s = sceneWith(lights, {emissiveObject(shape(ShapeType::Disk, glm::dvec3(1), 0.5), {-1, 2, 0}, {0, 0, 0}, glm::dvec3(1), 4)});
    const LightWorld world(s, scene::LightSamplerKind::Tree);
    const LightSet& set = world.lights();
    ASSERT_EQ(set.size(), 11u);
    // Which light is which: sampled from high above all of them
    enum Kind { Below, Spot, Quad, Sphere, Directional, Disk };
    std::vector<Kind> kinds;
    for (std::size_t i = 0; i < set.size(); ++i) {
        LightSample sample;
        ASSERT_TRUE(set.sample(i, 1, {0.3f, 10, 0.2f}, {0, -1, 0}, {0.3f, 0.6f}, sample)) << "light " << i;
        if (sample.delta) {
            kinds.push_back(std::isinf(sample.distance) ? Directional : 10 + sample.wi.y * sample.distance < 0 ? Below : Spot);
        } else {
            const Instance& instance = world.scene().instances()[std::size_t(sample.instance)];
            kinds.push_back(instance.areaLight < 0 ? Disk : instance.areaLight == 7 ? Quad : Sphere);
        }
    }
    ASSERT_EQ(std::count(kinds.begin(), kinds.end(), Below), 6);
    const glm::vec3 p(0, 0, 0), n(0, 1, 0);
    double total = 0;
    for (std::size_t i = 0; i < set.size(); ++i) {
        const float select = set.selection(p, n, i);
        total += select;
        switch (kinds[i]) {
            case Below:  // below the floor
            case Spot:   // aimed up
            case Quad:   // facing up
                EXPECT_EQ(select, 0.0f) << "light " << i;
                EXPECT_GT(set.selection({0, -1, 0}, {0, -1, 0}, i) + (kinds[i] != Below), 0.0f) << "light " << i;
                break;
            case Sphere:
            case Disk:  // two-sided: it emits down too
                EXPECT_GT(select, 0.0f) << "light " << i;
                EXPECT_EQ(set.selection({0, -1, 0}, {0, -1, 0}, i), 0.0f) << "light " << i;
                break;
            case Directional: EXPECT_FLOAT_EQ(select, 0.5f); break;  // beside the tree
        }
    }
    EXPECT_NEAR(total, 1, 1e-5);
}

TEST(SamplingLights, DeltaLightsGiveTheirExactDirection) {
    const glm::dvec3 spotDirection = glm::normalize(glm::dvec3(0.2, -1, 0.1));
    scene::SceneDesc s = sceneWith({pointLight({1, 3, -2}, 20), spotLight({-1, 4, 0.5}, spotDirection, 40, 0.2, 30),
                                    directionalLight({0.3, -1, 0.2}, 2)});
    const LightWorld world(s);
    const LightSet& lights = world.lights();
    ASSERT_EQ(lights.size(), 3u);
    const glm::vec3 p(0.1f, 0, 0.2f), n(0, 1, 0);
    for (std::size_t index = 0; index < 3; ++index) {
        LightSample sample;
        ASSERT_TRUE(lights.sample(index, 1, p, n, {0.3f, 0.6f}, sample));
        EXPECT_TRUE(sample.delta);
        EXPECT_FLOAT_EQ(sample.pdf, 1);
        EXPECT_EQ(sample.instance, -1);
        if (index == 2) {
            EXPECT_NEAR(glm::distance(glm::dvec3(sample.wi), -glm::normalize(glm::dvec3(0.3, -1, 0.2))), 0, 1e-6);
            EXPECT_TRUE(std::isinf(sample.distance));
            EXPECT_NEAR(sample.radiance.x, 2, 1e-6);
            continue;
        }
        const glm::dvec3 position = index == 0 ? glm::dvec3(1, 3, -2) : glm::dvec3(-1, 4, 0.5);
        const glm::dvec3 d = position - glm::dvec3(p);
        EXPECT_NEAR(glm::distance(glm::dvec3(sample.wi), glm::normalize(d)), 0, 1e-6);
        EXPECT_NEAR(sample.distance, glm::length(d), 1e-5);
        // Inside the spot's full-intensity core: intensity / d^2 for both
        if (index == 1) {
            ASSERT_GT(glm::dot(-glm::normalize(d), spotDirection), std::cos(40 * 0.8 * kPiD / 180));
        }
        EXPECT_NEAR(sample.radiance.x, (index == 0 ? 20 : 30) / glm::dot(d, d), 1e-5);
    }
}

// --- Point and spot lights with a radius ---

/// Irradiance per unit radiance at a point from a sphere of angular radius asin(sqrt(sin2Radius)) whose
/// centre lies at angle acos(cosCentre) from the normal, the part below the horizon cut off: pi sin^2 cos
/// when the sphere is wholly above it, else the closed form of Snyder (1996) as Lagarde and de Rousiers
/// give it ("Moving Frostbite to PBR", 2014, the illuminance of a sphere or disk).
double sphereIrradiancePerRadiance(double cosCentre, double sin2Radius) {
    if (cosCentre * cosCentre > sin2Radius) return cosCentre > 0 ? kPiD * sin2Radius * cosCentre : 0;
    const double sinCentre = std::sqrt(1 - cosCentre * cosCentre), x = std::sqrt(1 / sin2Radius - 1), y = -x * cosCentre / sinCentre;
    const double sinSqrtY = sinCentre * std::sqrt(1 - y * y);
    return std::max(0.0, (cosCentre * std::acos(y) - x * sinSqrtY) * sin2Radius + std::atan(sinSqrtY / x));
}

/// Next-event estimate of the irradiance (red channel) at p, normal n, from light \p index of the set;
/// its standard error in \p error.
double lightSampledIrradiance(const LightSet& lights, std::size_t index, const glm::vec3& p, const glm::vec3& n, int samples,
                              std::uint64_t seed, double* error = nullptr) {
    Rng rng(seed, 0, 0, 0);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < samples; ++i) {
        LightSample s;
        if (!lights.sample(index, 1, p, n, rng.uniform2(), s)) continue;
        const double e = double(s.radiance.x) * std::max(0.0, double(glm::dot(s.wi, n))) / double(s.pdf);
        sum += e;
        sum2 += e * e;
    }
    const double mean = sum / samples;
    if (error) *error = std::sqrt(std::max(0.0, sum2 / samples - mean * mean) / samples);
    return mean;
}

TEST(SamplingLights, SizedPointAndSpotLightFarAwayAsTheirDeltaLights) {
    // A sphere of radiance I / (pi r^2) has radiant intensity I: far away (and wherever it is wholly
    // above the horizon) its irradiance is the point light's, I cos / d^2
    const glm::dvec3 position(3, 20, -4), axis = glm::normalize(-position);
    const glm::vec3 p(0), n = glm::normalize(glm::vec3(0.6f, 0.8f, 0));
    for (const bool spot : {false, true}) {
        SCOPED_TRACE(spot ? "spot" : "point");
        const auto light = [&](double radius) { return spot ? spotLight(position, axis, 30, 0.2, 50, radius) : pointLight(position, 50, radius); };
        const LightWorld delta(sceneWith({light(0)})), sized(sceneWith({light(0.1)}));
        ASSERT_EQ(sized.lights().size(), 1u);
        LightSample s;
        ASSERT_TRUE(delta.lights().sample(0, 1, p, n, {0.5f, 0.5f}, s));
        ASSERT_TRUE(s.delta);
        const double exact = 50 * glm::dot(glm::dvec3(n), glm::normalize(position)) / glm::dot(position, position);
        EXPECT_NEAR(double(s.radiance.x) * glm::dot(s.wi, n) / exact, 1, 1e-5);
        EXPECT_NEAR(lightSampledIrradiance(sized.lights(), 0, p, n, 4000, 5) / exact, 1, 2e-4);
    }
}

TEST(SamplingLights, SizedPointLightNearIsTheSphereAcrossTheHorizon) {
    // Close by, a sphere that reaches below the receiver's horizon gives less than I cos / d^2: the
    // closed form, not the point light
    const double radius = 0.5, intensity = 10;
    const glm::dvec3 centre(1, 0.2, 0);
    const glm::vec3 p(0), n(0, 1, 0);
    const LightWorld world(sceneWith({pointLight(centre, intensity, radius)}));
    const double d2 = glm::dot(centre, centre), cosCentre = centre.y / std::sqrt(d2);
    const double radiance = intensity / (kPiD * radius * radius);
    const double exact = radiance * sphereIrradiancePerRadiance(cosCentre, radius * radius / d2);
    const double pointLike = intensity * cosCentre / d2;
    ASSERT_GT(std::fabs(exact / pointLike - 1), 0.1) << "the case does not tell the sphere from the point";
    double error = 0;
    const double estimate = lightSampledIrradiance(world.lights(), 0, p, n, 200000, 6, &error);
    EXPECT_LT(error, 0.005 * exact);
    EXPECT_NEAR(estimate, exact, 4 * error);
    // The sampled radiance is the sphere's, and the density the cone's
    LightSample s;
    ASSERT_TRUE(world.lights().sample(0, 1, p, n, {0.3f, 0.7f}, s));
    EXPECT_FALSE(s.delta);
    EXPECT_NEAR(s.radiance.x / radiance, 1, 1e-5);
    EXPECT_NEAR(s.pdf * 2 * kPiD * (1 - std::sqrt(1 - radius * radius / d2)), 1, 1e-4);
}

/// Light reflected by a glossy plate (at the origin, facing up, not in the scene) towards wo from light 0
/// of \p lights, estimated by light sampling alone, by BSDF sampling alone, and by the two weighted by
/// the power heuristic as the integrator weights them: the three estimate one integral. \p bsdfRay(wi,
/// bsdfPdf, alone, weighted) gives what a BSDF-sampled ray along wi brings (red channel), alone and
/// weighted against light sampling: a ray must see the radiance and density that light sampling uses, or
/// the three disagree. Expects the three to agree within four standard errors of the differences.
void expectLightAndBsdfSamplingAgreeOnAGlossyPlate(const LightSet& lights, const glm::vec3& wo, std::uint64_t seed,
                                                   const std::function<void(const glm::vec3&, float, double&, double&)>& bsdfRay) {
    const Bsdf plate(material(MaterialType::Metal, glm::dvec3(0.9), 0.3));
    const glm::vec3 p(0), n(0, 1, 0);
    const Frame frame(n);
    const glm::vec3 woLocal = frame.toLocal(wo);
    constexpr int kSamples = 100000;
    Rng rng(seed, 0, 0, 0);
    double lightOnly = 0, bsdfOnly = 0, mis = 0, lightOnly2 = 0, bsdfOnly2 = 0, mis2 = 0;
    for (int i = 0; i < kSamples; ++i) {
        double l = 0, b = 0, m = 0;
        LightSample ls;
        if (lights.sample(0, 1, p, n, rng.uniform2(), ls) && glm::dot(ls.wi, n) > 0) {
            const glm::vec3 wiLocal = frame.toLocal(ls.wi);
            const double f = plate.eval(woLocal, wiLocal).x * ls.radiance.x;
            l = f / ls.pdf;
            m += l * powerHeuristic(ls.pdf, plate.pdf(woLocal, wiLocal));
        }
        BsdfSample bs;
        const glm::vec2 u = rng.uniform2();
        if (plate.sample(woLocal, u, rng.uniform(), bs)) {
            double alone = 0, weighted = 0;
            bsdfRay(frame.toWorld(bs.wi), bs.pdf, alone, weighted);
            b = bs.weight.x * alone;
            m += bs.weight.x * weighted;
        }
        lightOnly += l, bsdfOnly += b, mis += m;
        lightOnly2 += l * l, bsdfOnly2 += b * b, mis2 += m * m;
    }
    const auto mean = [&](double sum) { return sum / kSamples; };
    const auto error = [&](double sum, double sum2) { return std::sqrt((sum2 / kSamples - mean(sum) * mean(sum)) / kSamples); };
    ASSERT_GT(mean(mis), 0.01) << "the plate reflects next to nothing of the light: not a test";
    EXPECT_NEAR(mean(lightOnly), mean(mis), 4 * std::hypot(error(lightOnly, lightOnly2), error(mis, mis2)));
    EXPECT_NEAR(mean(bsdfOnly), mean(mis), 4 * std::hypot(error(bsdfOnly, bsdfOnly2), error(mis, mis2)));
}

TEST(SamplingLights, GlossyPlateUnderSizedLightsLightAndBsdfSamplingAgree) {
    // From a sized point and a sized spot, whose spheres BSDF rays hit
    const glm::vec3 wo = glm::normalize(glm::vec3(-0.5f, 0.7f, -0.1f));
    for (const bool spot : {false, true}) {
        SCOPED_TRACE(spot ? "spot" : "point");
        // Near the mirror direction of wo; the spot points at p, and as seen from p its cone's soft edge
        // (5 to 10 degrees) crosses the sphere (7.9 degrees)
        const glm::dvec3 centre(1.0, 1.5, 0.25);
        const LightWorld world(sceneWith({spot ? spotLight(centre, -centre, 10, 0.5, 20, 0.25) : pointLight(centre, 20, 0.25)}));
        const LightSet& lights = world.lights();
        ASSERT_EQ(lights.size(), 1u);
        expectLightAndBsdfSamplingAgreeOnAGlossyPlate(lights, wo, spot ? 21 : 22, [&](const glm::vec3& wi, float bsdfPdf, double& alone, double& weighted) {
            SurfaceHit hit;
            if (!world.scene().intersect(glm::vec3(0), wi, kFar, hit) || !lights.isEmitter(hit.instance)) return;
            alone = lights.emitted(hit, wi).x;
            weighted = alone * powerHeuristic(bsdfPdf, lights.pdfHit(glm::vec3(0), glm::vec3(0), hit));
        });
    }
}

// --- Directional lights with an angle ---

/// A channel keyed 0 at frame 1 and \p atFrame2 at frame 2 (of the default frame rate).
scene::ScalarChannel keyedFromZero(double atFrame2) {
    const scene::RenderSettings settings;
    std::vector<anim::Key<double>> keys(2);
    keys[0].time = settings.timeOfFrame(1);
    keys[1].time = settings.timeOfFrame(2);
    keys[1].value = atFrame2;
    return scene::ScalarChannel(keys, {});
}

TEST(SamplingLights, GlossyPlateUnderADirectionalDiscLightAndBsdfSamplingAgree) {
    // From a directional light with an angle, whose disc the BSDF rays that leave the scene find: seen
    // through LightSet::environment and weighted by LightSet::environmentWeighted, as the integrator
    // does, beside a constant environment (weighted by its own density)
    const glm::vec3 wo = glm::normalize(glm::vec3(-0.5f, 0.7f, -0.1f)), n(0, 1, 0);
    for (const double angle : {3.0, 12.0}) {
        SCOPED_TRACE("angle " + std::to_string(angle));
        scene::SceneDesc s = sceneWith({directionalLight(-glm::dvec3(0.55, 0.75, 0.15), 2, angle)});
        setConstantEnvironment(s, glm::dvec3(0.05));
        const LightWorld world(s);
        const LightSet& lights = world.lights();
        ASSERT_EQ(lights.size(), 2u);  // the disc, then the environment
        expectLightAndBsdfSamplingAgreeOnAGlossyPlate(lights, wo, 23, [&](const glm::vec3& wi, float bsdfPdf, double& alone, double& weighted) {
            // Light 0 only: what the environment brings is taken off
            float weight = 1;
            const glm::vec3 environment(0.05f);
            alone = double(lights.environment(wi).x - environment.x);
            weighted = double(lights.environmentWeighted(wi, bsdfPdf, n, weight).x * weight) -
                       double(environment.x * powerHeuristic(bsdfPdf, lights.pdfEnvironment(wi, n)));
        });
    }
}

TEST(SamplingLights, DirectionalDiscLightsAFacingSurfaceAsTheDeltaLight) {
    // A disc of angular radius a and radiance E / (pi sin^2 a) gives irradiance E cos(theta) on a
    // surface that sees it whole above its horizon, theta from the normal to its centre: the delta
    // light's. Sampled uniformly in its cone, density 1 / (2 pi (1 - cos a))
    const glm::dvec3 towards = glm::normalize(glm::dvec3(0.4, 1, -0.3));
    const glm::vec3 p(0), n = glm::normalize(glm::vec3(0.2f, 1, 0.1f));
    const double exact = 2 * glm::dot(towards, glm::dvec3(n));
    for (const double angle : {0.526, 5.0, 30.0}) {
        SCOPED_TRACE("angle " + std::to_string(angle));
        const LightWorld world(sceneWith({directionalLight(-towards, 2, angle)}));
        const double a = angle / 2 * kPiD / 180;
        LightSample s;
        ASSERT_TRUE(world.lights().sample(0, 1, p, n, {0.3f, 0.7f}, s));
        EXPECT_FALSE(s.delta);
        EXPECT_NEAR(s.radiance.x * kPiD * std::sin(a) * std::sin(a) / 2, 1, 1e-5);
        EXPECT_NEAR(s.pdf * 2 * kPiD * (1 - std::cos(a)), 1, 1e-4);
        double error = 0;
        const double estimate = lightSampledIrradiance(world.lights(), 0, p, n, 20000, 7, &error);
        EXPECT_NEAR(estimate / exact, 1, std::max(1e-4, 4 * error / exact));
    }
}

TEST(SamplingLights, ADirectionalDiscIsChosenBesideTheTreeAndItsDensityCarriesTheChoice) {
    // With more lights than kSampleAllLimit the disc is an infinite light: chosen beside the tree (or
    // uniformly), and the density that weighs a BSDF ray leaving the scene towards it carries the same
    // selection probability as its light sample
    std::vector<scene::LightDesc> many;
    for (int i = 0; i < 9; ++i) many.push_back(pointLight({i, 5, 0}, 1 + i));
    many.push_back(directionalLight({0.2, -1, 0.3}, 2, 3));
    for (const auto sampler : {scene::LightSamplerKind::Tree, scene::LightSamplerKind::Uniform}) {
        SCOPED_TRACE(sampler == scene::LightSamplerKind::Tree ? "tree" : "uniform");
        const LightWorld world(sceneWith(many), sampler);
        const LightSet& lights = world.lights();
        ASSERT_EQ(lights.size(), 10u);
        ASSERT_FALSE(lights.sampleAll());
        const glm::vec3 p(0.5f, 0, 0.5f), n(0, 1, 0);
        const std::size_t disc = 9;  // delta and directional lights come first, in the scene's order
        const float select = lights.selection(p, n, disc);
        EXPECT_FLOAT_EQ(select, sampler == scene::LightSamplerKind::Tree ? 0.5f : 0.1f);
        LightSample s;
        ASSERT_TRUE(lights.sample(disc, select, p, n, {0.4f, 0.2f}, s));
        EXPECT_FALSE(s.delta);
        EXPECT_FLOAT_EQ(lights.pdfDistant(s.wi), s.pdf);
        EXPECT_NEAR(s.pdf * 2 * kPiD * (1 - std::cos(1.5 * kPiD / 180)), select, 1e-4 * select);
    }
}

TEST(SamplingLights, AngleZeroIsTheDeltaLightAndAnAnimatedAngleSwitches) {
    // Angle 0 (the default), and angles below 0.01 degrees, are the delta light: the same sample to the bit
    const glm::vec3 p(0.1f, 0, 0.2f), n(0, 1, 0);
    const glm::dvec3 direction(0.3, -1, 0.2);
    const LightWorld plain(sceneWith({directionalLight(direction, 2)}));
    for (const double angle : {0.0, 0.009}) {
        const LightWorld zero(sceneWith({directionalLight(direction, 2, angle)}));
        LightSample a, b;
        ASSERT_TRUE(plain.lights().sample(0, 1, p, n, {0.3f, 0.6f}, a));
        ASSERT_TRUE(zero.lights().sample(0, 1, p, n, {0.3f, 0.6f}, b));
        EXPECT_TRUE(b.delta);
        EXPECT_EQ(a.radiance, b.radiance);
        EXPECT_EQ(a.wi, b.wi);
        EXPECT_EQ(a.pdf, b.pdf);
        EXPECT_EQ(zero.lights().environment(-glm::vec3(glm::normalize(direction))), glm::vec3(0)) << "a delta light is never seen";
    }
    // An angle keyed from 0 at frame 1 to 4 degrees at frame 2: the delta light, then a disc that rays
    // leaving the scene towards it see
    lights::Directional keyed;
    keyed.direction = scene::Vec3Channel(direction);
    keyed.intensity = scene::ScalarChannel(2.0);
    keyed.angle = keyedFromZero(4);
    for (const double time : {1.0, 2.0}) {
        SCOPED_TRACE("frame " + std::to_string(time));
        const LightWorld world(sceneWith({{"keyed", keyed}}), scene::LightSamplerKind::Auto, time);
        LightSample s;
        ASSERT_TRUE(world.lights().sample(0, 1, p, n, {0.3f, 0.6f}, s));
        EXPECT_EQ(s.delta, time == 1.0);
        const glm::vec3 seen = world.lights().environment(-glm::vec3(glm::normalize(direction)));
        EXPECT_EQ(seen.x > 0, time == 2.0);
        EXPECT_EQ(world.lights().pdfDistant(-glm::vec3(glm::normalize(direction))) > 0, time == 2.0);
    }
}

TEST(SamplingLights, RadiusZeroIsTheDeltaLightAndAnAnimatedRadiusSwitches) {
    // Radius 0 (the default) is the delta light with no shape: the same sample to the bit
    const glm::vec3 p(0.1f, 0, 0.2f), n(0, 1, 0);
    const LightWorld plain(sceneWith({pointLight({1, 3, -2}, 20), spotLight({-1, 4, 0.5}, {0.2, -1, 0.1}, 40, 0.2, 30)}));
    scene::SceneDesc zero = sceneWith({pointLight({1, 3, -2}, 20, 0), spotLight({-1, 4, 0.5}, {0.2, -1, 0.1}, 40, 0.2, 30, 0)});
    const LightWorld explicitZero(zero);
    EXPECT_EQ(explicitZero.scene().instances().size(), 0u);
    ASSERT_EQ(explicitZero.lights().size(), 2u);
    for (std::size_t index = 0; index < 2; ++index) {
        LightSample a, b;
        ASSERT_TRUE(plain.lights().sample(index, 1, p, n, {0.3f, 0.6f}, a));
        ASSERT_TRUE(explicitZero.lights().sample(index, 1, p, n, {0.3f, 0.6f}, b));
        EXPECT_TRUE(b.delta);
        EXPECT_EQ(a.radiance, b.radiance);
        EXPECT_EQ(a.wi, b.wi);
        EXPECT_EQ(a.pdf, b.pdf);
    }
    // A radius keyed from 0 at frame 1 to 0.3 at frame 2: a shape that is hidden at frame 1, where the
    // light is the delta light, and hit at frame 2
    lights::Point keyed;
    keyed.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
    keyed.intensity = scene::ScalarChannel(20.0);
    keyed.radius = keyedFromZero(0.3);
    for (const double time : {1.0, 2.0}) {
        SCOPED_TRACE("frame " + std::to_string(time));
        const LightWorld world(sceneWith({{"keyed", keyed}}), scene::LightSamplerKind::Auto, time);
        ASSERT_EQ(world.scene().instances().size(), 1u);
        EXPECT_EQ(world.scene().instances()[0].visible, time == 2.0);
        ASSERT_EQ(world.lights().size(), 1u);
        LightSample s;
        ASSERT_TRUE(world.lights().sample(0, 1, p, n, {0.3f, 0.6f}, s));
        EXPECT_EQ(s.delta, time == 1.0);
        SurfaceHit hit;
        EXPECT_EQ(world.scene().intersect(p, glm::vec3(0, 1, 0), kFar, hit), time == 2.0);
    }
}

// --- The statistics and quadrature themselves ---

TEST(SamplingChi2, PValuesMatchTables) {
    // Critical values of the chi-squared distribution (NIST/SEMATECH e-Handbook, table 1.3.6.7.4)
    EXPECT_NEAR(chi2PValue(3.841, 1), 0.05, 1e-4);
    EXPECT_NEAR(chi2PValue(6.635, 1), 0.01, 1e-4);
    EXPECT_NEAR(chi2PValue(18.307, 10), 0.05, 1e-4);
    EXPECT_NEAR(chi2PValue(23.209, 10), 0.01, 1e-4);
    EXPECT_NEAR(chi2PValue(124.342, 100), 0.05, 1e-4);
    EXPECT_NEAR(chi2PValue(135.807, 100), 0.01, 1e-4);
    EXPECT_NEAR(chi2PValue(2.0, 2), std::exp(-1.0), 1e-12);  // dof 2: exp(-x / 2)
    EXPECT_NEAR(sidak(0.01, 1), 0.01, 1e-15);
    EXPECT_NEAR(sidak(0.01, 30), 1 - std::pow(0.99, 1.0 / 30), 1e-15);
}

TEST(SamplingChi2, AcceptsAFairDieAndRejectsALoadedOne) {
    Rng rng(7, 0, 0, 0);
    std::vector<double> fair(6, 0.0), loaded(6, 0.0), expected(6, 1e5 / 6);
    for (int i = 0; i < 100000; ++i) {
        const float u = rng.uniform();
        fair[std::size_t(std::min(5.0f, u * 6))] += 1;
        loaded[std::size_t(std::min(5.0, std::pow(double(u), 1.1) * 6))] += 1;  // loaded towards low faces
    }
    auto name = [](std::size_t i) { return "face " + std::to_string(i + 1); };
    EXPECT_TRUE(chi2Test(fair, expected, 1e5, 0.01, name));
    EXPECT_FALSE(chi2Test(loaded, expected, 1e5, 0.01, name));
    // A cell expected never but hit often fails outright
    std::vector<double> seven = fair, sevenExpected = expected;
    seven.push_back(10);
    sevenExpected.push_back(0);
    EXPECT_FALSE(chi2Test(seven, sevenExpected, 1e5, 0.01, name));
}

TEST(SamplingChi2, QuadratureOfCellsSumsToTheWholeIntegral) {
    // The uniform density on cells about a tilted axis, and a narrow lobe (a normalised Phong lobe of
    // exponent 20000 about a direction 80 degrees from the normal) on cells concentrated about it
    const DirectionHistogram tilted(Basis(glm::dvec3(0.2, 0.3, 1)), concentratedEdges(0, kPiD, 0.3, 0.05, 20),
                                    uniformEdges(0, 2 * kPiD, 40));
    const std::vector<double> uniform = tilted.integrate([](const glm::dvec3&) { return 1 / (4 * kPiD); });
    EXPECT_NEAR(std::accumulate(uniform.begin(), uniform.end(), 0.0), 1, 1e-9);
    const double theta = 80 * kPiD / 180, exponent = 20000;
    const glm::dvec3 peak(std::sin(theta) * std::cos(2.0), std::sin(theta) * std::sin(2.0), std::cos(theta));
    const DirectionHistogram concentrated(Basis(), concentratedEdges(0, kPiD, theta, 0.01, 20),
                                          concentratedEdges(2.0 - kPiD, 2.0 + kPiD, 2.0, 0.01, 40));
    const std::vector<double> lobe = concentrated.integrate(
        [&](const glm::dvec3& w) { return (exponent + 1) / (2 * kPiD) * std::pow(std::max(0.0, glm::dot(w, peak)), exponent); });
    EXPECT_NEAR(std::accumulate(lobe.begin(), lobe.end(), 0.0), 1, 1e-7);
}

}  // namespace
}  // namespace keyray::render
