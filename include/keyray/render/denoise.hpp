#pragma once
/// \file
/// Denoising the beauty pass with the first-hit features keyray already computes (albedo, normal,
/// depth) and a per-pixel variance estimate. One interface, `Denoiser`, with a backend name: keyray has
/// `nlm`, non-local means with feature buffers (Rousselle, Knaus and Zwicker, "Robust denoising using
/// feature and color information", 2013: the colour weight of Rousselle et al. 2012's variance-
/// normalised patch distance, and a cross-bilateral feature weight normalised by the feature's gradient,
/// the smaller of the two), the method
/// Cycles shipped before it adopted Intel Open Image Denoise. An OIDN backend would be a second class
/// behind the same interface where that library exists (Debian 12 has no package of it).
///
/// Animation: the neighbouring frames can take part (a temporal window, as Cycles' animation denoising
/// does): their pixels are candidates weighted by the same patch and feature distances, so a static
/// region averages over time as well as space and its noise no longer changes from frame to frame.

#include <keyray/render/film.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace keyray::render {

/// One frame's buffers for the denoiser, each width x height, row by row from the top.
struct DenoiseFrame {
    int width = 0, height = 0;
    std::vector<glm::vec3> color;     ///< the noisy mean radiance
    std::vector<glm::vec3> variance;  ///< the variance of that mean, per channel
    std::vector<glm::vec3> albedo, normal;
    std::vector<float> depth;  ///< camera depth; Film::kMissDepth where nothing was hit

    /// Sets the size and makes every buffer that many pixels.
    void resize(int w, int h) {
        width = w;
        height = h;
        const std::size_t n = std::size_t(w) * std::size_t(h);
        for (auto* buffer : {&color, &variance, &albedo, &normal}) buffer->resize(n);
        depth.resize(n);
    }
};

/// The film's mean radiance, its variance and its first-hit features.
DenoiseFrame denoiseFrame(const Film& film);

/// The parameters of the NL-means backend: the window and patch are Rousselle et al.'s and Cycles'; k
/// (0.45 in the paper) was chosen among 0.45, 0.7 and 0.9 on the two frames of docs/PERFORMANCE.md.
struct NlmSettings {
    int radius = 7;        ///< the search window, (2 radius + 1)^2 pixels in each frame
    int patchRadius = 3;   ///< the patches compared, (2 patchRadius + 1)^2 pixels
    float k = 0.7f;        ///< colour sensitivity: larger smooths more
    float albedoSigma = 0.05f, normalSigma = 0.3f;
    float depthSigma = 0.1f;  ///< relative to the pixel's depth
};

class Denoiser {
public:
    virtual ~Denoiser() = default;
    /// The backend's name (`nlm`), as `--denoiser` would take it.
    virtual std::string name() const = 0;
    /// The denoised colour of frames[center], width x height linear RGB. The other frames (its
    /// neighbours in time, the same size) only contribute pixels. Deterministic for any thread count.
    virtual std::vector<glm::vec3> denoise(const std::vector<const DenoiseFrame*>& frames, std::size_t center) const = 0;
};

/// The backends keyray has, in documentation order.
std::vector<std::string> denoiserBackends();
/// The backend named \p name. Throws keyray::Error (Usage) for an unknown one.
std::unique_ptr<Denoiser> makeDenoiser(const std::string& name, const NlmSettings& settings = {});

}  // namespace keyray::render
