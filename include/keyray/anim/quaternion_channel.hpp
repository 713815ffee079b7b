#pragma once
/// \file
/// Orientation channels: unit quaternion keys interpolated by spherical linear interpolation.

#include <keyray/anim/channel.hpp>  // ChannelOptions, ChannelError
#include <keyray/anim/interpolation.hpp>

#include <glm/gtc/quaternion.hpp>

#include <vector>

namespace keyray::anim {

/// One orientation key. Quaternions are (w, x, y, z) and need not be normalised: the channel
/// normalises them when it is built.
struct QuatKey {
    double time = 0;
    glm::dquat value{1, 0, 0, 0};
    /// Interpolation of the segment that starts at this key: step, linear (slerp), ease (slerp with
    /// an eased parameter) or hermite (below). The channel's when unset.
    std::optional<Interpolation> interpolation;
    /// Hermite: the slopes of the four components (w, x, y, z) per second, arriving at and leaving this
    /// key. A hermite segment is the cubic Hermite of the components as given (not normalised, not
    /// sign-flipped), with these slopes scaled by the segment's length, then normalised: glTF's
    /// CUBICSPLINE rotation exactly. Both keys of a hermite segment need their tangent.
    std::optional<glm::dquat> inTangent{};
    std::optional<glm::dquat> outTangent{};
};

/// A value of an orientation channel and its time derivative dq/dt (a quaternion, not an angular
/// velocity; the angular velocity in the rotated frame is 2 conj(q) dq/dt).
struct QuatSample {
    glm::dquat value{1, 0, 0, 0};
    glm::dquat derivative{0, 0, 0, 0};
};

/// A key-framed orientation. The shortest path between neighbouring keys is fixed once, when the
/// channel is built, by flipping the sign of a key whose dot product with its predecessor is negative.
/// Supports the step, linear, ease and hermite interpolations and the hold, cycle and pingpong extrapolations;
/// the others throw ChannelError (linear or cycle-offset extrapolation of a rotation has no single
/// meaning). Keys follow the same time rules as Channel (jumps allowed, order required).
class QuatChannel {
public:
    explicit QuatChannel(glm::dquat constant = glm::dquat(1, 0, 0, 0));
    QuatChannel(std::vector<QuatKey> keys, ChannelOptions options);

    glm::dquat value(double t) const { return sample(t).value; }
    QuatSample sample(double t) const;

    const std::vector<QuatKey>& keys() const { return keys_; }
    bool isAnimated() const { return animated_; }

private:
    QuatSample sampleInside(double t) const;

    std::vector<QuatKey> keys_;
    std::vector<double> scales_;  ///< per key: the value as given is keys_[i].value * scales_[i] (norm and sign)
    ChannelOptions options_;
    bool animated_ = false;
};

}  // namespace keyray::anim
