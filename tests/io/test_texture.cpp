// The TextureSystem wrapper: lookups of small images the tests write, wrap modes, channel expansion,
// the cache's memory limit, images read from memory with no file written, and its errors.

#include "../cli/cli_runner.hpp"

#include <keyray/core/error.hpp>
#include <keyray/io/texture.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <fstream>

namespace keyray::io {
namespace {

using cli::testing::names;
using cli::testing::readBytes;
using cli::testing::TempFolder;
namespace fs = std::filesystem;

/// A W x H image whose pixel (x, y) is (x / W, y / H, 0.25[, 0.5]) in float, written to \p path.
void writeRamp(const std::string& path, int width, int height, int channels, OIIO::TypeDesc format = OIIO::TypeDesc::FLOAT) {
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::FLOAT);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // store the values as given: no division by alpha
    OIIO::ImageBuf image(spec);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float v[4] = {float(x) / float(width), float(y) / float(height), 0.25f, 0.5f};
            image.setpixel(x, y, v, channels);
        }
    ASSERT_TRUE(image.write(path, format)) << image.geterror();
}

/// A lookup at the centre of texel (x, y) of a W x H image, with no filter footprint.
TextureLookup texel(int x, int y, int width, int height) {
    TextureLookup at;
    at.s = (float(x) + 0.5f) / float(width);
    at.t = (float(y) + 0.5f) / float(height);
    return at;
}

TEST(Texture, LookupAtATexelCentreIsThatTexel) {
    TempFolder dir("texture-lookup");
    writeRamp(dir.file("ramp.exr"), 8, 4, 3);
    TextureSystem textures(16);
    const auto handle = textures.file(dir.file("ramp.exr"), "ramp.exr");
    EXPECT_EQ(textures.channels(handle), 3);
    const glm::vec4 v = textures.lookup(handle, textures.thread(), texel(5, 2, 8, 4));
    EXPECT_NEAR(v.r, 5.0f / 8, 1e-5f);
    EXPECT_NEAR(v.g, 2.0f / 4, 1e-5f);
    EXPECT_NEAR(v.b, 0.25f, 1e-5f);
    EXPECT_EQ(v.a, 1.0f);  // RGB: opaque
    // t goes down the image: (0, 0) is the top-left texel
    EXPECT_NEAR(textures.lookup(handle, textures.thread(), texel(0, 0, 8, 4)).g, 0.0f, 1e-5f);
}

TEST(Texture, AWideFootprintAveragesTheImage) {
    TempFolder dir("texture-footprint");
    writeRamp(dir.file("ramp.exr"), 64, 64, 3);
    TextureSystem textures(16);
    const auto handle = textures.file(dir.file("ramp.exr"), "ramp.exr");
    TextureLookup at = texel(8, 8, 64, 64);
    const float sharp = textures.lookup(handle, textures.thread(), at).r;
    // A footprint as wide as the image reads the coarsest MIP levels: near the mean, 0.5 - 1/128
    at.s = at.t = 0.5f;
    at.dsdx = at.dtdy = 1;
    const float blurred = textures.lookup(handle, textures.thread(), at).r;
    EXPECT_NEAR(sharp, 8.5f / 64 - 0.5f / 64, 1e-4f);
    EXPECT_NEAR(blurred, 0.5f - 0.5f / 64, 0.02f);
}

TEST(Texture, WrapModes) {
    TempFolder dir("texture-wrap");
    writeRamp(dir.file("ramp.exr"), 8, 8, 3);
    TextureSystem textures(16);
    const auto handle = textures.file(dir.file("ramp.exr"), "ramp.exr");
    auto at = [&](float s, TextureWrap wrap) {
        TextureLookup l = texel(0, 4, 8, 8);
        l.s = s;
        l.wrapS = l.wrapT = wrap;
        return textures.lookup(handle, textures.thread(), l).r;
    };
    const float s = 2.5f / 8;  // texel 2's centre
    EXPECT_NEAR(at(s + 1, TextureWrap::Repeat), 2.0f / 8, 1e-5f);
    EXPECT_NEAR(at(s - 2, TextureWrap::Repeat), 2.0f / 8, 1e-5f);
    EXPECT_NEAR(at(1 + s, TextureWrap::Clamp), 7.0f / 8, 1e-5f);
    EXPECT_NEAR(at(-s, TextureWrap::Clamp), 0.0f, 1e-5f);
    EXPECT_NEAR(at(1 + s, TextureWrap::Mirror), 5.0f / 8, 1e-5f);  // 1 + s mirrors to 1 - s: texel 5
    EXPECT_NEAR(at(1 + s, TextureWrap::Black), 0.0f, 1e-6f);
    EXPECT_NEAR(at(s, TextureWrap::Black), 2.0f / 8, 1e-5f);
}

TEST(Texture, GreyAndGreyAlphaAreExpandedToRgba) {
    TempFolder dir("texture-channels");
    writeRamp(dir.file("g.exr"), 4, 4, 1);
    writeRamp(dir.file("ga.exr"), 4, 4, 2);
    writeRamp(dir.file("rgba.exr"), 4, 4, 4);
    TextureSystem textures(16);
    const glm::vec4 g = textures.lookup(textures.file(dir.file("g.exr"), "g"), textures.thread(), texel(3, 0, 4, 4));
    EXPECT_EQ(g, glm::vec4(0.75f, 0.75f, 0.75f, 1));
    const glm::vec4 ga = textures.lookup(textures.file(dir.file("ga.exr"), "ga"), textures.thread(), texel(3, 1, 4, 4));
    EXPECT_EQ(ga, glm::vec4(0.75f, 0.75f, 0.75f, 0.25f));
    const glm::vec4 rgba = textures.lookup(textures.file(dir.file("rgba.exr"), "rgba"), textures.thread(), texel(1, 2, 4, 4));
    EXPECT_EQ(rgba, glm::vec4(0.25f, 0.5f, 0.25f, 0.5f));
}

TEST(Texture, EightBitPngValuesAreReadAsStored) {
    TempFolder dir("texture-png");
    writeRamp(dir.file("ramp.png"), 4, 4, 3, OIIO::TypeDesc::UINT8);
    TextureSystem textures(16);
    const glm::vec4 v = textures.lookup(textures.file(dir.file("ramp.png"), "ramp.png"), textures.thread(), texel(2, 1, 4, 4));
    EXPECT_NEAR(v.r, 0.5f, 1.0f / 255);   // no sRGB decoding here: the render layer decides
    EXPECT_NEAR(v.g, 0.25f, 1.0f / 255);
}

TEST(Texture, TheCacheStaysWithinItsLimit) {
    TempFolder dir("texture-cache");
    // 1024 x 1024 RGBA float: 16 MiB of pixels (21 with its MIP levels), read through a 2 MiB cache
    writeRamp(dir.file("big.exr"), 1024, 1024, 4, OIIO::TypeDesc::HALF);
    TextureSystem textures(2);
    const auto handle = textures.file(dir.file("big.exr"), "big.exr");
    double sum = 0;
    for (int y = 0; y < 1024; y += 16)
        for (int x = 0; x < 1024; x += 16) sum += textures.lookup(handle, textures.thread(), texel(x, y, 1024, 1024)).r;
    EXPECT_NEAR(sum / (64 * 64), 504.0 / 1024, 1e-3);  // the mean of x / 1024 over x = 0, 16, ..., 1008
    const TextureCacheStats stats = textures.stats();
    EXPECT_GT(stats.bytesRead, std::int64_t(4) << 20);   // every tile of the top level was read ...
    EXPECT_LE(stats.memoryUsed, std::int64_t(2) << 20);  // ... but never more than 2 MiB held
    EXPECT_GT(stats.memoryUsed, 0);
}

TEST(Texture, AnImageInMemoryIsReadWithNoFileWritten) {
    TempFolder dir("texture-memory");
    writeRamp(dir.file("ramp.png"), 8, 4, 4, OIIO::TypeDesc::UINT8);
    const std::string encoded = readBytes(dir.file("ramp.png"));
    fs::remove(dir.file("ramp.png"));
    auto bytes = std::make_shared<std::vector<unsigned char>>(encoded.begin(), encoded.end());
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path());
    const std::vector<std::string> tempBefore = names(fs::temp_directory_path().string());
    {
        TextureSystem textures(16);
        const auto handle = textures.memory("model.glb#image0.png", bytes, "model.glb: image 0");
        EXPECT_EQ(textures.channels(handle), 4);
        const glm::vec4 v = textures.lookup(handle, textures.thread(), texel(6, 3, 8, 4));
        EXPECT_NEAR(v.r, 6.0f / 8, 1.0f / 255);
        EXPECT_NEAR(v.g, 3.0f / 4, 1.0f / 255);
        EXPECT_NEAR(v.a, 0.5f, 1.0f / 255);
    }
    EXPECT_EQ(names(dir.path().string()), std::vector<std::string>{});  // nothing in the working folder
    EXPECT_EQ(names(fs::temp_directory_path().string()), tempBefore);   // nor in the temporary folder
    fs::current_path(cwd);
}

TEST(Texture, AMissingFileAndAFileThatIsNoImageAreErrors) {
    TempFolder dir("texture-errors");
    TextureSystem textures(16);
    try {
        textures.file(dir.file("none.png"), "scene.yaml:4:12: materials.m.color.texture: none.png");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
        EXPECT_STREQ(e.what(), "scene.yaml:4:12: materials.m.color.texture: none.png: no such file");
    }
    const std::string text = dir.write("text.png", "not an image");
    try {
        textures.file(text, "text.png");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Data);
        EXPECT_EQ(std::string(e.what()).rfind("text.png: cannot be read as an image", 0), 0u) << e.what();
    }
    auto junk = std::make_shared<std::vector<unsigned char>>(10, 7);
    EXPECT_THROW(textures.memory("m.glb#image1.png", junk, "m.glb: image 1"), Error);
}

}  // namespace
}  // namespace keyray::io
