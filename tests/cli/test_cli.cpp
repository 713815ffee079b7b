// The command line: help, version, usage errors, and the spline demo.

#include "cli_runner.hpp"

#include <keyray/core/version.hpp>

#include <gtest/gtest.h>

namespace keyray::cli {
namespace {

using testing::Result;
using testing::runCli;

TEST(Cli, VersionAndHelp) {
    const Result version = runCli({"--version"});
    EXPECT_EQ(version.code, 0);
    EXPECT_EQ(version.out, std::string("keyray ") + KEYRAY_VERSION + "\n");
    const Result help = runCli({"--help"});
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("spline-demo"), std::string::npos);
}

TEST(Cli, UsageErrorsExit64) {
    EXPECT_EQ(runCli({}).code, kExitUsage);
    const Result unknown = runCli({"frobnicate"});
    EXPECT_EQ(unknown.code, kExitUsage);
    EXPECT_EQ(unknown.err, "keyray: unknown command 'frobnicate'\nRun 'keyray --help' for usage.\n");
    EXPECT_EQ(runCli({"spline-demo", "--step", "-1"}).code, kExitUsage);
}

TEST(Cli, SplineDemoPrintsEveryInterpolation) {
    const Result r = runCli({"spline-demo", "--keys", "0:0,1:1", "--step", "0.5"});
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.out,
              "time,step,linear,ease,natural,hermite,finite-difference,catmull-rom,bspline,bezier,monotone\n"
              "0,0,0,0,0,0,0,0,0,0,0\n"
              "0.5,0,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5\n"
              "1,1,1,1,1,1,1,1,1,1,1\n");
}

TEST(Cli, SplineDemoRejectsBadKeys) {
    const Result bad = runCli({"spline-demo", "--keys", "0:0,1x"});
    EXPECT_EQ(bad.code, kExitUsage);
    EXPECT_EQ(bad.err, "keyray spline-demo: --keys: expected TIME:VALUE pairs separated by commas, got '1x'\n");
    const Result order = runCli({"spline-demo", "--keys", "1:0,0:1"});
    EXPECT_EQ(order.code, kExitUsage);
    EXPECT_EQ(order.err, "keyray spline-demo: --keys: key 1: time 0 is before the previous key's time 1\n");
}

}  // namespace
}  // namespace keyray::cli
