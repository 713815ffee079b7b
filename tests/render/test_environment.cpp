// The map environment: its lookup convention, its sampling against its density (pdf consistency and a
// chi-squared test, on a small synthetic map and on scenes/hdri/sunset.exr), a furnace (a white diffuse
// sphere inside a constant map renders that constant), the background setting, and texels that are not
// radiance. The sky: Preetham's zenith, the sun's colour and strength, the sampling of its table
// (chi-squared) and of its sun, and a white floor that reflects the sky's irradiance.

#include <keyray/io/image_file.hpp>
#include <keyray/render/lights.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/scene/snapshot.hpp>

#include "../cli/cli_runner.hpp"
#include "../common/chi2.hpp"

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace keyray::render {
namespace {

using testing_support::chi2Test;

constexpr double kPiD = 3.14159265358979323846;
const std::string kSunset = std::string(KEYRAY_SOURCE_DIR) + "/scenes/hdri/sunset.exr";

/// Writes a float RGB EXR of \p width x \p height whose texel (x, y) is texel(x, y).
template <typename F>
std::string writeMap(const cli::testing::TempFolder& folder, const std::string& name, int width, int height, F texel) {
    OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec3 c = texel(x, y);
            const float rgb[3] = {c.x, c.y, c.z};
            image.setpixel(x, y, rgb);
        }
    const std::string path = folder.file(name);
    io::writeImageAtomically(image, path, OIIO::TypeDesc::FLOAT);
    return path;
}

/// A scene whose only light is the map environment \p file.
scene::SceneDesc mapScene(const std::string& file, double rotationDegrees = 0, double intensity = 1) {
    scene::SceneDesc s;
    environments::Map map;
    map.file = file;
    map.rotation = scene::ScalarChannel(rotationDegrees);
    map.intensity = scene::ScalarChannel(intensity);
    s.environment.kind = map;
    return s;
}

/// A scene made ready for light sampling at frame 1, its map read as the renderer reads it.
class MapWorld {
public:
    explicit MapWorld(scene::SceneDesc desc)
        : desc_(std::move(desc)), scene_(desc_, device_), frame_(scene::evaluate(desc_, 1)), map_(loadEnvironmentMap(desc_)) {
        scene_.update(frame_);
        lights_ = std::make_unique<LightSet>(frame_, scene_, map_.get());
    }
    const LightSet& lights() const { return *lights_; }
    const EnvironmentMap& map() const { return *map_; }

private:
    scene::SceneDesc desc_;
    EmbreeDevice device_;
    RenderScene scene_;
    scene::FrameSnapshot frame_;
    std::shared_ptr<const EnvironmentMap> map_;
    std::unique_ptr<LightSet> lights_;
};

/// The unit direction at polar angle theta from +Y and azimuth phi = atan2(z, x).
glm::dvec3 directionAt(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

/// A random map of 16 x 8 texels with a few black ones and one bright one, as HDR images have.
glm::vec3 syntheticTexel(int x, int y) {
    const unsigned h = unsigned(x * 73856093) ^ unsigned(y * 19349663);
    const float v = float(h % 1000) / 1000.0f;
    if (h % 11 == 0) return glm::vec3(0);
    if (x == 5 && y == 2) return {200, 150, 100};
    return {v, 0.5f * v + 0.1f, 1 - v};
}

struct MapCase {
    std::string name;
    int width, height;       // of the map
    int cellsX, cellsY;      // of the histogram: whole texel blocks
    double rotationDegrees;  // a whole number of histogram cells, so that cells stay aligned with texels
    int samples;
};

void PrintTo(const MapCase& c, std::ostream* os) { *os << c.name; }

class EnvironmentMapSampling : public ::testing::TestWithParam<MapCase> {
protected:
    std::string mapFile(const cli::testing::TempFolder& folder) const {
        const MapCase& c = GetParam();
        return c.name == "sunset" ? kSunset : writeMap(folder, "synthetic.exr", c.width, c.height, syntheticTexel);
    }
};

TEST_P(EnvironmentMapSampling, SampledPdfEqualsPdfOfTheDirection) {
    const MapCase& c = GetParam();
    const cli::testing::TempFolder folder("envmap-pdf");
    const MapWorld world(mapScene(mapFile(folder), c.rotationDegrees + 7.3));
    const LightSet& lights = world.lights();
    ASSERT_EQ(lights.size(), 1u);
    const glm::vec3 p(0), n = glm::normalize(glm::vec3(0.2f, 1, -0.3f));
    Rng rng(11, 0, 0, 0);
    int mismatched = 0;
    for (int i = 0; i < 20000; ++i) {
        LightSample s;
        if (!lights.sample(0, 1, p, n, rng.uniform2(), s)) continue;
        ASSERT_TRUE(std::isfinite(s.pdf) && s.pdf > 0);
        ASSERT_NEAR(glm::length(s.wi), 1.0f, 1e-5f);
        const float pdf = lights.pdfEnvironment(s.wi, n);
        // A direction on a texel's edge may fall in its neighbour after the round trip through angles
        if (std::fabs(pdf - s.pdf) > 1e-3f * s.pdf) ++mismatched;
        const glm::vec3 l = lights.environment(s.wi);
        EXPECT_EQ(s.radiance, l);
    }
    EXPECT_LE(mismatched, 10) << "of 20000 samples, pdfEnvironment disagrees with the sample's pdf";
}

TEST_P(EnvironmentMapSampling, PdfIntegratesToOne) {
    const MapCase& c = GetParam();
    const cli::testing::TempFolder folder("envmap-integral");
    const MapWorld world(mapScene(mapFile(folder), c.rotationDegrees));
    // The density is constant over each texel's (theta, phi) rectangle once multiplied by sin(theta):
    // the midpoint rule over the texels is exact
    const int w = world.map().image.width, h = world.map().image.height;
    const double dTheta = kPiD / h, dPhi = 2 * kPiD / w;
    double total = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double theta = (y + 0.5) * dTheta, phi = (x + 0.5) * dPhi - kPiD;
            total += double(world.lights().pdfEnvironment(glm::vec3(directionAt(theta, phi)), {0, 1, 0})) * std::sin(theta) * dTheta * dPhi;
        }
    EXPECT_NEAR(total, 1.0, 1e-4);
}

TEST_P(EnvironmentMapSampling, Chi2SampledDirectionsMatchPdf) {
    const MapCase& c = GetParam();
    const cli::testing::TempFolder folder("envmap-chi2");
    const MapWorld world(mapScene(mapFile(folder), c.rotationDegrees));
    const LightSet& lights = world.lights();
    const int w = world.map().image.width, h = world.map().image.height;
    const int bx = w / c.cellsX, by = h / c.cellsY;
    const std::size_t cells = std::size_t(c.cellsX) * std::size_t(c.cellsY);
    // Expected counts: the density integrated over each cell, texel by texel (exact, as above)
    std::vector<double> expected(cells, 0), observed(cells, 0);
    const double dTheta = kPiD / h, dPhi = 2 * kPiD / w;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double theta = (y + 0.5) * dTheta, phi = (x + 0.5) * dPhi - kPiD;
            const double mass = double(lights.pdfEnvironment(glm::vec3(directionAt(theta, phi)), {0, 1, 0})) * std::sin(theta) * dTheta * dPhi;
            expected[std::size_t(y / by) * std::size_t(c.cellsX) + std::size_t(x / bx)] += mass * c.samples;
        }
    // Observed: sampled directions binned by their own angles
    Rng rng(13, 0, 0, 0);
    for (int i = 0; i < c.samples; ++i) {
        LightSample s;
        if (!lights.sample(0, 1, glm::vec3(0), {0, 1, 0}, rng.uniform2(), s)) continue;
        const double theta = std::acos(std::clamp(double(s.wi.y), -1.0, 1.0));
        const double phi = std::atan2(double(s.wi.z), double(s.wi.x));
        const int cy = std::min(c.cellsY - 1, int(theta / kPiD * c.cellsY));
        const int cx = std::min(c.cellsX - 1, int((phi + kPiD) / (2 * kPiD) * c.cellsX));
        observed[std::size_t(cy) * std::size_t(c.cellsX) + std::size_t(cx)] += 1;
    }
    EXPECT_TRUE(chi2Test(observed, expected, c.samples, 0.01, [&](std::size_t cell) {
        return "cell " + std::to_string(cell % std::size_t(c.cellsX)) + ", " + std::to_string(cell / std::size_t(c.cellsX));
    }));
}

INSTANTIATE_TEST_SUITE_P(Maps, EnvironmentMapSampling,
                         ::testing::Values(MapCase{"synthetic", 16, 8, 16, 8, 90, 200000},
                                           MapCase{"sunset", 1024, 512, 32, 16, 45, 1000000}),
                         [](const auto& param) { return param.param.name; });

/// The direction of map coordinates (u, v) by the documented convention, written out independently:
/// v = theta / pi from +Y, u = 0.5 + phi / (2 pi), phi = atan2(z, x), turned by -rotation.
glm::vec3 conventionDirection(double u, double v, double rotationDegrees) {
    return glm::vec3(directionAt(v * kPiD, (u - 0.5) * 2 * kPiD - rotationDegrees * kPiD / 180));
}

TEST(EnvironmentMap, ConventionCentreColumnAlongPlusXTopUpRotationCounterclockwise) {
    // Four quarters of distinct colours: u in [0, 0.25) red, [0.25, 0.5) green, [0.5, 0.75) blue,
    // [0.75, 1) white; the top half twice as bright as the bottom. Looked up at texel centres, where the
    // bilinear lookup is the texel
    const cli::testing::TempFolder folder("envmap-convention");
    const std::string file = writeMap(folder, "quarters.exr", 8, 4, [](int x, int y) {
        const glm::vec3 colours[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
        return colours[x / 2] * (y < 2 ? 2.0f : 1.0f);
    });
    const glm::vec3 red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1), white(1);
    for (const double rotation : {0.0, 90.0, -30.0}) {
        const MapWorld world(mapScene(file, rotation));
        for (int x = 0; x < 8; ++x)
            for (int y = 0; y < 4; ++y) {
                const glm::vec3 expected = glm::vec3(std::array<glm::vec3, 4>{red, green, blue, white}[std::size_t(x / 2)]) * (y < 2 ? 2.0f : 1.0f);
                const glm::vec3 seen = world.lights().environment(conventionDirection((x + 0.5) / 8, (y + 0.5) / 4, rotation));
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(seen[k], expected[k], 1e-4) << "texel " << x << ", " << y << " rotation " << rotation;
            }
    }
    // The same in words: u = 0.5 + 1/16 (blue, top) lies 22.5 degrees from +X towards +Z; with rotation
    // 90 (counterclockwise seen from above) it lies 22.5 degrees from -Z towards +X
    const glm::vec3 d0 = conventionDirection(0.5625, 0.125, 0), d90 = conventionDirection(0.5625, 0.125, 90);
    EXPECT_GT(d0.x, 0.9f * std::hypot(d0.x, d0.z));
    EXPECT_GT(d0.z, 0.0f);
    EXPECT_GT(d0.y, 0.0f);
    EXPECT_LT(d90.z, -0.9f * std::hypot(d90.x, d90.z));
    EXPECT_GT(d90.x, 0.0f);
}

TEST(EnvironmentMap, LargeMapsGetABlockedDistribution) {
    // 4100 texels across: cells of 3 x 1 texels, at most 2048 wide; sampling and density still agree
    const cli::testing::TempFolder folder("envmap-large");
    const std::string file = writeMap(folder, "wide.exr", 4100, 6, [](int x, int y) { return glm::vec3(float((x * 7 + y) % 13)); });
    const MapWorld world(mapScene(file, 30));
    EXPECT_EQ(world.map().distribution.width(), 1367u);
    EXPECT_EQ(world.map().distribution.height(), 6u);
    EXPECT_LT(world.map().distribution.bytes(), 1367u * 6u * 8u + 4096u);
    Rng rng(3, 0, 0, 0);
    int mismatched = 0;
    for (int i = 0; i < 5000; ++i) {
        LightSample s;
        ASSERT_TRUE(world.lights().sample(0, 1, glm::vec3(0), {0, 1, 0}, rng.uniform2(), s));
        if (std::fabs(world.lights().pdfEnvironment(s.wi, {0, 1, 0}) - s.pdf) > 1e-3f * s.pdf) ++mismatched;
    }
    EXPECT_LE(mismatched, 5);
}

TEST(EnvironmentMap, TexelsThatAreNotRadianceAreReadAsZeroWithAWarning) {
    const cli::testing::TempFolder folder("envmap-bad");
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::string file = writeMap(folder, "bad.exr", 8, 4, [&](int x, int y) {
        if (x == 1 && y == 1) return glm::vec3(nan, 1, 1);
        if (x == 2 && y == 1) return glm::vec3(inf, -inf, 1);
        if (x == 3 && y == 2) return glm::vec3(-2, 1, 1);
        if (x == 4 && y == 2) return glm::vec3(-0.001f, 1, 1);
        return glm::vec3(1);
    });
    const MapWorld world(mapScene(file));
    EXPECT_EQ(world.map().nonFiniteTexels, 3u);
    EXPECT_EQ(world.map().negativeTexels, 2u);
    EXPECT_EQ(world.map().warning("bad.exr"),
              "bad.exr: 3 texel values are NaN or infinite; read as 0; bad.exr: 2 texel values are negative (down to -2); read as 0");
    for (float v : world.map().image.rgb) EXPECT_TRUE(v >= 0 && std::isfinite(v));
    Rng rng(5, 0, 0, 0);
    for (int i = 0; i < 2000; ++i) {
        LightSample s;
        if (!world.lights().sample(0, 1, glm::vec3(0), {0, 1, 0}, rng.uniform2(), s)) continue;
        EXPECT_TRUE(std::isfinite(s.radiance.x + s.radiance.y + s.radiance.z) && std::isfinite(s.pdf));
    }
    // Slight negative ringing, as compressed HDR images have, is cleared silently
    const std::string ringing = writeMap(folder, "ringing.exr", 4, 2, [](int x, int) { return glm::vec3(x == 0 ? -0.003f : 1.0f); });
    EXPECT_EQ(MapWorld(mapScene(ringing)).map().warning("ringing.exr"), "");
}

/// A white diffuse unit sphere seen by a camera at (0, 0, -4) in a small odd-sized image.
scene::SceneDesc furnace(const std::string& mapFile, double intensity) {
    scene::SceneDesc s = mapScene(mapFile, 33, intensity);
    s.render.width = s.render.height = 17;
    s.render.spp = 64;
    s.render.maxBounces = 3;
    s.render.filter = scene::PixelFilter::Box;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 0, -4));
    s.camera.fov = scene::ScalarChannel(30.0);
    scene::ObjectDesc ball;
    shapes::Sphere sphere;
    sphere.radius = 1;
    ball.shape.kind = sphere;
    materials::Diffuse white;
    white.color = scene::ColorChannel(glm::dvec3(1));
    ball.material.kind = white;
    s.objects.push_back(ball);
    return s;
}

TEST(EnvironmentMapFurnace, WhiteDiffuseSphereInAConstantMapRendersTheConstant) {
    // A convex white Lambertian surface reflects exactly the radiance around it; every pixel, on the
    // sphere or not, is the map's value (noise only from the map's sampling against the BSDF's)
    const cli::testing::TempFolder folder("envmap-furnace");
    const std::string file = writeMap(folder, "grey.exr", 32, 16, [](int, int) { return glm::vec3(0.5f, 0.25f, 1.0f); });
    const scene::SceneDesc s = furnace(file, 2);
    Renderer renderer(s, {});
    FrameStats stats;
    const Film film = renderer.render(1, stats);
    EXPECT_EQ(stats.droppedSamples, 0u);
    glm::dvec3 sphereMean(0);
    int onSphere = 0;
    for (int y = 0; y < 17; ++y)
        for (int x = 0; x < 17; ++x) {
            const Pixel& p = film.at(x, y);
            const glm::dvec3 l = glm::dvec3(p.meanRadiance());
            if (p.coverage == p.samples) {
                sphereMean += l;
                ++onSphere;
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(l[k] / (2 * glm::dvec3(0.5, 0.25, 1)[k]), 1.0, 0.2) << x << ", " << y;  // 64 spp: ~5 % noise
            } else if (p.coverage == 0) {
                for (int k = 0; k < 3; ++k) EXPECT_NEAR(l[k], 2 * glm::dvec3(0.5, 0.25, 1)[k], 1e-5);
            }
        }
    ASSERT_GT(onSphere, 40);
    sphereMean /= onSphere;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sphereMean[k] / (2 * glm::dvec3(0.5, 0.25, 1)[k]), 1.0, 0.01);
}

TEST(EnvironmentMapBackground, HiddenFromTheCameraButStillLighting) {
    const cli::testing::TempFolder folder("envmap-background");
    const std::string file = writeMap(folder, "grey.exr", 32, 16, [](int, int) { return glm::vec3(0.5f); });
    scene::SceneDesc s = furnace(file, 1);
    auto& map = std::get<environments::Map>(s.environment.kind);
    map.backgroundIsMap = false;
    map.backgroundColor = scene::ColorChannel(glm::dvec3(0.1, 0.2, 0.3));
    Renderer renderer(s, {});
    FrameStats stats;
    const Film film = renderer.render(1, stats);
    const Pixel& corner = film.at(0, 0);
    EXPECT_EQ(corner.coverage, 0);
    EXPECT_NEAR(corner.radiance.x / float(corner.samples), 0.1f, 1e-5f);
    EXPECT_NEAR(corner.radiance.z / float(corner.samples), 0.3f, 1e-5f);
    const Pixel& centre = film.at(8, 8);
    EXPECT_NEAR(centre.radiance.x / float(centre.samples), 0.5f, 0.05f);  // the sphere is still lit by the map
}

TEST(EnvironmentMapCommand, RenderWarnsOnceAboutTexelsThatAreNotRadiance) {
    const cli::testing::TempFolder folder("envmap-command");
    const std::string file = writeMap(folder, "bad.exr", 8, 4, [](int x, int y) {
        return x == 1 && y == 1 ? glm::vec3(std::numeric_limits<float>::quiet_NaN()) : glm::vec3(0.5f);
    });
    const std::string scene = folder.write("scene.yaml",
                                           "keyray: 1\nrender: {resolution: [8, 8], frames: [1, 2], spp: 2}\n"
                                           "camera: {position: [0, 0, -3], look_at: [0, 0, 0]}\n"
                                           "environment: {type: map, file: bad.exr}\n"
                                           "objects: [{shape: {type: sphere}}]\n");
    const auto r = cli::testing::runCli({"render", scene, "-o", folder.file("f_#.exr")});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("keyray: warning: " + file + ": 3 texel values are NaN or infinite; read as 0\n"), r.err.find("keyray: warning:"));
    EXPECT_NE(r.err.find("keyray: warning:"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("keyray: warning:", r.err.find("keyray: warning:") + 1), std::string::npos) << "warned twice:\n" << r.err;
    const auto frame = io::readFloatRgb(folder.file("f_1.exr"));
    for (float v : frame.rgb) EXPECT_TRUE(std::isfinite(v));
}

// --- The sky ---

scene::SceneDesc skyScene(glm::dvec3 sun, double turbidity = 3, double sunIntensity = 1) {
    scene::SceneDesc s;
    environments::Sky sky;
    sky.sunDirection = scene::Vec3Channel(sun);
    sky.turbidity = scene::ScalarChannel(turbidity);
    sky.sunIntensity = scene::ScalarChannel(sunIntensity);
    s.environment.kind = sky;
    return s;
}

environments::Sky::State skyState(glm::dvec3 sun, double turbidity = 3) {
    return std::get<environments::Sky::State>(scene::evaluate(skyScene(sun, turbidity), 1).environment);
}

double luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

TEST(Sky, ZenithLuminanceIsPreethamsFormula) {
    // Sun at the zenith, turbidity 2: chi = (4/9 - 2/120) pi, Y_z = (4.0453 T - 4.9710) tan chi - 0.2155 T
    // + 2.4192 = 15.5 kcd/m^2 (Preetham et al. 1999, appendix)
    const environments::Sky::State s = skyState({0, 1, 0}, 2);
    const double chi = (4.0 / 9 - 2.0 / 120) * kPiD;
    const double expected = (4.0453 * 2 - 4.9710) * std::tan(chi) - 0.2155 * 2 + 2.4192;
    EXPECT_NEAR(expected, 15.50, 0.01);
    EXPECT_NEAR(luminance(glm::dvec3(s.skyRadiance({0, 1, 0}))) / environments::Sky::kScale, expected, 1e-3 * expected);
}

TEST(Sky, SunsetIsRedderAndDimmerThanNoonAndNightIsDark) {
    const environments::Sky::State noon = skyState({0.2, 1, 0.3}), sunset = skyState({1, 0.02, 0.3}), night = skyState({1, -0.2, 0.3});
    EXPECT_GT(sunset.sunRadiance.x / sunset.sunRadiance.z, 3 * noon.sunRadiance.x / noon.sunRadiance.z);
    EXPECT_LT(luminance(glm::dvec3(sunset.sunRadiance)), 0.2 * luminance(glm::dvec3(noon.sunRadiance)));
    // The noon sun: 1.6e6 kcd/m^2 outside the atmosphere, 70-90 % of it through a clear one
    EXPECT_NEAR(luminance(glm::dvec3(noon.sunRadiance)) / (environments::Sky::kScale * environments::Sky::kSunLuminance), 0.8, 0.1);
    EXPECT_FALSE(night.emits());
    EXPECT_EQ(night.radiance({0, 1, 0}), glm::vec3(0));
    // The ground below the horizon is lit: albedo 0.3 of the sky's and sun's irradiance
    EXPECT_GT(luminance(glm::dvec3(noon.radiance({0.1f, -0.9f, 0.2f}))), 0.05);
}

class SkySampling : public ::testing::TestWithParam<glm::dvec3> {};

TEST_P(SkySampling, Chi2SampledDirectionsMatchPdf) {
    // The sky's table alone (no sun disc: sun_intensity 0), against its density, over the whole sphere
    EmbreeDevice device;
    const scene::SceneDesc desc = skyScene(GetParam(), 4, 0);
    RenderScene scene(desc, device);
    const scene::FrameSnapshot frame = scene::evaluate(desc, 1);
    const LightSet lights(frame, scene);
    ASSERT_EQ(lights.size(), 1u);
    constexpr int kCellsX = 32, kCellsY = 16, kSamples = 400000, kFine = 8;
    std::vector<double> expected(kCellsX * kCellsY, 0), observed(kCellsX * kCellsY, 0);
    // The density is piecewise constant over the table's 256 x 128 cells (times 1 / sin theta): the
    // midpoint rule over them is exact
    const int w = kCellsX * kFine, h = kCellsY * kFine;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double theta = (y + 0.5) / h * kPiD, phi = (x + 0.5) / w * 2 * kPiD - kPiD;
            expected[std::size_t(y / kFine) * kCellsX + std::size_t(x / kFine)] +=
                double(lights.pdfEnvironment(glm::vec3(directionAt(theta, phi)), {0, 1, 0})) * std::sin(theta) * (kPiD / h) * (2 * kPiD / w) * kSamples;
        }
    Rng rng(17, 0, 0, 0);
    int mismatched = 0;
    for (int i = 0; i < kSamples; ++i) {
        LightSample s;
        if (!lights.sample(0, 1, glm::vec3(0), {0, 1, 0}, rng.uniform2(), s)) continue;
        if (std::fabs(lights.pdfEnvironment(s.wi, {0, 1, 0}) - s.pdf) > 1e-3f * s.pdf) ++mismatched;
        const double theta = std::acos(std::clamp(double(s.wi.y), -1.0, 1.0)), phi = std::atan2(double(s.wi.z), double(s.wi.x));
        observed[std::size_t(std::min(kCellsY - 1, int(theta / kPiD * kCellsY))) * kCellsX +
                 std::size_t(std::min(kCellsX - 1, int((phi + kPiD) / (2 * kPiD) * kCellsX)))] += 1;
    }
    EXPECT_LE(mismatched, kSamples / 2000);
    EXPECT_TRUE(chi2Test(observed, expected, kSamples, 0.01, [&](std::size_t cell) {
        return "cell " + std::to_string(cell % kCellsX) + ", " + std::to_string(cell / kCellsX);
    }));
}

INSTANTIATE_TEST_SUITE_P(Suns, SkySampling, ::testing::Values(glm::dvec3(0.2, 1, 0.3), glm::dvec3(1, 0.1, -0.4)));

TEST(SkySampling, TheSunIsALightOfItsOwnSampledInItsCone) {
    EmbreeDevice device;
    const glm::dvec3 sunDirection = glm::normalize(glm::dvec3(0.5, 0.6, -0.4));
    const scene::SceneDesc desc = skyScene(sunDirection);
    RenderScene scene(desc, device);
    const scene::FrameSnapshot frame = scene::evaluate(desc, 1);
    const LightSet lights(frame, scene);
    ASSERT_EQ(lights.size(), 2u);  // the sky, then its sun
    const auto& sky = std::get<environments::Sky::State>(frame.environment);
    const double coneSolidAngle = 2 * kPiD * (1 - std::cos(environments::Sky::kSunRadius));
    Rng rng(19, 0, 0, 0);
    int inside = 0;
    for (int i = 0; i < 2000; ++i) {
        LightSample s;
        if (!lights.sample(1, 1, glm::vec3(0), {0, 1, 0}, rng.uniform2(), s)) continue;
        ++inside;
        EXPECT_GE(glm::dot(glm::dvec3(s.wi), sunDirection), std::cos(environments::Sky::kSunRadius) - 1e-7);
        EXPECT_NEAR(s.pdf * coneSolidAngle, 1.0, 1e-3);
        EXPECT_EQ(s.radiance, sky.sunRadiance);
        // Seen along the sample, the environment is the sky plus the sun
        const glm::vec3 seen = lights.environment(s.wi), skyAlone = sky.skyRadiance(s.wi);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(seen[k], skyAlone[k] + sky.sunRadiance[k], 1e-3f * seen[k]);
    }
    EXPECT_GT(inside, 1990);  // float rounding may put a direction just outside the cone
}

TEST(SkyFurnace, AWhiteFloorUnderTheSkyReflectsItsIrradiance) {
    // A white Lambertian floor seen from above: every pixel is E / pi, the sky's and sun's horizontal
    // irradiance, which the sky also computes (by quadrature) for its ground: ground radiance with
    // albedo 1. Sampling, MIS between sky, sun and BSDF, and the quadrature must agree
    for (const glm::dvec3 sun : {glm::dvec3(0.3, 1, 0.2), glm::dvec3(1, 0.3, 0.4)}) {
        scene::SceneDesc s = skyScene(sun);
        std::get<environments::Sky>(s.environment.kind).ground = scene::ColorChannel(glm::dvec3(1));
        s.render.width = s.render.height = 9;
        s.render.spp = 256;
        s.render.maxBounces = 0;
        s.camera.position = scene::Vec3Channel(glm::dvec3(0, 1, 0));
        s.camera.lookAt = scene::Vec3Channel(glm::dvec3(0, 0, 0));
        s.camera.up = scene::Vec3Channel(glm::dvec3(0, 0, 1));
        s.camera.fov = scene::ScalarChannel(10.0);
        scene::ObjectDesc floor;
        shapes::Plane plane;
        floor.shape.kind = plane;
        materials::Diffuse white;
        white.color = scene::ColorChannel(glm::dvec3(1));
        floor.material.kind = white;
        s.objects.push_back(floor);
        Renderer renderer(s, {});
        FrameStats stats;
        const Film film = renderer.render(1, stats);
        glm::dvec3 mean(0);
        for (int y = 0; y < 9; ++y)
            for (int x = 0; x < 9; ++x) mean += glm::dvec3(film.at(x, y).meanRadiance()) / 81.0;
        const glm::vec3 expected = std::get<environments::Sky::State>(scene::evaluate(s, 1).environment).groundRadiance;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean[k] / double(expected[k]), 1.0, 0.02) << "channel " << k << " sun " << sun.x << ", " << sun.y;
    }
}

}  // namespace
}  // namespace keyray::render
