// Scenes with a known answer: the renderer's mean radiance against closed forms.

#include <keyray/render/renderer.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace keyray::render {
namespace {

environments::Constant constantEnvironment(const glm::dvec3& color) {
    environments::Constant c;
    c.color = scene::ColorChannel(color);
    return c;
}

shapes::Sphere unitSphere() {
    shapes::Sphere sphere;
    sphere.radius = 1;
    return sphere;
}

materials::Emissive emissive(const glm::dvec3& color, double intensity) {
    materials::Emissive e;
    e.color = scene::ColorChannel(color);
    e.intensity = scene::ScalarChannel(intensity);
    return e;
}

using scene::SceneDesc;

/// A camera at (0, 0, -4) looking at the origin, small odd-sized image so that the centre pixel is on axis.
SceneDesc baseScene(int size = 33) {
    SceneDesc s;
    s.render.width = s.render.height = size;
    s.render.spp = 64;
    s.render.filter = scene::PixelFilter::Box;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 0, -4));
    s.camera.fov = scene::ScalarChannel(30.0);
    return s;
}

glm::dvec3 meanOver(const Film& film, int x0, int y0, int x1, int y1) {
    glm::dvec3 sum(0);
    int n = 0;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x, ++n) sum += glm::dvec3(film.at(x, y).meanRadiance());
    return sum / double(n);
}

Film renderOnce(const SceneDesc& s, FrameStats* statsOut = nullptr) {
    Renderer renderer(s, {});
    FrameStats stats;
    Film film = renderer.render(1, stats);
    if (statsOut) *statsOut = stats;
    return film;
}

TEST(Furnace, DiffuseSphereInUniformEnvironmentReflectsAlbedoTimesEnvironment) {
    // A convex diffuse surface sees only the environment: L = albedo * L_env, at every bounce depth
    SceneDesc s = baseScene();
    s.render.maxBounces = 8;
    s.environment.kind = constantEnvironment(glm::dvec3(1.0, 0.5, 0.25));
    scene::ObjectDesc ball;
    ball.shape.kind = unitSphere();
    *ball.material.color() = scene::ColorChannel(glm::dvec3(0.8, 0.6, 0.4));
    s.objects.push_back(ball);
    const Film film = renderOnce(s);
    const glm::dvec3 centre = meanOver(film, 12, 12, 20, 20);
    EXPECT_NEAR(centre.r, 0.8, 1e-4);
    EXPECT_NEAR(centre.g, 0.3, 1e-4);
    EXPECT_NEAR(centre.b, 0.1, 1e-4);
    const glm::dvec3 corner = meanOver(film, 0, 0, 2, 2);  // the environment itself
    EXPECT_NEAR(corner.r, 1.0, 1e-6);
}

TEST(Furnace, DiffusePlaneInUniformEnvironment) {
    // A large diffuse plane filling the view: its front sees the environment over its whole hemisphere
    // and reflects albedo * L_env (two-sided shading: the side facing the camera is the lit one)
    SceneDesc s = baseScene();
    s.render.maxBounces = 4;
    s.environment.kind = constantEnvironment(glm::dvec3(2.0));
    scene::ObjectDesc plane;
    plane.shape.kind = shapes::Plane{};
    plane.rotation = scene::Vec3Channel(glm::dvec3(-90, 0, 0));  // facing the camera
    *plane.material.color() = scene::ColorChannel(glm::dvec3(0.5));
    s.objects.push_back(plane);
    const glm::dvec3 mean = meanOver(renderOnce(s), 0, 0, 32, 32);
    EXPECT_NEAR(mean.r, 1.0, 1e-4);
}

TEST(Furnace, DiffusePlaneUnderAPointLight) {
    // Radiance = albedo / pi * I / h^2 straight below a point light of intensity I at height h
    SceneDesc s = baseScene();
    s.render.maxBounces = 0;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 3, -4));
    scene::ObjectDesc plane;
    plane.shape.kind = shapes::Plane{};
    *plane.material.color() = scene::ColorChannel(glm::dvec3(0.5));
    s.objects.push_back(plane);
    lights::Point point;
    point.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
    point.intensity = scene::ScalarChannel(40.0);
    s.lights.push_back(scene::LightDesc{"point", point});
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / (0.5 / M_PI * 40 / 4), 1.0, 2e-3);
}

/// Radiance of a diffuse plane point below a sphere emitter of radiance L, radius R, centre at height
/// d on the normal: E = pi L (R/d)^2, so L_out = albedo L (R/d)^2. Used for area lights and for
/// emissive objects, which are sampled by different strategies.
double sphereEmitterAnswer(double albedo, double radiance, double radius, double height) {
    return albedo * radiance * (radius / height) * (radius / height);
}

/// Irradiance below the centre of a square emitter of side a and radiance L at height h, parallel to
/// the receiver: four quarter rectangles x by x (x = a / 2h), each with the form factor
/// F = 1/(2 pi) * 2 x/sqrt(1+x^2) atan(x/sqrt(1+x^2)); E = pi L sum F.
double quadIrradiance(double a, double h, double radiance) {
    const double x = a / (2 * h), s = x / std::sqrt(1 + x * x);
    const double quarter = (1 / (2 * M_PI)) * 2 * s * std::atan(s);
    return M_PI * radiance * 4 * quarter;
}

SceneDesc planeUnder(double albedo) {
    SceneDesc s = baseScene();
    s.render.maxBounces = 0;
    s.render.spp = 256;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 1, -4));
    scene::ObjectDesc plane;
    plane.shape.kind = shapes::Plane{};
    *plane.material.color() = scene::ColorChannel(glm::dvec3(albedo));
    s.objects.push_back(plane);
    return s;
}

TEST(Furnace, DiffusePlaneUnderSizedPointAndSpotLightsWithMis) {
    // With a radius the point and the spot are spheres of radiance I / (pi r^2), light-sampled and hit
    // by BSDF rays with MIS; wholly above the plane, they light it as the delta light does: the same
    // albedo / pi * I / h^2 straight below
    for (const bool spot : {false, true}) {
        SCOPED_TRACE(spot ? "spot" : "point");
        SceneDesc s = planeUnder(0.5);
        s.render.spp = 64;
        s.camera.position = scene::Vec3Channel(glm::dvec3(0, 3, -4));
        const auto placed = [](auto light) {
            light.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
            light.intensity = scene::ScalarChannel(40.0);
            light.radius = scene::ScalarChannel(0.3);
            return light;
        };
        if (spot) {
            lights::Spot light = placed(lights::Spot{});
            light.angle = scene::ScalarChannel(40.0);
            s.lights.push_back(scene::LightDesc{"spot", light});
        } else {
            s.lights.push_back(scene::LightDesc{"point", placed(lights::Point{})});
        }
        const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
        EXPECT_NEAR(centre.r / (0.5 / M_PI * 40 / 4), 1.0, 3e-3);
    }
}

TEST(Furnace, DiffusePlaneUnderADirectionalDiscWithMisAsUnderTheDeltaLight) {
    // A sun with an angle is a disc of radiance E / (pi sin^2 a), light-sampled and found by the BSDF
    // rays that leave the scene, weighted by MIS; wholly above the plane it lights it as the delta sun
    // of the same E does: albedo / pi * E cos(theta)
    const glm::dvec3 travel = glm::normalize(glm::dvec3(0.4, -1, 0.3));
    const double exact = 0.5 / M_PI * 3 * -travel.y;
    for (const double angle : {0.0, 5.0, 40.0}) {
        SCOPED_TRACE("angle " + std::to_string(angle));
        SceneDesc s = planeUnder(0.5);
        s.render.spp = 64;
        lights::Directional sun;
        sun.direction = scene::Vec3Channel(travel);
        sun.intensity = scene::ScalarChannel(3.0);
        sun.angle = scene::ScalarChannel(angle);
        s.lights.push_back(scene::LightDesc{"sun", sun});
        const glm::dvec3 mean = meanOver(renderOnce(s), 8, 8, 24, 24);
        EXPECT_NEAR(mean.r / exact, 1.0, angle == 0 ? 1e-5 : 2e-3);
    }
}

TEST(Furnace, DirectionalDiscIsHiddenFromTheCameraAndSeenInAMirror) {
    // As Cycles' sun (lights are hidden from camera rays by default): looking straight at the disc the
    // camera sees the environment; a mirror facing the camera, the sun behind it, shows the disc's
    // radiance E / (pi sin^2 a) over the environment (Schlick with F0 = 1 reflects all of both)
    const double a = 5 * M_PI / 180, radiance = 2 / (M_PI * std::sin(a) * std::sin(a));
    for (const bool mirror : {false, true}) {
        SCOPED_TRACE(mirror ? "mirror" : "direct");
        SceneDesc s = baseScene();
        s.render.spp = 4;
        s.environment.kind = constantEnvironment(glm::dvec3(0.25));
        lights::Directional sun;
        sun.direction = scene::Vec3Channel(glm::dvec3(0, 0, mirror ? 1 : -1));  // from behind the camera, or towards it
        sun.intensity = scene::ScalarChannel(2.0);
        sun.angle = scene::ScalarChannel(10.0);
        s.lights.push_back(scene::LightDesc{"sun", sun});
        if (mirror) {
            scene::ObjectDesc plane;
            plane.shape.kind = shapes::Plane{};
            plane.rotation = scene::Vec3Channel(glm::dvec3(-90, 0, 0));  // facing the camera
            materials::Metal chrome;
            chrome.color = scene::ColorChannel(glm::dvec3(1));
            chrome.roughness = scene::ScalarChannel(0.0);
            plane.material.kind = chrome;
            s.objects.push_back(plane);
        }
        // The disc is 10 degrees across, the view 30: the centre 5 x 5 pixels lie inside it
        const glm::dvec3 centre = meanOver(renderOnce(s), 14, 14, 18, 18);
        EXPECT_NEAR(centre.r, mirror ? radiance + 0.25 : 0.25, mirror ? 1e-5 * radiance : 1e-6);
    }
}

TEST(Furnace, SphereAreaLightWithMis) {
    SceneDesc s = planeUnder(0.5);
    lights::Sphere sphere;
    sphere.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
    sphere.radius = scene::ScalarChannel(0.5);
    sphere.intensity = scene::ScalarChannel(10.0);
    s.lights.push_back(scene::LightDesc{"sphere", sphere});
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / sphereEmitterAnswer(0.5, 10, 0.5, 2), 1.0, 0.01);
}

TEST(Furnace, EmissiveScaledSphere) {
    // An emissive unit sphere scaled by 0.5 is still a sphere: sampled by the cone it subtends
    SceneDesc s = planeUnder(0.5);
    scene::ObjectDesc bulb;
    bulb.shape.kind = unitSphere();
    bulb.scale = scene::Vec3Channel(glm::dvec3(0.5));
    bulb.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
    bulb.material.kind = emissive(glm::dvec3(1), 10.0);
    s.objects.push_back(bulb);
    s.render.spp = 1024;
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / sphereEmitterAnswer(0.5, 10, 0.5, 2), 1.0, 0.02);
}

TEST(Furnace, QuadAreaLightWithMis) {
    // A square quad light of side a at height h, facing down, above the plane point (quadIrradiance)
    const double a = 1, h = 2, radiance = 10, albedo = 0.5;
    SceneDesc s = planeUnder(albedo);
    lights::Quad quad;
    quad.position = scene::Vec3Channel(glm::dvec3(0, h, 0));
    quad.direction = scene::Vec3Channel(glm::dvec3(0, -1, 0));
    quad.size = scene::Vec2Channel(glm::dvec2(a, a));
    quad.intensity = scene::ScalarChannel(radiance);
    s.lights.push_back(scene::LightDesc{"quad", quad});
    const double expected = albedo / M_PI * quadIrradiance(a, h, radiance);
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / expected, 1.0, 0.01);
}

TEST(Furnace, EmissiveQuadUnderNonUniformScaleIsSampledWithItsAreaJacobian) {
    // A quad object of size 2 x 0.5 scaled by (0.5, 3, 2) is a 1 x 1 emitter: light sampling picks
    // points in object space and must carry the transform's area scale (det M |M^-T n| = 3 * 1/3 = 1
    // here, though the determinant alone is 3) into its density to match the closed form
    const double h = 2, radiance = 10, albedo = 0.5;
    SceneDesc s = planeUnder(albedo);
    scene::ObjectDesc panel;
    shapes::Quad quad;
    quad.size = glm::dvec3(2, 1, 0.5);
    panel.shape.kind = quad;
    panel.scale = scene::Vec3Channel(glm::dvec3(0.5, 3, 2));
    panel.position = scene::Vec3Channel(glm::dvec3(0, h, 0));
    panel.material.kind = emissive(glm::dvec3(1), radiance);
    s.objects.push_back(panel);
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / (albedo / M_PI * quadIrradiance(1, h, radiance)), 1.0, 0.01);
}

materials::Pbr pbrEmitter(const glm::dvec3& base, double metallic, double roughness, const glm::dvec3& emission) {
    materials::Pbr m;
    m.baseColor = scene::ColorChannel(base);
    m.metallic = scene::ScalarChannel(metallic);
    m.roughness = scene::ScalarChannel(roughness);
    m.emission = scene::ColorChannel(emission);
    return m;
}

TEST(Furnace, PbrQuadEmitterLightsAPlaneWithMisAndAlsoScatters) {
    // The square of QuadAreaLightWithMis as a rough white pbr object that emits: light sampling and
    // BSDF rays that hit it (weighted by MIS) give the closed form, as for an emissive quad (from both
    // sides, double_sided being the default); with max_bounces 0 its own reflection of the plane is not
    // counted
    const double a = 1, h = 2, radiance = 10, albedo = 0.5;
    SceneDesc s = planeUnder(albedo);
    scene::ObjectDesc panel;
    shapes::Quad quad;
    quad.size = glm::dvec3(a, 1, a);
    panel.shape.kind = quad;
    panel.position = scene::Vec3Channel(glm::dvec3(0, h, 0));
    panel.material.kind = pbrEmitter(glm::dvec3(1), 0, 1, glm::dvec3(radiance));
    s.objects.push_back(panel);
    const glm::dvec3 centre = meanOver(renderOnce(s), 16, 16, 16, 16);
    EXPECT_NEAR(centre.r / (albedo / M_PI * quadIrradiance(a, h, radiance)), 1.0, 0.01);
    // One-sided (glTF doubleSided false): a quad emits along its normal (+y) only, away from the plane,
    // until it is turned over
    std::get<materials::Pbr>(s.objects.back().material.kind).doubleSided = scene::ScalarChannel(0.0);
    EXPECT_EQ(meanOver(renderOnce(s), 16, 16, 16, 16).r, 0.0);
    s.objects.back().rotation = scene::Vec3Channel(glm::dvec3(180, 0, 0));
    EXPECT_NEAR(meanOver(renderOnce(s), 16, 16, 16, 16).r / (albedo / M_PI * quadIrradiance(a, h, radiance)), 1.0, 0.01);
}

TEST(Furnace, ThinWallIsLitTheSameFromEitherSide) {
    // A rough thin-walled pbr plane under the quad light: the wall is the same from both sides, so
    // turning it over (its normal away from the light and the camera) must not change what the
    // camera sees. Light sampling must take lights on the far side of a transmissive surface's normal,
    // or the turned-over plane loses the light-sampled share of the MIS estimate
    SceneDesc s = planeUnder(1);
    materials::Pbr wall = pbrEmitter(glm::dvec3(0.8), 0, 0.6, glm::dvec3(0));
    wall.transmission = scene::ScalarChannel(0.5);
    s.objects.back().material.kind = wall;
    lights::Quad quad;
    quad.position = scene::Vec3Channel(glm::dvec3(0, 2, 0));
    quad.direction = scene::Vec3Channel(glm::dvec3(0, -1, 0));
    quad.size = scene::Vec2Channel(glm::dvec2(1, 1));
    quad.intensity = scene::ScalarChannel(10.0);
    s.lights.push_back(scene::LightDesc{"quad", quad});
    const glm::dvec3 front = meanOver(renderOnce(s), 14, 14, 18, 18);
    s.objects.back().rotation = scene::Vec3Channel(glm::dvec3(180, 0, 0));
    const glm::dvec3 back = meanOver(renderOnce(s), 14, 14, 18, 18);
    ASSERT_GT(front.r, 0.01);
    EXPECT_NEAR(back.r / front.r, 1.0, 0.02);
}

TEST(Furnace, EmittingPbrMirrorShowsItsEmissionPlusItsReflection) {
    // A white smooth metal (F = 1) sphere that emits, in a uniform environment: every camera ray that
    // hits it returns the emission plus the environment it reflects; an emissive sphere would stop at
    // the emission
    SceneDesc s = baseScene();
    s.render.maxBounces = 4;
    s.environment.kind = constantEnvironment(glm::dvec3(0.3));
    scene::ObjectDesc ball;
    ball.shape.kind = unitSphere();
    ball.material.kind = pbrEmitter(glm::dvec3(1), 1, 0, glm::dvec3(1, 0.5, 0.25));
    s.objects.push_back(ball);
    const glm::dvec3 centre = meanOver(renderOnce(s), 12, 12, 20, 20);
    EXPECT_NEAR(centre.r, 1.3, 1e-4);
    EXPECT_NEAR(centre.g, 0.8, 1e-4);
    EXPECT_NEAR(centre.b, 0.55, 1e-4);
}

TEST(PathTracer, NonFiniteRaysNeverReachEmbree) {
    // Debian's Embree aborts on a NaN ray: the tracer returns NaN (for the film to drop and count)
    // without tracing anything
    SceneDesc s = baseScene(8);
    s.objects.push_back(scene::ObjectDesc{});
    EmbreeDevice device;
    RenderScene renderScene(s, device);
    const scene::FrameSnapshot frame = scene::evaluate(s, 1);
    renderScene.update(frame);
    const LightSet lights(frame, renderScene);
    const PathTracer tracer(renderScene, lights, frame, 4);
    Sampler rng(scene::SamplerKind::ZSobol, 4, 8, 8, 0, 0);
    rng.startPixelSample(0, 0, 0);
    RayCounts counts;
    const float nan = std::nanf("");
    EXPECT_TRUE(std::isnan(tracer.radiance({nan, 0, 0}, {0, 0, 1}, rng, counts, nullptr).x));
    EXPECT_TRUE(std::isnan(tracer.radiance({0, 0, -4}, {0, nan, 1}, rng, counts, nullptr).x));
    EXPECT_TRUE(std::isnan(tracer.radiance({0, 0, -4}, {0, 0, INFINITY}, rng, counts, nullptr).x));
    EXPECT_EQ(counts.total(), 0u);
    // and a finite ray is traced
    EXPECT_FALSE(std::isnan(tracer.radiance({0, 0, -4}, {0, 0, 1}, rng, counts, nullptr).x));
    EXPECT_EQ(counts.camera, 1u);
}

}  // namespace
}  // namespace keyray::render
