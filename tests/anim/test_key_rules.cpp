// Unit tests of the key rules shared by every channel kind and by the scene loader.

#include <keyray/anim/channel.hpp>
#include <keyray/anim/key_rules.hpp>
#include <keyray/anim/quaternion_channel.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace keyray::anim {
namespace {

TEST(KeyRules, FindsTheRuleAKeyBreaks) {
    const std::vector<double> times{0, 1, 1, 0.5, 2, 2, 2};
    EXPECT_EQ(keyOrderProblem(times, 0), std::nullopt);
    EXPECT_EQ(keyOrderProblem(times, 1), std::nullopt);
    EXPECT_EQ(keyOrderProblem(times, 2), std::nullopt);  // two keys at one time are a jump
    EXPECT_EQ(keyOrderProblem(times, 3), KeyOrderProblem::BeforePrevious);
    EXPECT_EQ(keyOrderProblem(times, 5), std::nullopt);
    EXPECT_EQ(keyOrderProblem(times, 6), KeyOrderProblem::ThirdAtOneTime);
    EXPECT_EQ(keyOrderProblem({1, std::nan("")}, 1), std::nullopt);
}

TEST(KeyRules, WordsTheProblemWithTheCallersLabels) {
    EXPECT_EQ(keyOrderDetail(KeyOrderProblem::BeforePrevious, "frame 5", "frame 10"),
              "frame 5 is before the previous key's frame 10");
    EXPECT_EQ(keyOrderDetail(KeyOrderProblem::ThirdAtOneTime, "frame 1", "frame 1"),
              "three keys at frame 1 (two make a jump, three are ambiguous)");
}

TEST(KeyRules, ThrowsNamingTheKeyAndItsTimeInSeconds) {
    try {
        checkKeyTime({0, 2.5, 1.25}, 2);
        FAIL();
    } catch (const ChannelError& e) {
        EXPECT_STREQ(e.what(), "key 2: time 1.25 is before the previous key's time 2.5");
        EXPECT_EQ(e.keyIndex(), 2);
    }
    EXPECT_NO_THROW(checkKeyTime({0, 2.5, 1.25}, 1));
    EXPECT_THROW(checkKeyCount(0), ChannelError);
    EXPECT_NO_THROW(checkKeyCount(1));
}

TEST(KeyRules, OrientationChannelsWordTheirErrorsAsChannelsDo) {
    const glm::dquat q(1, 0, 0, 0);
    try {
        QuatChannel({{0, q, {}}, {1, q, {}}, {1, q, {}}, {1, q, {}}}, {});
        FAIL();
    } catch (const ChannelError& e) {
        EXPECT_STREQ(e.what(), "key 3: three keys at time 1 (two make a jump, three are ambiguous)");
    }
    try {
        QuatChannel({{0, q, {}}, {2, q, {}}, {1, q, {}}}, {});
        FAIL();
    } catch (const ChannelError& e) {
        EXPECT_STREQ(e.what(), "key 2: time 1 is before the previous key's time 2");
    }
}

}  // namespace
}  // namespace keyray::anim
