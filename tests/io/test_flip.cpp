// keyray's LDR-FLIP against NVIDIA's own FLIP tool: four image pairs with the tool's mean LDR-FLIP
// (tests/io/data/flip/README.md says where they come from).

#include "../cli/cli_runner.hpp"

#include <keyray/io/compare.hpp>
#include <keyray/io/flip.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace keyray::io {
namespace {

const std::string kData = std::string(KEYRAY_SOURCE_DIR) + "/tests/io/data/flip/";

struct Expected {
    std::string pair, test, reference;
    double meanFlip = 0;
};

std::vector<Expected> readExpected() {
    std::ifstream in(kData + "expected.csv");
    std::vector<Expected> rows;
    std::string line;
    std::getline(in, line);  // header: pair,test,reference,mean_ldr_flip
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        Expected e;
        std::string value;
        std::getline(fields, e.pair, ',');
        std::getline(fields, e.test, ',');
        std::getline(fields, e.reference, ',');
        std::getline(fields, value);
        e.meanFlip = std::stod(value);
        rows.push_back(e);
    }
    return rows;
}

/// As `keyray compare` reads images: converted to float on reading
OIIO::ImageBuf readAsCompareDoes(const std::string& name) {
    OIIO::ImageBuf image(kData + name);
    EXPECT_TRUE(image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << image.geterror();
    return image;
}

TEST(Flip, MeanMatchesNvidiaFlipToolOnFourPairs) {
    const std::vector<Expected> rows = readExpected();
    ASSERT_EQ(rows.size(), 4u);
    for (const Expected& e : rows) {
        // The path of `keyray compare --metric flip`: float buffers of sRGB PNGs, display versions, FLIP
        const ComparisonResult r = compareImages(readAsCompareDoes(e.test), readAsCompareDoes(e.reference), {}, true);
        EXPECT_NEAR(r.meanFlip, e.meanFlip, 1e-4) << e.pair;
    }
}

TEST(Flip, EightBitImagesReadAsFloatAreNotEncodedAgain) {
    // A PNG read as float is still sRGB-encoded: its display version is the same values
    const OIIO::ImageBuf image = readAsCompareDoes("grad_ref.png");
    const OIIO::ImageBuf display = displayVersion(image);
    float a[3], b[3];
    image.getpixel(80, 45, a);
    display.getpixel(80, 45, b);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], b[c]);
}

TEST(Flip, CompareCommandPrintsTheReferenceToolsMean) {
    const auto r = cli::testing::runCli({"compare", kData + "flat_test.png", kData + "flat_ref.png", "--metric", "flip", "--flipfail", "1",
                                         "--fail", "1", "--hardfail", "1"});
    EXPECT_EQ(r.code, cli::kExitOk) << r.out;
    // Six digits, as the reference tool prints them
    const std::size_t at = r.out.find("  PASS");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NEAR(std::stod(r.out.substr(at - 8, 8)), 0.246262, 1e-4) << r.out;
}

}  // namespace
}  // namespace keyray::io
