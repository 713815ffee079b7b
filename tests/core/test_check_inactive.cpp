// KEYRAY_DCHECK as release builds have it, in every build: this file turns the checks off for itself
// (test_check_active.cpp turns them on).

#undef KEYRAY_DEBUG_CHECKS
#include <keyray/core/check.hpp>

#include <gtest/gtest.h>

#include <string>

namespace keyray {
namespace {

TEST(CheckInactive, NeitherExpressionNorMessageIsEvaluated) {
    int calls = 0;
    KEYRAY_DCHECK(++calls > 100);
    KEYRAY_DCHECK_MSG(++calls > 100, std::to_string(++calls));
    EXPECT_EQ(calls, 0);
}

TEST(CheckInactive, AFalseCheckDoesNothing) {
    KEYRAY_DCHECK(false);
    KEYRAY_DCHECK_MSG(1 + 1 == 3, "compiled out");
    SUCCEED();
}

// A check that compiles out is still type-checked: KEYRAY_DCHECK(undeclared) fails to compile in every
// build (not testable at run time; the expression sits in an unevaluated sizeof).

}  // namespace
}  // namespace keyray
