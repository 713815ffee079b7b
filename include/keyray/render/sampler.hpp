#pragma once
/// \file
/// The sample values of a pixel sample, behind one interface: every number a path uses (the film
/// offset, the reserved time and lens numbers, and every bounce's light, BSDF, lobe and roulette
/// numbers) is one dimension of the sample, drawn by get1D/get2D/getPixel2D. Two kinds:
///
/// - **zsobol** (the default): Owen-scrambled Sobol points (Burley 2020, "Practical Hash-based Owen
///   Scrambling") with the pixels' sample indices decorrelated along a Morton curve, as pbrt-v4's
///   ZSobolSampler does (Ahmed and Wonka 2020, "Screen-Space Blue-Noise Diffusion of Monte Carlo
///   Sampling Error via Hierarchical Ordering of Pixels"). Every dimension is a 1-D or 2-D projection
///   of the first two Sobol dimensions, scrambled by a hash of (seed, dimension), so every 1-D and 2-D
///   projection of a pixel's first 2^k samples is stratified. The algorithm follows pbrt-v4
///   (src/pbrt/samplers.h, src/pbrt/util/lowdiscrepancy.h; Apache License 2.0, Copyright (c) 1998-2020
///   Matt Pharr, Wenzel Jakob and Greg Humphreys); the second Sobol dimension's matrix is computed here.
/// - **independent**: what keyray used before: one PCG32 stream per (seed, frame, pixel, sample) for the
///   path and an R2 sequence with a per-pixel Cranley-Patterson rotation for the film offset. Its paths
///   are those of the earlier keyray, number for number.
///
/// Either way a sample's numbers depend only on (seed, frame, pixel, sample index), never on threads.
///
/// **Dimension order** (`SampleDimension`): 0-1 the film offset (getPixel2D), 2 the time in the shutter
/// (1-D), 3-4 the lens (2-D), then one block of kBounceDimensions per bounce: its BSDF direction (2-D),
/// lobe (1-D), Russian roulette (1-D), light pick (1-D) and one 2-D light sample per light sampled (up
/// to LightSet::kSampleAllLimit). The time and lens dimensions are always skipped when nothing uses them,
/// so that the paths never depend on whether they are drawn.

#include <keyray/core/math.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <glm/vec2.hpp>

#include <algorithm>
#include <cstdint>

namespace keyray::render {

/// Where each use of a sample's numbers sits in its dimensions (see the file comment).
namespace dims {
constexpr int kPixel = 0;        ///< 2-D: the film offset
constexpr int kTime = 2;         ///< 1-D: the time within the shutter (reserved)
constexpr int kLens = 3;         ///< 2-D: the point on the lens (reserved)
constexpr int kFirstBounce = 5;  ///< where bounce 0's block starts
// Offsets within a bounce's block
constexpr int kBsdf = 0;       ///< 2-D
constexpr int kLobe = 2;       ///< 1-D
constexpr int kRoulette = 3;   ///< 1-D
constexpr int kLightPick = 4;  ///< 1-D
constexpr int kLight = 5;      ///< 2-D each, one per light sampled
constexpr int kMaxLightsPerBounce = 8;
constexpr int kBounceDimensions = kLight + 2 * kMaxLightsPerBounce;
/// The first dimension of \p offset in bounce \p depth's block.
constexpr int bounce(int depth, int offset) { return kFirstBounce + depth * kBounceDimensions + offset; }
}  // namespace dims

/// The camera's numbers of a sample: the film offset's point of [0, 1)^2, then the time and lens.
struct CameraSample {
    glm::vec2 film{0.5f};
    float time = 0.5f;
    glm::vec2 lens{0.5f};
};

namespace sobol {

constexpr std::uint32_t reverseBits32(std::uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
    return (v >> 16) | (v << 16);
}

/// Sobol dimension 1's generator matrix (primitive polynomial x + 1): column i is column i - 1 xor
/// itself shifted right by one, starting at the top bit (the Pascal matrix mod 2), for indices of up to
/// 64 bits (32 output bits: every column has its top bit set, so no index bit may be dropped).
struct SecondDimension {
    std::uint32_t columns[64] = {};
    constexpr SecondDimension() {
        std::uint32_t v = 0x80000000u;
        for (int i = 0; i < 64; ++i) {
            columns[i] = v;
            v ^= v >> 1;
        }
    }
};
inline constexpr SecondDimension kSecondDimension{};

/// The second dimension's matrix-vector product by bytes of the index: entry [k][b] is the xor of the
/// columns 8k..8k+7 that byte value b selects (the bit loop over a 24-bit Morton index was a fifth of a
/// simple frame's time).
struct SecondDimensionBytes {
    std::uint32_t table[8][256] = {};
    constexpr SecondDimensionBytes() {
        for (int k = 0; k < 8; ++k)
            for (int b = 0; b < 256; ++b) {
                std::uint32_t v = 0;
                for (int i = 0; i < 8; ++i)
                    if (b & (1 << i)) v ^= kSecondDimension.columns[8 * k + i];
                table[k][b] = v;
            }
    }
};
inline constexpr SecondDimensionBytes kSecondDimensionBytes{};

/// The same table with every entry's bits reversed (a xor of reversed columns is the reversed xor).
struct ReversedSecondDimensionBytes {
    std::uint32_t table[8][256] = {};
    constexpr ReversedSecondDimensionBytes() {
        for (int k = 0; k < 8; ++k)
            for (int b = 0; b < 256; ++b) table[k][b] = reverseBits32(kSecondDimensionBytes.table[k][b]);
    }
};
inline constexpr ReversedSecondDimensionBytes kReversedSecondDimensionBytes{};

/// The xor of the table entries that the bytes of \p index select (the high four only when set).
constexpr std::uint32_t byTable(const std::uint32_t (&t)[8][256], std::uint64_t index) {
    std::uint32_t v = t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^ t[3][(index >> 24) & 0xffu];
    if (index >> 32) v ^= t[4][(index >> 32) & 0xffu] ^ t[5][(index >> 40) & 0xffu] ^ t[6][(index >> 48) & 0xffu] ^ t[7][index >> 56];
    return v;
}

/// The unscrambled 32-bit Sobol value of point \p index in dimension 0 or 1. Dimension 0 is the
/// reversed index: its bits past the 32nd would land below 2^-32.
constexpr std::uint32_t value(std::uint64_t index, int dimension) {
    return dimension == 0 ? reverseBits32(std::uint32_t(index)) : byTable(kSecondDimensionBytes.table, index);
}
/// reverseBits32(value(index, dimension)), without reversing twice: dimension 0's value is the
/// reversed index.
constexpr std::uint32_t reversedValue(std::uint64_t index, int dimension) {
    return dimension == 0 ? std::uint32_t(index) : byTable(kReversedSecondDimensionBytes.table, index);
}

/// owenScramble of a value given bit-reversed (the scramble works on the reversed bits).
constexpr std::uint32_t owenScrambleReversed(std::uint32_t v, std::uint32_t seed) {
    v ^= v * 0x3d20adeau;
    v += seed;
    v *= (seed >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return reverseBits32(v);
}
/// Hash-based Owen scrambling (Burley 2020's nested uniform scramble, pbrt-v4's FastOwenScrambler):
/// each bit flipped by a hash of the bits above it.
constexpr std::uint32_t owenScramble(std::uint32_t v, std::uint32_t seed) { return owenScrambleReversed(reverseBits32(v), seed); }

/// owenScramble(value(index, dimension), seed), the Sobol value scrambled.
constexpr std::uint32_t scrambledValue(std::uint64_t index, int dimension, std::uint32_t seed) {
    return owenScrambleReversed(reversedValue(index, dimension), seed);
}
static_assert(scrambledValue(0x9e3779b97f4a7c15ull, 0, 0x2545f491u) == owenScramble(value(0x9e3779b97f4a7c15ull, 0), 0x2545f491u) &&
                  scrambledValue(0x9e3779b97f4a7c15ull, 1, 0x2545f491u) == owenScramble(value(0x9e3779b97f4a7c15ull, 1), 0x2545f491u),
              "the scramble of reversed values is the scramble of the values");

/// A 32-bit value as a float of [0, 1).
inline float toUnit(std::uint32_t v) { return std::min(float(v) * 0x1p-32f, 0x1.fffffep-1f); }

/// Interleaves the low 32 bits of x and y (x in the even bits).
constexpr std::uint64_t encodeMorton2(std::uint32_t x, std::uint32_t y) {
    const auto spread = [](std::uint64_t v) {
        v &= 0xffffffffull;
        v = (v | (v << 16)) & 0x0000ffff0000ffffull;
        v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
        v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
        v = (v | (v << 2)) & 0x3333333333333333ull;
        v = (v | (v << 1)) & 0x5555555555555555ull;
        return v;
    };
    return spread(x) | (spread(y) << 1);
}

}  // namespace sobol

/// The numbers of one pixel sample at a time (see the file comment). A value type: each lane of a
/// packet has its own. startPixelSample() begins a sample at dimension 0.
class Sampler {
public:
    /// For frames of \p width x \p height pixels of at most \p samplesPerPixel samples; \p frameKey
    /// decorrelates frames (0 for the same noise every frame).
    Sampler(scene::SamplerKind kind, int samplesPerPixel, int width, int height, std::uint64_t seed, std::uint64_t frameKey)
        : kind_(kind), seed_(seed), frameKey_(frameKey), width_(std::uint64_t(width)) {
        const auto log2Ceil = [](std::uint64_t v) {
            int l = 0;
            while ((std::uint64_t(1) << l) < v) ++l;
            return l;
        };
        log2Spp_ = log2Ceil(std::uint64_t(std::max(1, samplesPerPixel)));
        const int log2Resolution = log2Ceil(std::uint64_t(std::max({1, width, height})));
        base4Digits_ = log2Resolution + (log2Spp_ + 1) / 2;
        scrambleSeed_ = mix64(seed ^ mix64(frameKey ^ 0x5a0b01u));
    }

    scene::SamplerKind kind() const { return kind_; }

    /// Begins sample \p sample of pixel (x, y), at dimension 0.
    void startPixelSample(int x, int y, int sample) {
        dimension_ = 0;
        sample_ = std::uint32_t(sample);
        const std::uint64_t pixel = std::uint64_t(y) * width_ + std::uint64_t(x);
        if (kind_ == scene::SamplerKind::Independent) {
            if (pixel != pixel_) rotation_ = Rng(seed_, frameKey_, pixel, 0xffffffffull).uniform2();
            rng_ = Rng(seed_, frameKey_, pixel, std::uint64_t(sample));
        } else {
            mortonIndex_ = (sobol::encodeMorton2(std::uint32_t(x), std::uint32_t(y)) << log2Spp_) | std::uint64_t(sample);
            if (pixel != pixel_) cached_[0] = cached_[1] = 0;
        }
        pixel_ = pixel;
    }
    /// Moves to dimension \p d (a dims:: position). The independent sampler's stream is sequential and
    /// ignores it.
    void seek(int d) { dimension_ = d; }
    int dimension() const { return dimension_; }

    float get1D() {
        if (kind_ == scene::SamplerKind::Independent) return rng_.uniform();
        std::uint64_t hash;
        const std::uint64_t index = sampleIndex(hash);
        ++dimension_;
        return sobol::toUnit(sobol::scrambledValue(index, 0, std::uint32_t(hash)));
    }
    glm::vec2 get2D() {
        if (kind_ == scene::SamplerKind::Independent) return rng_.uniform2();
        std::uint64_t hash;
        const std::uint64_t index = sampleIndex(hash);
        dimension_ += 2;
        return {sobol::toUnit(sobol::scrambledValue(index, 0, std::uint32_t(hash))), sobol::toUnit(sobol::scrambledValue(index, 1, std::uint32_t(hash >> 32)))};
    }
    /// The film offset's numbers (dimensions 0-1).
    glm::vec2 getPixel2D() {
        if (kind_ == scene::SamplerKind::Independent) return r2(sample_, rotation_);
        seek(dims::kPixel);
        return get2D();
    }
    /// The film offset, time and lens numbers, in dimension order (0-4); the independent sampler takes
    /// the time and lens from a stream of their own, so that its path stream stays the earlier one.
    CameraSample getCameraSample() {
        CameraSample c;
        c.film = getPixel2D();
        if (kind_ == scene::SamplerKind::Independent) {
            Rng camera(seed_, frameKey_ ^ 0x63616d6572616c65ull, pixel_, std::uint64_t(sample_));
            c.time = camera.uniform();
            c.lens = camera.uniform2();
        } else {
            seek(dims::kTime);
            c.time = get1D();
            c.lens = get2D();
        }
        return c;
    }

private:
    /// The Sobol index of the current sample in the current dimension: the Morton index with its base-4
    /// digits permuted by a hash of the digits above them and the dimension, so that neighbouring pixels'
    /// samples come from different parts of the sequence (pbrt-v4's ZSobolSampler::GetSampleIndex).
    /// The digits above the sample number's depend only on the pixel and the dimension: they are worked
    /// out once per pixel and dimension (the first kCachedDimensions), and a sample permutes only its
    /// own few digits (the hashes were most of the sampler's time). \p scramble is set to the
    /// dimension's scrambling hash.
    std::uint64_t sampleIndex(std::uint64_t& scramble) {
        const std::uint64_t dimensionSalt = 0x55555555ull * std::uint64_t(std::uint32_t(dimension_));
        const int oddPower = log2Spp_ & 1;
        // Digit i sits at bit 2i - oddPower; those at or above log2Spp_ are the pixel's
        const int firstPixelDigit = (log2Spp_ + oddPower) / 2;
        std::uint64_t index = 0;
        if (dimension_ >= 0 && dimension_ < kCachedDimensions) {
            const std::uint64_t bit = std::uint64_t(1) << (dimension_ & 63);
            std::uint64_t& word = cached_[dimension_ >> 6];
            if (!(word & bit)) {
                pixelIndex_[dimension_] = permutedDigits(firstPixelDigit, base4Digits_, dimensionSalt);
                scramble_[dimension_] = mix64(scrambleSeed_ ^ std::uint64_t(dimension_));
                word |= bit;
            }
            index = pixelIndex_[dimension_];
            scramble = scramble_[dimension_];
        } else {
            index = permutedDigits(firstPixelDigit, base4Digits_, dimensionSalt);
            scramble = mix64(scrambleSeed_ ^ std::uint64_t(dimension_));
        }
        index |= permutedDigits(oddPower, firstPixelDigit, dimensionSalt);
        if (oddPower) index |= (mortonIndex_ & 1u) ^ (splitMix64Finalize((mortonIndex_ >> 1) ^ dimensionSalt) & 1u);
        return index;  // all 64 bits (frames of 2^64 samples)
    }
    /// The Morton index's base-4 digits [first, end), each permuted by the hash of the digits above it.
    std::uint64_t permutedDigits(int first, int end, std::uint64_t dimensionSalt) const {
        static constexpr std::uint8_t kPermutations[24][4] = {
            {0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}, {0, 2, 3, 1}, {0, 3, 2, 1}, {0, 3, 1, 2}, {1, 0, 2, 3}, {1, 0, 3, 2},
            {1, 2, 0, 3}, {1, 2, 3, 0}, {1, 3, 2, 0}, {1, 3, 0, 2}, {2, 1, 0, 3}, {2, 1, 3, 0}, {2, 0, 1, 3}, {2, 0, 3, 1},
            {2, 3, 0, 1}, {2, 3, 1, 0}, {3, 1, 2, 0}, {3, 1, 0, 2}, {3, 2, 1, 0}, {3, 2, 0, 1}, {3, 0, 2, 1}, {3, 0, 1, 2}};
        const int oddPower = log2Spp_ & 1;
        std::uint64_t index = 0;
        for (int i = end - 1; i >= first; --i) {
            const int shift = 2 * i - oddPower;
            const std::uint64_t digit = (mortonIndex_ >> shift) & 3u;
            const std::uint64_t higher = mortonIndex_ >> (shift + 2);
            const std::uint64_t p = (splitMix64Finalize(higher ^ dimensionSalt) >> 24) % 24;
            index |= std::uint64_t(kPermutations[p][digit]) << shift;
        }
        return index;
    }

    static constexpr int kCachedDimensions = 128;
    scene::SamplerKind kind_;
    std::uint64_t seed_, frameKey_, width_;
    std::uint64_t scrambleSeed_ = 0;
    int log2Spp_ = 0, base4Digits_ = 0;
    int dimension_ = 0;
    std::uint32_t sample_ = 0;
    std::uint64_t pixel_ = ~std::uint64_t(0);
    std::uint64_t mortonIndex_ = 0;
    Rng rng_{0, 0, 0, 0};
    glm::vec2 rotation_{0};
    std::uint64_t cached_[2] = {0, 0};  ///< which dimensions' pixel digits pixelIndex_ holds
    std::uint64_t pixelIndex_[kCachedDimensions];
    std::uint64_t scramble_[kCachedDimensions];
};

}  // namespace keyray::render
