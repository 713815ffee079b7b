#pragma once
/// \file
/// What every channel kind asks of its keys: at least one key, and times in order with at most two keys
/// at one time (two make a jump). The rules and their wording are written here once, for Channel,
/// QuatChannel and for callers that check keys before building a channel (the scene loader, which names
/// times in the units the scene file gives).

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace keyray::anim {

/// A channel could not be built from its keys. keyIndex names the offending key, or -1; what() is
/// "key N: <detail>" when a key is named, else the detail alone.
class ChannelError : public std::invalid_argument {
public:
    ChannelError(const std::string& detail, long keyIndex)
        : std::invalid_argument(keyIndex >= 0 ? "key " + std::to_string(keyIndex) + ": " + detail : detail),
          detail_(detail), keyIndex_(keyIndex) {}
    long keyIndex() const { return keyIndex_; }
    /// The message without the key prefix.
    const std::string& detail() const { return detail_; }

private:
    std::string detail_;
    long keyIndex_;
};

/// Throws ChannelError("a channel needs at least one key", -1) when \p keyCount is 0.
void checkKeyCount(std::size_t keyCount);

/// A rule of key order that a key breaks.
enum class KeyOrderProblem {
    BeforePrevious,  ///< its time is before the previous key's
    ThirdAtOneTime,  ///< it is the third key at one time (two make a jump, three are ambiguous)
};

/// The key order rule that key \p i of \p times breaks against the keys before it; nullopt when it breaks
/// none (always for key 0). Times are compared as given, so a NaN breaks no rule: check finiteness first.
std::optional<KeyOrderProblem> keyOrderProblem(const std::vector<double>& times, std::size_t i);

/// The message for \p problem at a key whose time is written \p label and whose predecessor's time is
/// written \p previousLabel, e.g. "time 1 is before the previous key's time 2" or
/// "three keys at frame 5 (two make a jump, three are ambiguous)".
std::string keyOrderDetail(KeyOrderProblem problem, const std::string& label, const std::string& previousLabel);

/// The times of \p keys, any sequence of keys with a `time` member, for keyOrderProblem and checkKeyTime.
template <typename Keys>
std::vector<double> keyTimes(const Keys& keys) {
    std::vector<double> times;
    times.reserve(keys.size());
    for (const auto& key : keys) times.push_back(key.time);
    return times;
}

/// Throws ChannelError(detail, i) when key \p i of \p times breaks a key order rule against the keys before
/// it; the detail names times as "time <t>" in seconds. Channels call it key by key, after the key's other
/// checks, so that the error names the first offending key.
void checkKeyTime(const std::vector<double>& times, std::size_t i);

}  // namespace keyray::anim
