#include <keyray/anim/key_rules.hpp>

#include <sstream>

namespace keyray::anim {
namespace {

/// "time <t>", with t as a default-formatted stream writes it.
std::string timeLabel(double time) {
    std::ostringstream out;
    out << "time " << time;
    return out.str();
}

}  // namespace

void checkKeyCount(std::size_t keyCount) {
    if (keyCount == 0) throw ChannelError("a channel needs at least one key", -1);
}

std::optional<KeyOrderProblem> keyOrderProblem(const std::vector<double>& times, std::size_t i) {
    if (i == 0) return std::nullopt;
    if (times[i] < times[i - 1]) return KeyOrderProblem::BeforePrevious;
    if (i >= 2 && times[i] == times[i - 1] && times[i] == times[i - 2]) return KeyOrderProblem::ThirdAtOneTime;
    return std::nullopt;
}

std::string keyOrderDetail(KeyOrderProblem problem, const std::string& label, const std::string& previousLabel) {
    switch (problem) {
        case KeyOrderProblem::BeforePrevious:
            return label + " is before the previous key's " + previousLabel;
        case KeyOrderProblem::ThirdAtOneTime:
            return "three keys at " + label + " (two make a jump, three are ambiguous)";
    }
    return label + ": keys out of order";
}

void checkKeyTime(const std::vector<double>& times, std::size_t i) {
    if (const std::optional<KeyOrderProblem> problem = keyOrderProblem(times, i))
        throw ChannelError(keyOrderDetail(*problem, timeLabel(times[i]), timeLabel(times[i - 1])), long(i));
}

}  // namespace keyray::anim
