// KEYRAY_DCHECK as Debug and sanitizer builds have it, in every build: this file turns the checks on
// for itself (test_check_inactive.cpp turns them off), so that both modes are tested whatever
// CMAKE_BUILD_TYPE is.

#ifndef KEYRAY_DEBUG_CHECKS
#define KEYRAY_DEBUG_CHECKS 1
#endif
#include <keyray/core/check.hpp>

#include <gtest/gtest.h>

#include <string>

namespace keyray {
namespace {

TEST(CheckActive, APassingCheckEvaluatesItsExpressionOnce) {
    int calls = 0;
    KEYRAY_DCHECK(++calls == 1);
    KEYRAY_DCHECK_MSG(++calls == 2, "not reached");
    EXPECT_EQ(calls, 2);
}

TEST(CheckActive, TheMessageIsEvaluatedOnlyOnFailure) {
    int messages = 0;
    auto message = [&] {
        ++messages;
        return std::string("never");
    };
    KEYRAY_DCHECK_MSG(true, message());
    EXPECT_EQ(messages, 0);
}

TEST(CheckActiveDeathTest, AFailingCheckPrintsFileLineAndExpressionAndAborts) {
    const int keys = 3;
    EXPECT_DEATH(KEYRAY_DCHECK(keys < 2), "test_check_active\\.cpp:[0-9]+: check failed: keys < 2\n");
    EXPECT_DEATH(KEYRAY_DCHECK_MSG(keys == 0, "keys left: " + std::to_string(keys)),
                 "test_check_active\\.cpp:[0-9]+: check failed: keys == 0: keys left: 3\n");
    EXPECT_EXIT(KEYRAY_DCHECK(false), testing::KilledBySignal(SIGABRT), "check failed: false");
}

}  // namespace
}  // namespace keyray
