#include <keyray/render/denoise.hpp>

#include <keyray/core/error.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::render {

DenoiseFrame denoiseFrame(const Film& film) {
    DenoiseFrame frame;
    frame.resize(film.width(), film.height());
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(frame.width) + std::size_t(x);
            const Pixel& p = film.at(x, y);
            frame.color[i] = p.meanRadiance();
            frame.variance[i] = film.meanVariance(x, y);
            frame.albedo[i] = p.meanAlbedo();
            frame.normal[i] = p.meanNormal();
            frame.depth[i] = p.coverage > 0 ? p.meanDepth() : Film::kMissDepth;
        }
    return frame;
}

namespace {

/// Non-local means with feature buffers (see denoise.hpp).
class NlmDenoiser final : public Denoiser {
public:
    explicit NlmDenoiser(const NlmSettings& settings) : s_(settings) {}
    std::string name() const override { return "nlm"; }
    std::vector<glm::vec3> denoise(const std::vector<const DenoiseFrame*>& frames, std::size_t center) const override;

private:
    NlmSettings s_;
};

/// Rows per band: the image is cut into bands of this many rows whatever the thread count, and every
/// pixel's sums are made in the same order, so the result never depends on the threads.
constexpr int kBand = 16;

/// The variance smoothed over 3 x 3 pixels: a 16-sample variance is itself too noisy to normalise by.
std::vector<glm::vec3> smoothedVariance(const DenoiseFrame& f) {
    std::vector<glm::vec3> out(f.variance.size());
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            glm::vec3 sum(0);
            int count = 0;
            for (int j = std::max(0, y - 1); j <= std::min(f.height - 1, y + 1); ++j)
                for (int i = std::max(0, x - 1); i <= std::min(f.width - 1, x + 1); ++i, ++count)
                    sum += f.variance[std::size_t(j) * std::size_t(f.width) + std::size_t(i)];
            out[std::size_t(y) * std::size_t(f.width) + std::size_t(x)] = sum / float(count);
        }
    return out;
}

/// The inverse feature tolerances of each pixel of \p f: 1 / max(sigma^2, kf^2 |gradient|^2), per feature
/// (albedo, normal, relative depth), the gradient the largest squared difference to a 4-neighbour.
/// Rousselle et al. 2013 normalise by the gradient so that a pixel on an edge, whose features are a mix
/// of both sides, still finds neighbours; inside a region the fixed sigma keeps edges sharp.
std::vector<glm::vec3> featureTolerances(const DenoiseFrame& f, const NlmSettings& s) {
    constexpr float kf2 = 0.6f * 0.6f;
    std::vector<glm::vec3> out(f.albedo.size());
    const auto relativeDepth = [&](std::size_t i, std::size_t j) {
        const bool hitI = f.depth[i] < Film::kMissDepth, hitJ = f.depth[j] < Film::kMissDepth;
        if (!hitI || !hitJ) return 0.0f;
        const float dz = (f.depth[i] - f.depth[j]) / std::max(f.depth[i], 1e-6f);
        return dz * dz;
    };
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(f.width) + std::size_t(x);
            glm::vec3 gradient(0);
            const int neighbours[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto& n : neighbours) {
                if (n[0] < 0 || n[1] < 0 || n[0] >= f.width || n[1] >= f.height) continue;
                const std::size_t j = std::size_t(n[1]) * std::size_t(f.width) + std::size_t(n[0]);
                const glm::vec3 da = f.albedo[i] - f.albedo[j], dn = f.normal[i] - f.normal[j];
                gradient = glm::max(gradient, glm::vec3(glm::dot(da, da), glm::dot(dn, dn), relativeDepth(i, j)));
            }
            out[i] = 1.0f / glm::max(glm::vec3(s.albedoSigma * s.albedoSigma, s.normalSigma * s.normalSigma, s.depthSigma * s.depthSigma),
                                     kf2 * gradient);
        }
    return out;
}

std::vector<glm::vec3> NlmDenoiser::denoise(const std::vector<const DenoiseFrame*>& frames, std::size_t center) const {
    const DenoiseFrame& c = *frames.at(center);
    const int width = c.width, height = c.height, r = s_.radius, p = s_.patchRadius;
    for (const DenoiseFrame* f : frames)
        if (f->width != width || f->height != height)
            throw Error(ErrorKind::Data, "denoise: the frames differ in size (" + std::to_string(f->width) + "x" + std::to_string(f->height) +
                                             " and " + std::to_string(width) + "x" + std::to_string(height) + ")");
    std::vector<std::vector<glm::vec3>> variances;
    for (const DenoiseFrame* f : frames) variances.push_back(smoothedVariance(*f));
    const std::vector<glm::vec3>& vc = variances[center];
    const auto index = [&](int x, int y) { return std::size_t(y) * std::size_t(width) + std::size_t(x); };
    const float k2 = s_.k * s_.k;
    const std::vector<glm::vec3> tolerance = featureTolerances(c, s_);

    std::vector<glm::vec3> out(std::size_t(width) * std::size_t(height));
    const int bands = (height + kBand - 1) / kBand;
    tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& range) {
        for (int band = range.begin(); band != range.end(); ++band) {
            const int y0 = band * kBand, y1 = std::min(height, y0 + kBand);
            const int r0 = std::max(0, y0 - p), r1 = std::min(height, y1 + p);  // rows the patches reach
            const std::size_t rows = std::size_t(r1 - r0), w = std::size_t(width);
            std::vector<float> distance(rows * w), valid(rows * w), rowSum(rows * w), rowCount(rows * w);
            std::vector<float> weightSum(std::size_t(y1 - y0) * w, 0);
            std::vector<glm::vec3> colourSum(std::size_t(y1 - y0) * w, glm::vec3(0));
            for (std::size_t fi = 0; fi < frames.size(); ++fi) {
                const DenoiseFrame& f = *frames[fi];
                const std::vector<glm::vec3>& vf = variances[fi];
                for (int dy = -r; dy <= r; ++dy)
                    for (int dx = -r; dx <= r; ++dx) {
                        // Each pixel's colour distance to the pixel at the offset (Rousselle et al. 2012),
                        // normalised by var_p + min(var_p, var_q) rather than var_p + var_q: a firefly's
                        // large variance then lets it take in its neighbours, but never lets its
                        // neighbours take it in (with var_q, the showcase's fireflies spread into
                        // blotches: relMSE 0.023 against 0.0034)
                        for (int y = r0; y < r1; ++y)
                            for (int x = 0; x < width; ++x) {
                                const std::size_t o = std::size_t(y - r0) * w + std::size_t(x);
                                const int qx = x + dx, qy = y + dy;
                                if (qx < 0 || qy < 0 || qx >= width || qy >= height) {
                                    distance[o] = valid[o] = 0;
                                    continue;
                                }
                                const std::size_t i = index(x, y), j = index(qx, qy);
                                const glm::vec3 diff = c.color[i] - f.color[j];
                                const glm::vec3 vp = vc[i], vq = vf[j];
                                const glm::vec3 d = (diff * diff - (vp + glm::min(vp, vq))) / (glm::vec3(1e-10f) + k2 * (vp + glm::min(vp, vq)));
                                distance[o] = (d.x + d.y + d.z) / 3;
                                valid[o] = 1;
                            }
                        // Summed over the patch, horizontally then vertically, each sum in a fixed order
                        for (std::size_t row = 0; row < rows; ++row)
                            for (int x = 0; x < width; ++x) {
                                float sum = 0, count = 0;
                                for (int i = std::max(0, x - p); i <= std::min(width - 1, x + p); ++i) {
                                    sum += distance[row * w + std::size_t(i)];
                                    count += valid[row * w + std::size_t(i)];
                                }
                                rowSum[row * w + std::size_t(x)] = sum;
                                rowCount[row * w + std::size_t(x)] = count;
                            }
                        for (int y = y0; y < y1; ++y)
                            for (int x = 0; x < width; ++x) {
                                const int qx = x + dx, qy = y + dy;
                                if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
                                float sum = 0, count = 0;
                                for (int j = std::max(r0, y - p); j <= std::min(r1 - 1, y + p); ++j) {
                                    sum += rowSum[std::size_t(j - r0) * w + std::size_t(x)];
                                    count += rowCount[std::size_t(j - r0) * w + std::size_t(x)];
                                }
                                const float colourWeight = std::exp(-std::max(0.0f, sum / count));
                                // The feature weight, pixel to pixel (Rousselle et al. 2013)
                                const std::size_t i = index(x, y), j = index(qx, qy);
                                const bool hitP = c.depth[i] < Film::kMissDepth, hitQ = f.depth[j] < Film::kMissDepth;
                                if (hitP != hitQ) continue;
                                const glm::vec3 da = c.albedo[i] - f.albedo[j], dn = c.normal[i] - f.normal[j];
                                const glm::vec3 inverse = tolerance[i];
                                float featureDistance = glm::dot(da, da) * inverse.x + glm::dot(dn, dn) * inverse.y;
                                if (hitP) {
                                    const float dz = (c.depth[i] - f.depth[j]) / std::max(c.depth[i], 1e-6f);
                                    featureDistance += dz * dz * inverse.z;
                                }
                                const float weight = std::min(colourWeight, std::exp(-featureDistance));
                                const std::size_t o = std::size_t(y - y0) * w + std::size_t(x);
                                weightSum[o] += weight;
                                colourSum[o] += weight * f.color[j];
                            }
                    }
            }
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < width; ++x) {
                    const std::size_t o = std::size_t(y - y0) * w + std::size_t(x);
                    out[index(x, y)] = weightSum[o] > 0 ? colourSum[o] / weightSum[o] : c.color[index(x, y)];
                }
        }
    });
    return out;
}

}  // namespace

std::vector<std::string> denoiserBackends() { return {"nlm"}; }

std::unique_ptr<Denoiser> makeDenoiser(const std::string& name, const NlmSettings& settings) {
    if (name == "nlm") return std::make_unique<NlmDenoiser>(settings);
    throw Error(ErrorKind::Usage, "unknown denoiser '" + name + "' (keyray has: nlm)");
}

}  // namespace keyray::render
