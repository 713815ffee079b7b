// The comparison verdicts on crafted image pairs, checked against idiff's own verdicts where idiff is
// right, and the traps where it is not.

#include "../cli/cli_runner.hpp"

#include <keyray/core/color.hpp>
#include <keyray/io/compare.hpp>
#include <keyray/io/flip.hpp>
#include <keyray/io/image_file.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sys/wait.h>

namespace keyray::io {
namespace {

using cli::testing::runCli;
using cli::testing::TempFolder;

OIIO::ImageBuf gradient(int w = 64, int h = 32) {
    OIIO::ImageBuf image(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v[3] = {float(x) / float(w), float(y) / float(h), 0.5f};
            image.setpixel(x, y, v);
        }
    return image;
}

OIIO::ImageBuf withPixel(OIIO::ImageBuf image, int x, int y, float delta) {
    float v[3];
    image.getpixel(x, y, v);
    v[0] += delta;
    image.setpixel(x, y, v);
    return image;
}

/// idiff's exit code on two images written as float EXR (so no quantisation), or -1 without idiff
int idiff(const TempFolder& dir, const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const std::string& args) {
    if (std::system("command -v idiff > /dev/null 2>&1") != 0) return -1;
    writeImageAtomically(a, dir.file("a.exr"), OIIO::TypeDesc::FLOAT);
    writeImageAtomically(b, dir.file("b.exr"), OIIO::TypeDesc::FLOAT);
    const int status = std::system(("idiff -q " + args + " " + dir.file("a.exr") + " " + dir.file("b.exr") + " > /dev/null 2>&1").c_str());
    return WEXITSTATUS(status);
}

constexpr int kIdiffPass = 0, kIdiffWarn = 1, kIdiffFail = 2;

TEST(Compare, IdenticalImagesPass) {
    const ComparisonResult r = compareImages(gradient(), gradient(), {});
    EXPECT_EQ(r.verdict, Verdict::Pass);
    EXPECT_EQ(r.maxError, 0);
    EXPECT_TRUE(std::isinf(r.psnr));
    TempFolder dir("cmp-identical");
    const int code = idiff(dir, gradient(), gradient(), "-fail 0.004 -failpercent 0.02 -warn 0.004");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffPass);
    }
}

TEST(Compare, OffByOneEightBitStepPassesTheDefaultThresholds) {
    // 1/255 = 0.0039 is under fail 0.004: every pixel may be one step off
    OIIO::ImageBuf shifted = gradient();
    OIIO::ImageBufAlgo::add(shifted, shifted, 1.0f / 255);
    const ComparisonResult r = compareImages(shifted, gradient(), {});
    EXPECT_EQ(r.verdict, Verdict::Pass);
    EXPECT_NEAR(r.maxError, 1.0 / 255, 1e-6);
    TempFolder dir("cmp-step");
    const int code = idiff(dir, shifted, gradient(), "-fail 0.004 -failpercent 0.02 -warn 0.004");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffPass);
    }
}

TEST(Compare, OneBadPixelAboveHardfailFails) {
    const OIIO::ImageBuf bad = withPixel(gradient(), 10, 5, 0.5f);
    Thresholds t;
    t.failPercent = 1;  // one pixel of 2048 is within 1 %...
    t.hardFail = std::numeric_limits<double>::infinity();
    EXPECT_EQ(compareImages(bad, gradient(), t).verdict, Verdict::Pass);
    t.hardFail = 0.012;  // ...but not over the hard limit
    const ComparisonResult r = compareImages(bad, gradient(), t);
    EXPECT_EQ(r.verdict, Verdict::Fail);
    EXPECT_EQ(r.maxX, 10);
    EXPECT_EQ(r.maxY, 5);
    EXPECT_EQ(r.failing, 1u);
    TempFolder dir("cmp-hard");
    const int code = idiff(dir, bad, gradient(), "-fail 0.004 -failpercent 1 -hardfail 0.012 -warn 0.004 -warnpercent 1");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffFail);
    }
}

TEST(Compare, OnePixelOffByHalfFailsByDefault) {
    // One pixel of 8192 is under the default 0.02 % (1.6 pixels): without a hard limit a small object
    // that vanishes would pass. The default hard limit, OpenImageIO's test suite's 0.012, fails it
    const OIIO::ImageBuf bad = withPixel(gradient(128, 64), 60, 30, 0.5f);
    const ComparisonResult r = compareImages(bad, gradient(128, 64), {});
    EXPECT_EQ(r.failing, 1u);
    EXPECT_LT(r.failingPercent(), Thresholds{}.failPercent);
    EXPECT_EQ(Thresholds{}.hardFail, 0.012);
    EXPECT_EQ(r.verdict, Verdict::Fail);

    // The command's defaults are the same
    TempFolder dir("cmp-default-hard");
    writeImageAtomically(gradient(128, 64), dir.file("a.png"), OIIO::TypeDesc::UINT8);
    writeImageAtomically(withPixel(gradient(128, 64), 60, 30, 0.5f), dir.file("b.png"), OIIO::TypeDesc::UINT8);
    const auto run = runCli({"compare", dir.file("b.png"), dir.file("a.png")});
    EXPECT_EQ(run.code, cli::kExitFailure) << run.out;
    EXPECT_NE(run.out.find("hardfail 0.012"), std::string::npos) << run.out;
}

TEST(Compare, NanPixelAlwaysFailsWhereIdiffPasses) {
    const OIIO::ImageBuf bad = withPixel(gradient(), 3, 3, std::nanf(""));
    const ComparisonResult r = compareImages(bad, gradient(), {});
    EXPECT_EQ(r.verdict, Verdict::Fail);
    EXPECT_EQ(r.nonFiniteTest, 1u);
    EXPECT_EQ(r.problem, "1 NaN or infinite pixels in the test image, 0 in the reference");
    TempFolder dir("cmp-nan");
    const int code = idiff(dir, bad, gradient(), "-fail 0.004 -failpercent 0.02 -warn 0.004");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffPass);
    }  // idiff's trap: the NaN is never counted
}

TEST(Compare, FailWithoutWarnDoesNotTurnAPassIntoAWarning) {
    TempFolder dir("cmp-warn");
    // Pixels 0.003 off, under --fail 0.004: a pass, for idiff too
    OIIO::ImageBuf close = gradient();
    OIIO::ImageBufAlgo::add(close, close, 0.003f);
    Thresholds t;
    EXPECT_EQ(compareImages(close, gradient(), t).verdict, Verdict::Pass);
    int code = idiff(dir, close, gradient(), "-fail 0.004");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffPass);
    }

    // Every pixel 0.01 off but --failpercent 100 allows them all: a pass. idiff counts the same pixels
    // against its default warning threshold (1e-6, warnpercent 0) and warns: the trap
    OIIO::ImageBuf off = gradient();
    OIIO::ImageBufAlgo::add(off, off, 0.01f);
    t.failPercent = 100;
    EXPECT_EQ(compareImages(off, gradient(), t).verdict, Verdict::Pass);
    code = idiff(dir, off, gradient(), "-fail 0.004 -failpercent 100");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffWarn);
    }

    // An explicit warning threshold still warns (its percentage then defaults to 0, as in idiff)
    t.warn = 0.004;
    EXPECT_EQ(compareImages(off, gradient(), t).verdict, Verdict::Warn);
    code = idiff(dir, off, gradient(), "-fail 0.004 -failpercent 100 -warn 0.004");
    if (code >= 0) {
        EXPECT_EQ(code, kIdiffWarn);
    }
}

TEST(Compare, SizeMismatchIsItsOwnFailure) {
    const ComparisonResult r = compareImages(gradient(64, 32), gradient(32, 32), {});
    EXPECT_EQ(r.verdict, Verdict::Fail);
    EXPECT_EQ(r.problem, "size mismatch: 64x32x3 against 32x32x3");
}

TEST(Compare, FailPercentIsAPercentageOfPixels) {
    OIIO::ImageBuf bad = gradient();  // 2048 pixels: 0.05 % is one pixel
    bad = withPixel(bad, 1, 1, 0.1f);
    Thresholds t;
    t.failPercent = 0.05;
    t.hardFail = std::numeric_limits<double>::infinity();  // the percentage alone
    EXPECT_EQ(compareImages(bad, gradient(), t).verdict, Verdict::Pass);
    bad = withPixel(bad, 2, 1, 0.1f);
    EXPECT_EQ(compareImages(bad, gradient(), t).verdict, Verdict::Fail);
}

TEST(Flip, ZeroForIdenticalImagesAndGrowsWithTheDifference) {
    const OIIO::ImageBuf a = gradient();
    EXPECT_NEAR(meanFlip(a, a), 0, 1e-7);
    OIIO::ImageBuf b = gradient(), c = gradient();
    OIIO::ImageBufAlgo::add(b, b, 0.02f);
    OIIO::ImageBufAlgo::add(c, c, 0.2f);
    const double small = meanFlip(b, a), large = meanFlip(c, a);
    EXPECT_GT(small, 0);
    EXPECT_GT(large, small);
    EXPECT_LE(large, 1);
    // Black against white is the largest difference there is
    OIIO::ImageBuf black(OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::FLOAT)), white(OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::zero(black);
    const float one[3] = {1, 1, 1};
    OIIO::ImageBufAlgo::fill(white, one);
    EXPECT_GT(meanFlip(black, white), 0.9);
    // Symmetric in its two images, as the paper's colour and feature terms are
    EXPECT_NEAR(meanFlip(b, a), meanFlip(a, b), 1e-6);
}

TEST(DisplayVersion, EncodesLinearFilesOnlyNotPngsReadAsFloat) {
    // keyray compare reads every file with conversion to float: an 8-bit PNG then has float pixels
    // too, but its values are sRGB-encoded already and must not be encoded a second time
    TempFolder dir("display");
    writeImageAtomically(gradient(), dir.file("g.png"), OIIO::TypeDesc::UINT8);
    writeImageAtomically(gradient(), dir.file("g.exr"), OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf png(dir.file("g.png")), exr(dir.file("g.exr"));
    ASSERT_TRUE(png.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << png.geterror();
    ASSERT_TRUE(exr.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << exr.geterror();
    float stored[3], shown[3];
    const OIIO::ImageBuf pngShown = displayVersion(png), exrShown = displayVersion(exr);
    png.getpixel(40, 20, stored);
    pngShown.getpixel(40, 20, shown);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(shown[c], stored[c]) << c;
    exr.getpixel(40, 20, stored);
    exrShown.getpixel(40, 20, shown);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(shown[c], linearToSrgb(stored[c]), 1e-6) << c;
}

TEST(CompareCommand, SequencesWithAMissingFrameAndExitCodes) {
    TempFolder dir("cmp-seq");
    for (int f : {1, 2, 3}) writeImageAtomically(gradient(), dir.file("ref/f_" + std::to_string(f) + ".png"), OIIO::TypeDesc::UINT8);
    for (int f : {1, 2}) writeImageAtomically(gradient(), dir.file("test/f_000" + std::to_string(f) + ".png"), OIIO::TypeDesc::UINT8);
    const auto missing = runCli({"compare", dir.file("test/f_####.png"), dir.file("ref"), "--report", dir.file("r.html")});
    EXPECT_EQ(missing.code, cli::kExitFailure);
    EXPECT_NE(missing.out.find("3        FAIL: missing in the test sequence"), std::string::npos) << missing.out;
    EXPECT_NE(missing.out.find("compare: 3 frames: 2 pass, 0 warn, 1 fail"), std::string::npos) << missing.out;
    EXPECT_TRUE(std::filesystem::exists(dir.file("r.html")));

    writeImageAtomically(gradient(), dir.file("test/f_0003.png"), OIIO::TypeDesc::UINT8);
    EXPECT_EQ(runCli({"compare", dir.file("test"), dir.file("ref")}).code, cli::kExitOk);

    const auto absent = runCli({"compare", dir.file("nope.png"), dir.file("ref/f_1.png")});
    EXPECT_EQ(absent.code, cli::kExitNoInput);
    EXPECT_EQ(absent.err, dir.file("nope.png") + ": no such file\n");
    EXPECT_EQ(runCli({"compare", dir.file("ref/f_1.png"), dir.file("ref")}).code, cli::kExitUsage);
}

TEST(CompareCommand, DiffImagesForFailingFrames) {
    TempFolder dir("cmp-diff");
    writeImageAtomically(gradient(), dir.file("a.png"), OIIO::TypeDesc::UINT8);
    writeImageAtomically(withPixel(gradient(), 4, 4, 0.5f), dir.file("b.png"), OIIO::TypeDesc::UINT8);
    const auto r = runCli({"compare", dir.file("b.png"), dir.file("a.png"), "--diff", dir.file("diffs"), "--hardfail", "0.1", "--failpercent", "5"});
    EXPECT_EQ(r.code, cli::kExitFailure);
    OIIO::ImageBuf diff(dir.file("diffs/diff_image.png"));
    ASSERT_TRUE(diff.read());
    float v[3];
    diff.getpixel(4, 4, v);
    EXPECT_GT(v[0], 0.99f);  // the largest difference is white
    diff.getpixel(20, 20, v);
    EXPECT_EQ(v[0], 0.0f);
}

}  // namespace
}  // namespace keyray::io
