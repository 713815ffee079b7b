#include <keyray/anim/quaternion_channel.hpp>
#include <keyray/core/check.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace keyray::anim {
namespace {

void checkSupported(Interpolation interpolation, long keyIndex) {
    if (interpolation == Interpolation::Step || interpolation == Interpolation::Linear ||
        interpolation == Interpolation::Ease || interpolation == Interpolation::Hermite)
        return;
    throw ChannelError("orientation channels support step, linear, ease and hermite interpolation, not " +
                           std::string(toString(interpolation)),
                       keyIndex);
}

/// The sample of an orientation that does not change.
QuatSample constantSample(const glm::dquat& q) { return {q, {0, 0, 0, 0}}; }

}  // namespace

QuatChannel::QuatChannel(glm::dquat constant) : QuatChannel({QuatKey{0, constant, std::nullopt, std::nullopt, std::nullopt}}, {}) {}

QuatChannel::QuatChannel(std::vector<QuatKey> keys, ChannelOptions options)
    : keys_(std::move(keys)), options_(options) {
    checkKeyCount(keys_.size());
    checkSupported(options_.interpolation, -1);
    for (Extrapolation mode : {options_.before, options_.after})
        if (mode == Extrapolation::Linear || mode == Extrapolation::CycleOffset)
            throw ChannelError("orientation channels support hold, cycle and pingpong extrapolation, not " +
                                   std::string(toString(mode)),
                               -1);
    const std::vector<double> times = keyTimes(keys_);
    for (std::size_t i = 0; i < keys_.size(); ++i) {
        QuatKey& key = keys_[i];
        const long index = long(i);
        if (!std::isfinite(key.time)) throw ChannelError("time is not finite", index);
        const double norm = glm::length(key.value);
        if (!std::isfinite(norm) || norm < 1e-12)
            throw ChannelError("quaternion is zero or not finite", index);
        key.value = key.value / norm;
        scales_.push_back(norm);
        if (key.interpolation) checkSupported(*key.interpolation, index);
        for (const auto* tangent : {&key.inTangent, &key.outTangent})
            if (*tangent && !std::isfinite(glm::length(**tangent))) throw ChannelError("tangent is not finite", index);
        if (segmentInterpolation(key, options_) == Interpolation::Hermite && i + 1 < keys_.size() &&
            (!key.outTangent || !keys_[i + 1].inTangent))
            throw ChannelError("a hermite orientation segment needs this key's out tangent and the next key's in tangent", index);
        checkKeyTime(times, i);
        if (i == 0) continue;
        // Shortest path: q and -q are the same rotation; keep neighbours in one hemisphere
        if (glm::dot(key.value, keys_[i - 1].value) < 0) {
            key.value = -key.value;
            scales_.back() = -norm;
        }
        animated_ |= std::fabs(std::fabs(glm::dot(key.value, keys_[0].value)) - 1.0) > 1e-15;
    }
}

QuatSample QuatChannel::sampleInside(double t) const {
    // upper_bound: the first key after t; the segment is [i, i + 1]
    const auto after = std::upper_bound(keys_.begin(), keys_.end(), t,
                                        [](double time, const QuatKey& key) { return time < key.time; });
    if (after == keys_.end()) return constantSample(keys_.back().value);
    if (after == keys_.begin()) return constantSample(keys_.front().value);
    const QuatKey& k0 = *(after - 1);
    const QuatKey& k1 = *after;
    const double h = k1.time - k0.time;
    // k0.time <= t < k1.time: a jump (two keys at one time) is never a segment
    KEYRAY_DCHECK(h > 0);
    // Normalised and put in one hemisphere when the channel was built
    KEYRAY_DCHECK(std::fabs(glm::length(k0.value) - 1.0) < 1e-9 && glm::dot(k0.value, k1.value) >= 0);
    double u = (t - k0.time) / h;
    double du = 1.0 / h;  // du/dt
    switch (segmentInterpolation(k0, options_)) {
        case Interpolation::Step:
            return constantSample(k0.value);
        case Interpolation::Ease:
            du *= 6.0 * u * (1.0 - u);
            u = u * u * (3.0 - 2.0 * u);
            break;
        case Interpolation::Hermite: {
            // The cubic of the components as given, then normalised: q = v / |v|, dq/dt = (v' - q (q.v')) / |v|
            const std::size_t i = std::size_t(after - keys_.begin()) - 1;
            const glm::dquat p0 = k0.value * scales_[i], p1 = k1.value * scales_[i + 1];
            const glm::dquat m0 = *k0.outTangent * h, m1 = *k1.inTangent * h;
            const double u2 = u * u, u3 = u2 * u;
            const glm::dquat v = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
            const glm::dquat dv = ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 + (3 * u2 - 2 * u) * m1) * du;
            const double length = glm::length(v);
            if (!(length > 1e-12)) return constantSample(k0.value);
            const glm::dquat q = v / length;
            return {q, (dv - q * glm::dot(q, dv)) / length};
        }
        default:
            break;
    }
    // q(u) = q0 (q0^-1 q1)^u; dq/du = q(u) log(q0^-1 q1)
    const glm::dquat delta = glm::conjugate(k0.value) * k1.value;
    const glm::dvec3 axisSin(delta.x, delta.y, delta.z);
    const double sinHalf = glm::length(axisSin);
    const double halfAngle = std::atan2(sinHalf, delta.w);
    if (sinHalf < 1e-12) return constantSample(k0.value);
    const glm::dvec3 axis = axisSin / sinHalf;
    const double a = halfAngle * u;
    const glm::dquat power(std::cos(a), axis * std::sin(a));
    const glm::dquat q = k0.value * power;
    const glm::dquat logDelta(0.0, axis * halfAngle);
    return {q, (q * logDelta) * du};
}

QuatSample QuatChannel::sample(double t) const {
    KEYRAY_DCHECK_MSG(std::isfinite(t), "orientation channel sampled at a non-finite time");
    const double first = keys_.front().time, last = keys_.back().time;
    const bool outside = t < first || t > last;
    if (!outside || last <= first) return sampleInside(t);
    const Extrapolation mode = t < first ? options_.before : options_.after;
    if (mode == Extrapolation::Hold) return sampleInside(t);
    const MappedTime mapped = mapPeriodic(t, first, last, mode);
    QuatSample s = sampleInside(mapped.time);
    s.derivative = s.derivative * mapped.direction;
    return s;
}

}  // namespace keyray::anim
