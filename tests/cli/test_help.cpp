// keyray help: the --help texts by topic, its usage errors, and the man page made of the same texts.

#include "cli_runner.hpp"

#include <keyray/core/version.hpp>

#include <gtest/gtest.h>

#include <set>
#include <sstream>

namespace keyray::cli {
namespace {

using testing::Result;
using testing::runCli;

const std::vector<std::string> kTopics{"render",   "turntable", "video",       "compare", "validate",
                                       "eval",     "plot",      "spline-demo", "denoise", "help"};

/// A man page's no-fill text back as the terminal text it was made from.
std::string unroff(const std::string& roff) {
    std::string text;
    std::istringstream lines(roff);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("\\&", 0) == 0) line.erase(0, 2);
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == '-' || line[i + 1] == 'e')) {
                text += line[i + 1] == '-' ? '-' : '\\';
                ++i;
            } else {
                text += line[i];
            }
        }
        text += '\n';
    }
    return text;
}

/// The no-fill block that follows \p heading in \p page, as terminal text; empty when there is none.
std::string verbatimAfter(const std::string& page, const std::string& heading) {
    const auto at = page.find(heading + "\n.nf\n");
    if (at == std::string::npos) return {};
    const auto begin = at + heading.size() + 5;
    const auto end = page.find(".fi\n", begin);
    return unroff(page.substr(begin, end - begin));
}

TEST(Help, WithoutTopicPrintsTheMainHelp) {
    const Result help = runCli({"help"});
    EXPECT_EQ(help.code, kExitOk);
    EXPECT_EQ(help.out, runCli({"--help"}).out);
    EXPECT_NE(help.out.find("\n  help "), std::string::npos) << help.out;
}

TEST(Help, TopicPrintsTheCommandsHelp) {
    for (const std::string& topic : kTopics) {
        const Result help = runCli({"help", topic});
        EXPECT_EQ(help.code, kExitOk) << topic;
        EXPECT_EQ(help.err, "") << topic;
        EXPECT_NE(help.out.find("Usage: keyray " + topic + " "), std::string::npos) << help.out;
        EXPECT_EQ(help.out, runCli({topic, "--help"}).out) << topic;
    }
}

TEST(Help, OptionTextsSayWhatTheCommandDoes) {
    // denoise has no scene: its view defaults are the format's own, not "the scene's"
    const std::string denoise = runCli({"denoise", "--help"}).out;
    EXPECT_EQ(denoise.find("scene"), std::string::npos) << denoise;
    EXPECT_NE(denoise.find("(default: standard)"), std::string::npos) << denoise;
    EXPECT_NE(runCli({"render", "--help"}).out.find("(default: the scene's render.view)"), std::string::npos);
    // turntable -o: every container it writes
    EXPECT_NE(runCli({"turntable", "--help"}).out.find("The video: .mp4, .mov, .mkv (H.264, yuv420p) or .gif"), std::string::npos);
    // A number's range as it is, not CLI11's DBL_MAX
    const Result negative = runCli({"render", "s.yaml", "--filter-glossy", "-0.5"});
    EXPECT_EQ(negative.code, kExitUsage);
    EXPECT_EQ(negative.err, "keyray: --filter-glossy: expected a roughness from 0 to 1 (0: off), got -0.5\nRun 'keyray render --help' for usage.\n");
}

TEST(Help, UnknownTopicIsAUsageErrorListingTheTopics) {
    const Result unknown = runCli({"help", "frobnicate"});
    EXPECT_EQ(unknown.code, kExitUsage);
    EXPECT_EQ(unknown.out, "");
    EXPECT_EQ(unknown.err,
              "keyray help: unknown topic 'frobnicate'\n"
              "Topics: render, turntable, video, compare, validate, eval, plot, spline-demo, denoise, help\n");
}

TEST(Help, ManTakesNoTopic) {
    const Result both = runCli({"help", "--man", "render"});
    EXPECT_EQ(both.code, kExitUsage);
    EXPECT_EQ(both.out, "");
    EXPECT_EQ(both.err, "keyray help: --man prints the whole manual and takes no topic\n");
}

TEST(Help, ManPageHasTheSectionsInOrder) {
    const Result man = runCli({"help", "--man"});
    ASSERT_EQ(man.code, kExitOk) << man.err;
    const std::string& page = man.out;
    EXPECT_NE(page.find("\n.TH KEYRAY 1 \"\" \"keyray " KEYRAY_VERSION "\" \"User Commands\"\n"), std::string::npos);
    EXPECT_NE(page.find("\n.SH NAME\nkeyray \\- an offline renderer for key\\-framed animation\n"), std::string::npos);
    std::size_t previous = 0;
    for (const char* section : {"NAME", "SYNOPSIS", "DESCRIPTION", "COMMANDS"}) {
        const auto at = page.find(std::string("\n.SH ") + section + "\n");
        ASSERT_NE(at, std::string::npos) << section;
        EXPECT_GT(at, previous) << section;
        previous = at;
    }
    EXPECT_NE(page.find("\n.SH SYNOPSIS\n.B keyray\n[OPTIONS] SUBCOMMAND\n.br\n.B keyray render\n[OPTIONS] scene\n"),
              std::string::npos) << page;
    EXPECT_NE(page.find("\n.B keyray spline\\-demo\n[OPTIONS]\n.br\n"), std::string::npos) << page;
}

TEST(Help, ManPageHoldsEveryHelpTextVerbatim) {
    const std::string page = runCli({"help", "--man"}).out;
    EXPECT_EQ(verbatimAfter(page, ".SH DESCRIPTION"), runCli({"--help"}).out);
    for (const std::string& topic : kTopics) {
        std::string heading = ".SS " + topic;
        if (topic == "spline-demo") heading = ".SS spline\\-demo";
        EXPECT_EQ(verbatimAfter(page, heading), runCli({topic, "--help"}).out) << topic;
    }
}

TEST(Help, ManPageLinesAreOnlyTheRequestsItUses) {
    const std::set<std::string> requests{".\\\"", ".TH", ".SH", ".SS", ".B", ".br", ".nf", ".fi", ".PP"};
    std::istringstream lines(runCli({"help", "--man"}).out);
    for (std::string line; std::getline(lines, line);) {
        if (line.empty() || (line[0] != '.' && line[0] != '\'')) continue;
        EXPECT_EQ(requests.count(line.substr(0, line.find(' '))), 1u) << line;
    }
}

}  // namespace
}  // namespace keyray::cli
