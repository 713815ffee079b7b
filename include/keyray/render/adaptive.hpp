#pragma once
/// \file
/// Adaptive sampling (`render.noise_threshold`, `render.min_spp`): the frame is rendered in passes up to
/// fixed sample counts (checkpoints), and after each pass a pixel stops once its estimated error and
/// that of every pixel around it (3 x 3) is below the threshold. The error is Cycles': from two
/// interleaved half buffers (the odd- and even-numbered samples),
/// |sum_even - sum_odd|_1 / n / (0.0001 + sqrt(|mean|_1)): the difference of the halves relative to the
/// square root of the pixel's mean (Cycles' kernel/film/adaptive_sampling.h). The decisions depend only on the film's sums at the checkpoints, so the frame is the
/// same for any thread count.

#include <keyray/render/film.hpp>

#include <cstdint>
#include <vector>

namespace keyray::render {

/// The minimum sample count when `render.min_spp` is 0 (automatic): spp / 16, at least 16 (at most spp).
int automaticMinSpp(int spp);

/// The sample counts at which the passes end, the last one spp: {spp} when adaptive sampling is off
/// (threshold 0); else the minimum (rounded up to an even count), then steps of an eighth of the count
/// so far in multiples of 4 (at least 4), up to spp.
std::vector<int> adaptiveCheckpoints(int spp, double threshold, int minSpp);

/// Cycles' error estimate of one pixel from its sums (0 without samples).
double pixelError(const Pixel& pixel);

/// After a pass: \p active pixels (one byte per pixel, row-major) whose error and every 3 x 3
/// neighbour's (stopped ones count as converged) are below \p threshold stop; stopped pixels stay so.
/// Returns how many remain active.
std::size_t updateActivePixels(const Film& film, double threshold, std::vector<std::uint8_t>& active);

}  // namespace keyray::render
