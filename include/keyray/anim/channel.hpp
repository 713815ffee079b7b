#pragma once
/// \file
/// Key-framed channels: a value of 1 to 4 components given at keys with arbitrary, non-uniform times,
/// evaluated for value and first derivative at any time.
///
/// Every interpolation kind is reduced, when the channel is built, to one cubic polynomial per segment
/// in the local parameter u = (t - t[i]) / (t[i+1] - t[i]). Evaluation is then the same for every kind:
/// a binary search over the segment start times and one Horner step. The binary search is narrowed
/// first by a uniform time index (one bucket per segment, holding how many segments start before it),
/// so that on typical key spacing it runs over one or two candidates instead of log2(n) cache-missing
/// levels. Nothing is allocated per evaluation, and a channel is immutable after construction, so it can
/// be shared between threads.

#include <keyray/anim/interpolation.hpp>
#include <keyray/anim/key_rules.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace keyray::anim {

/// One key frame. Tangents are derivatives per unit of key time (they are scaled by the segment
/// length when the segment is built); handles are values, placed at one and two thirds of the segment.
template <typename T>
struct Key {
    double time = 0;
    T value{};
    /// Interpolation of the segment that starts at this key; the channel's when unset.
    std::optional<Interpolation> interpolation;
    std::optional<T> inTangent;   ///< hermite: slope arriving at this key
    std::optional<T> outTangent;  ///< hermite: slope leaving this key
    std::optional<T> handleIn;    ///< bezier: control point before this key
    std::optional<T> handleOut;   ///< bezier: control point after this key
};

/// A value and its first derivative with respect to time.
template <typename T>
struct Sample {
    T value{};
    T derivative{};
};

/// Options of a channel as a whole.
struct ChannelOptions {
    Interpolation interpolation = Interpolation::Linear;
    Extrapolation before = Extrapolation::Hold;
    Extrapolation after = Extrapolation::Hold;
};

/// The interpolation of the segment that starts at \p key (a Key or a QuatKey): the key's own, else the
/// channel's.
template <typename AnyKey>
Interpolation segmentInterpolation(const AnyKey& key, const ChannelOptions& options) {
    return key.interpolation.value_or(options.interpolation);
}

/// A key-framed channel of double, glm::dvec2, glm::dvec3 or glm::dvec4 values.
///
/// Keys must be in non-decreasing time order. Two keys at one time are a jump: the left limit is the
/// first value; at that time and after it the value is the second. Three keys at one time, keys out of
/// order, no keys, or a non-finite time or value are rejected with a ChannelError.
template <typename T>
class Channel {
public:
    /// A constant channel.
    explicit Channel(T constant = T{});
    Channel(std::vector<Key<T>> keys, ChannelOptions options);

    /// Value at time \p t.
    T value(double t) const;
    /// Value and first derivative at time \p t. At a key the derivative is the one of the segment that
    /// starts there (the right derivative); at the last key, the one of the segment that ends there.
    Sample<T> sample(double t) const;

    const std::vector<Key<T>>& keys() const { return keys_; }
    const ChannelOptions& options() const { return options_; }
    /// True when the value can change over time (more than one distinct key value or any tangent).
    bool isAnimated() const { return animated_; }
    double firstTime() const { return keys_.front().time; }
    double lastTime() const { return keys_.back().time; }

private:
    struct Cubic {
        T c0, c1, c2, c3;  // f(u) = c0 + c1 u + c2 u^2 + c3 u^3
        double invDuration;
    };

    /// Validates the keys and builds the segments' cubics, the time index, the end samples and animated_.
    void build();
    /// Builds bucketStart_ and bucketScale_ from starts_.
    void buildTimeIndex();
    Sample<T> sampleInside(double t) const;
    Sample<T> sampleExtrapolated(double t, Extrapolation mode, bool before) const;

    std::vector<Key<T>> keys_;
    ChannelOptions options_;
    std::size_t bucketOf(double t) const;
    std::size_t findSegment(double t) const;

    std::vector<double> starts_;  // start time of each segment of positive length, ascending
    std::vector<Cubic> cubics_;   // one per entry of starts_
    // Time index: bucketStart_[b] = number of segments whose start falls in a bucket before b
    std::vector<unsigned> bucketStart_;
    double bucketScale_ = 0;      // buckets per unit time
    Sample<T> start_, end_;       // value and slope at the first and last key
    bool animated_ = false;
};

extern template class Channel<double>;
extern template class Channel<glm::dvec2>;
extern template class Channel<glm::dvec3>;
extern template class Channel<glm::dvec4>;

using ScalarChannel = Channel<double>;
using Vec2Channel = Channel<glm::dvec2>;
using Vec3Channel = Channel<glm::dvec3>;
using Vec4Channel = Channel<glm::dvec4>;
/// Colours are linear RGB, interpolated in linear space.
using ColorChannel = Channel<glm::dvec3>;

}  // namespace keyray::anim
