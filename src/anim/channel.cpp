#include <keyray/anim/basis.hpp>
#include <keyray/anim/channel.hpp>
#include <keyray/core/check.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>

namespace keyray::anim {
namespace {

// --- Component access, so that per-component algorithms (monotone) work for double and glm vectors ---
template <typename T>
struct Components;

template <>
struct Components<double> {
    static constexpr int count = 1;
    static double& at(double& v, int) { return v; }
    static double at(const double& v, int) { return v; }
};

template <int N>
struct Components<glm::vec<N, double, glm::defaultp>> {
    using V = glm::vec<N, double, glm::defaultp>;
    static constexpr int count = N;
    static double& at(V& v, int i) { return v[i]; }
    static double at(const V& v, int i) { return v[i]; }
};

template <typename T>
bool isFinite(const T& v) {
    for (int i = 0; i < Components<T>::count; ++i)
        if (!std::isfinite(Components<T>::at(v, i))) return false;
    return true;
}

template <typename T>
bool isZero(const T& v) {
    for (int i = 0; i < Components<T>::count; ++i)
        if (Components<T>::at(v, i) != 0.0) return false;
    return true;
}

template <typename T>
bool equal(const T& a, const T& b) {
    for (int i = 0; i < Components<T>::count; ++i)
        if (Components<T>::at(a, i) != Components<T>::at(b, i)) return false;
    return true;
}

/// Rejects keys a channel cannot be built from: none at all, a time, value, tangent or handle that is
/// not finite, a key before its predecessor, or three keys at one time. Keys are checked in order, each
/// completely before the next, so the error names the first offending key.
template <typename T>
void validateKeys(const std::vector<Key<T>>& keys) {
    checkKeyCount(keys.size());
    const std::vector<double> times = keyTimes(keys);
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const Key<T>& key = keys[i];
        if (!std::isfinite(key.time)) throw ChannelError("time is not finite", long(i));
        if (!isFinite(key.value)) throw ChannelError("value is not finite", long(i));
        for (const auto* extra : {&key.inTangent, &key.outTangent, &key.handleIn, &key.handleOut})
            if (*extra && !isFinite(**extra))
                throw ChannelError("tangent or handle is not finite", long(i));
        checkKeyTime(times, i);
    }
}

/// The slope of the straight line from each key to the next, (p[k+1] - p[k]) / (t[k+1] - t[k]), indexed
/// by the first key; zero across a jump and at the last key.
template <typename T>
std::vector<T> secantSlopes(const std::vector<Key<T>>& keys) {
    std::vector<T> secants(keys.size(), T{});
    for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
        const double h = keys[k + 1].time - keys[k].time;
        if (h > 0) secants[k] = (keys[k + 1].value - keys[k].value) / h;
    }
    return secants;
}

/// The last key of the run of strictly increasing times that starts at key \p a (\p a itself when the
/// next key is a jump or there is none).
template <typename T>
std::size_t runEnd(const std::vector<Key<T>>& keys, std::size_t a) {
    std::size_t b = a;
    while (b + 1 < keys.size() && keys[b + 1].time > keys[b].time) ++b;
    return b;
}

/// Slope estimates at every key, per unit of key time, for the kinds that derive their tangents from the
/// key values. Indexed by key; each run writes its own range before reading it.
template <typename T>
struct TangentEstimates {
    explicit TangentEstimates(std::size_t count) : catmull(count), finite(count), monotone(count) {}
    std::vector<T> catmull;   ///< catmull-rom, and the hermite tangents and bezier handles a key leaves out
    std::vector<T> finite;    ///< finite-difference: the mean of the two neighbouring secants
    std::vector<T> monotone;  ///< monotone: the finite-difference slopes limited by Fritsch-Carlson
};

/// Limits the slopes of the run [a, b] so that the Hermite segments through them are monotone wherever
/// the keys are (Fritsch-Carlson), one component at a time.
template <typename T>
void limitToMonotone(const std::vector<T>& secants, std::size_t a, std::size_t b, std::vector<T>& slopes) {
    // Step 1: no slope at a local extremum or flat neighbour
    for (std::size_t k = a + 1; k < b; ++k) {
        for (int c = 0; c < Components<T>::count; ++c) {
            const double left = Components<T>::at(secants[k - 1], c);
            const double right = Components<T>::at(secants[k], c);
            if (left * right <= 0) Components<T>::at(slopes[k], c) = 0;
        }
    }
    // Step 2: bring (alpha, beta) inside the circle of radius 3, per segment
    for (std::size_t k = a; k < b; ++k) {
        for (int c = 0; c < Components<T>::count; ++c) {
            const double d = Components<T>::at(secants[k], c);
            double& m0 = Components<T>::at(slopes[k], c);
            double& m1 = Components<T>::at(slopes[k + 1], c);
            if (d == 0) {
                m0 = m1 = 0;
                continue;
            }
            const double alpha = m0 / d, beta = m1 / d;
            const double radius2 = alpha * alpha + beta * beta;
            if (radius2 > 9) {
                const double tau = 3.0 / std::sqrt(radius2);
                m0 = tau * alpha * d;
                m1 = tau * beta * d;
            }
        }
    }
}

/// Writes the tangent estimates at the keys of the run [a, b] (b > a): central inside the run, one-sided
/// at its ends.
template <typename T>
void estimateTangents(const std::vector<Key<T>>& keys, std::size_t a, std::size_t b, const std::vector<T>& secants,
                      TangentEstimates<T>& tangents) {
    for (std::size_t k = a; k <= b; ++k) {
        if (k == a) {
            tangents.catmull[k] = tangents.finite[k] = secants[a];
        } else if (k == b) {
            tangents.catmull[k] = tangents.finite[k] = secants[b - 1];
        } else {
            tangents.catmull[k] = (keys[k + 1].value - keys[k - 1].value) / (keys[k + 1].time - keys[k - 1].time);
            tangents.finite[k] = 0.5 * (secants[k - 1] + secants[k]);
        }
        tangents.monotone[k] = tangents.finite[k];
    }
    limitToMonotone(secants, a, b, tangents.monotone);
}

/// Solves the natural cubic spline's second derivatives M over keys [a, b] (times strictly
/// increasing), with M[a] = M[b] = 0, by the Thomas algorithm on the non-uniform tridiagonal system
///   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (d[i] - d[i-1]).
template <typename T>
std::vector<T> naturalSecondDerivatives(const std::vector<Key<T>>& keys, std::size_t a, std::size_t b,
                                        const std::vector<T>& secants) {
    const std::size_t n = b - a + 1;
    std::vector<T> m(n, T{});
    if (n < 3) return m;
    std::vector<double> diag(n), upper(n);
    std::vector<T> rhs(n);
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double hPrev = keys[a + i].time - keys[a + i - 1].time;
        const double h = keys[a + i + 1].time - keys[a + i].time;
        diag[i] = 2.0 * (hPrev + h);
        upper[i] = h;
        rhs[i] = 6.0 * (secants[a + i] - secants[a + i - 1]);
        if (i > 1) {  // eliminate the sub-diagonal entry hPrev
            const double factor = hPrev / diag[i - 1];
            diag[i] -= factor * upper[i - 1];
            rhs[i] -= factor * rhs[i - 1];
        }
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
        m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
        if (i == 1) break;
    }
    return m;
}

/// The power-basis coefficients c0..c3, in u = (t - t[k]) / (t[k+1] - t[k]), of the segment from key \p k
/// to key k + 1 of the run [a, b], filled in by \p kind. \p curvature holds the run's natural-spline
/// second derivatives (naturalSecondDerivatives) and is only read by a natural segment.
template <typename T>
std::array<T, 4> segmentCubic(const std::vector<Key<T>>& keys, std::size_t a, std::size_t b, std::size_t k,
                              Interpolation kind, const TangentEstimates<T>& tangents, const std::vector<T>& curvature) {
    const T& p0 = keys[k].value;
    const T& p1 = keys[k + 1].value;
    const double h = keys[k + 1].time - keys[k].time;
    auto hermite = [&](const T& m0, const T& m1) { return combineBasis(kHermiteBasis, p0, p1, m0 * h, m1 * h); };
    switch (kind) {
        case Interpolation::Step:
        case Interpolation::kCount:
            break;
        case Interpolation::Linear:
            return {p0, p1 - p0, T{}, T{}};
        case Interpolation::Ease:
            return {p0, T{}, 3.0 * (p1 - p0), -2.0 * (p1 - p0)};
        case Interpolation::Natural: {
            const T& m0 = curvature[k - a];
            const T& m1 = curvature[k - a + 1];
            return {p0, (p1 - p0) - h * h * (2.0 * m0 + m1) / 6.0, 0.5 * h * h * m0, h * h * (m1 - m0) / 6.0};
        }
        case Interpolation::Hermite:
            return hermite(keys[k].outTangent.value_or(tangents.catmull[k]),
                           keys[k + 1].inTangent.value_or(tangents.catmull[k + 1]));
        case Interpolation::FiniteDifference:
            return hermite(tangents.finite[k], tangents.finite[k + 1]);
        case Interpolation::CatmullRom:
            return hermite(tangents.catmull[k], tangents.catmull[k + 1]);
        case Interpolation::Monotone:
            return hermite(tangents.monotone[k], tangents.monotone[k + 1]);
        case Interpolation::BSpline: {
            // Uniform cubic B-spline over p[k-1] .. p[k+2] with phantom end points
            const T q0 = k == a ? 2.0 * p0 - p1 : keys[k - 1].value;
            const T q3 = k + 1 == b ? 2.0 * p1 - p0 : keys[k + 2].value;
            return combineBasis(kBSplineBasis, q0, p0, p1, q3);
        }
        case Interpolation::Bezier: {
            const T h1 = keys[k].handleOut.value_or(p0 + tangents.catmull[k] * (h / 3.0));
            const T h2 = keys[k + 1].handleIn.value_or(p1 - tangents.catmull[k + 1] * (h / 3.0));
            return combineBasis(kBezierBasis, p0, h1, h2, p1);
        }
    }
    // Step, and kCount or any other value that is not a kind: the key's value until the next key
    return {p0, T{}, T{}, T{}};
}

}  // namespace

template <typename T>
Channel<T>::Channel(T constant) {
    Key<T> key;
    key.value = constant;
    keys_.push_back(key);
    build();
}

template <typename T>
Channel<T>::Channel(std::vector<Key<T>> keys, ChannelOptions options)
    : keys_(std::move(keys)), options_(options) {
    build();
}

template <typename T>
void Channel<T>::build() {
    validateKeys(keys_);

    // One cubic per segment of positive length. Each run of strictly increasing times is built on its
    // own: jumps (equal times) separate runs, and tangent estimates and global splines stop at them
    const std::size_t count = keys_.size();
    const std::vector<T> secants = secantSlopes(keys_);
    TangentEstimates<T> tangents(count);
    for (std::size_t a = 0; a < count;) {
        const std::size_t b = runEnd(keys_, a);
        if (b > a) {
            estimateTangents(keys_, a, b, secants, tangents);
            bool needsNatural = false;
            for (std::size_t k = a; k < b; ++k)
                needsNatural |= segmentInterpolation(keys_[k], options_) == Interpolation::Natural;
            const std::vector<T> curvature =
                needsNatural ? naturalSecondDerivatives(keys_, a, b, secants) : std::vector<T>();
            for (std::size_t k = a; k < b; ++k) {
                const std::array<T, 4> c =
                    segmentCubic(keys_, a, b, k, segmentInterpolation(keys_[k], options_), tangents, curvature);
                starts_.push_back(keys_[k].time);
                cubics_.push_back({c[0], c[1], c[2], c[3], 1.0 / (keys_[k + 1].time - keys_[k].time)});
            }
        }
        a = b + 1;
    }

    buildTimeIndex();

    // What findSegment relies on: one cubic per segment, starts strictly increasing (every segment has
    // a positive length), and the time index counting every segment once
    KEYRAY_DCHECK(cubics_.size() == starts_.size());
    KEYRAY_DCHECK(std::adjacent_find(starts_.begin(), starts_.end(), std::greater_equal<>()) == starts_.end());
    KEYRAY_DCHECK(starts_.empty() || bucketStart_.back() == starts_.size());

    // End values and slopes, used by hold and linear extrapolation
    start_ = {keys_.front().value, T{}};
    end_ = {keys_.back().value, T{}};
    if (count >= 2 && keys_[1].time > keys_[0].time) start_.derivative = cubics_.front().c1 * cubics_.front().invDuration;
    if (count >= 2 && keys_[count - 1].time > keys_[count - 2].time) {
        const Cubic& c = cubics_.back();
        end_.derivative = (c.c1 + 2.0 * c.c2 + 3.0 * c.c3) * c.invDuration;
    }

    animated_ = false;
    for (const Key<T>& key : keys_) animated_ |= !equal(key.value, keys_.front().value);
    for (const Cubic& c : cubics_) animated_ |= !isZero(c.c1) || !isZero(c.c2) || !isZero(c.c3);
}

template <typename T>
void Channel<T>::buildTimeIndex() {
    // bucketOf is monotone in t, so for t in bucket b every segment starting in an earlier bucket starts
    // at or before t, and every one starting in a later bucket starts after it: the segment holding t is
    // within [bucketStart_[b] - 1, bucketStart_[b + 1] - 1]
    if (starts_.empty()) return;
    const std::size_t buckets = starts_.size();
    bucketScale_ = double(buckets) / (lastTime() - firstTime());
    bucketStart_.assign(buckets + 1, 0);
    for (double start : starts_) ++bucketStart_[bucketOf(start) + 1];
    for (std::size_t b = 1; b <= buckets; ++b) bucketStart_[b] += bucketStart_[b - 1];
}

template <typename T>
std::size_t Channel<T>::bucketOf(double t) const {
    return std::min(starts_.size() - 1, static_cast<std::size_t>((t - firstTime()) * bucketScale_));
}

template <typename T>
std::size_t Channel<T>::findSegment(double t) const {
    // Binary search for the last segment starting at or before t, over the candidates of t's bucket
    const std::size_t bucket = bucketOf(t);
    const std::size_t lo = std::max(bucketStart_[bucket], 1u) - 1;
    const double* base = starts_.data() + lo;
    std::size_t n = bucketStart_[bucket + 1] - lo;
    while (n > 1) {
        const std::size_t half = n / 2;
        base = base[half] <= t ? base + half : base;
        n -= half;
    }
    const std::size_t segment = std::size_t(base - starts_.data());
    // The bucket's candidates held t's segment: the last one starting at or before t
    KEYRAY_DCHECK(starts_[segment] <= t);
    KEYRAY_DCHECK(segment + 1 == starts_.size() || starts_[segment + 1] > t);
    return segment;
}

template <typename T>
Sample<T> Channel<T>::sampleInside(double t) const {
    KEYRAY_DCHECK(t >= firstTime() && t <= lastTime());
    if (t >= lastTime()) return end_;
    const std::size_t segment = findSegment(t);
    const Cubic& c = cubics_[segment];
    const double u = (t - starts_[segment]) * c.invDuration;
    return {c.c0 + u * (c.c1 + u * (c.c2 + u * c.c3)), (c.c1 + u * (2.0 * c.c2 + 3.0 * u * c.c3)) * c.invDuration};
}

template <typename T>
Sample<T> Channel<T>::sampleExtrapolated(double t, Extrapolation mode, bool before) const {
    const Sample<T>& end = before ? start_ : end_;
    const double period = lastTime() - firstTime();
    if (period <= 0 || mode == Extrapolation::Hold) return {end.value, T{}};
    if (mode == Extrapolation::Linear) return {end.value + end.derivative * (t - (before ? firstTime() : lastTime())), end.derivative};
    const MappedTime mapped = mapPeriodic(t, firstTime(), lastTime(), mode);
    Sample<T> s = sampleInside(mapped.time);
    s.derivative = s.derivative * mapped.direction;
    if (mode == Extrapolation::CycleOffset) s.value = s.value + mapped.cycles * (end_.value - start_.value);
    return s;
}

template <typename T>
T Channel<T>::value(double t) const {
    return sample(t).value;
}

template <typename T>
Sample<T> Channel<T>::sample(double t) const {
    // Frame times are finite; a NaN would fall through every comparison below into the segment search
    KEYRAY_DCHECK_MSG(std::isfinite(t), "channel sampled at a non-finite time");
    if (starts_.empty()) {  // every key at one time: a constant, or a single jump
        if (t < firstTime()) return {keys_.front().value, T{}};
        return {keys_.back().value, T{}};
    }
    if (t < firstTime()) return sampleExtrapolated(t, options_.before, true);
    if (t > lastTime()) return sampleExtrapolated(t, options_.after, false);
    return sampleInside(t);
}

template class Channel<double>;
template class Channel<glm::dvec2>;
template class Channel<glm::dvec3>;
template class Channel<glm::dvec4>;

}  // namespace keyray::anim
