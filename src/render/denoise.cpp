#include <keyray/render/denoise.hpp>

#include <keyray/core/error.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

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
constexpr float kInfinity = std::numeric_limits<float>::infinity();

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

/// A frame's buffers as planes of floats (one per channel), so that the loops over a row vectorise.
struct Planes {
    std::vector<float> color[3], variance[3], albedo[3], normal[3], depth, hit;
    Planes(const DenoiseFrame& f, const std::vector<glm::vec3>& smoothedVariance) {
        const std::size_t n = f.color.size();
        for (int c = 0; c < 3; ++c) {
            for (auto* plane : {&color[c], &variance[c], &albedo[c], &normal[c]}) plane->resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                color[c][i] = f.color[i][c];
                variance[c][i] = smoothedVariance[i][c];
                albedo[c][i] = f.albedo[i][c];
                normal[c][i] = f.normal[i][c];
            }
        }
        depth = f.depth;
        hit.resize(n);
        for (std::size_t i = 0; i < n; ++i) hit[i] = f.depth[i] < Film::kMissDepth ? 1.0f : 0.0f;
    }
};

/// One row's colour distances d[x] (and v[x] = 1) for the pixels x in [xlo, xhi) of the centre frame
/// at \p ip + x and their partners at \p iq + x (see the call).
void distanceRow(const Planes& pc, const Planes& pf, std::size_t ip, std::size_t iq, int xlo, int xhi, float k2, float* __restrict d,
                 float* __restrict v) {
    const float *__restrict pr = pc.color[0].data() + ip, *__restrict pg = pc.color[1].data() + ip, *__restrict pb = pc.color[2].data() + ip;
    const float *__restrict qr = pf.color[0].data() + iq, *__restrict qg = pf.color[1].data() + iq, *__restrict qb = pf.color[2].data() + iq;
    const float *__restrict vpr = pc.variance[0].data() + ip, *__restrict vpg = pc.variance[1].data() + ip, *__restrict vpb = pc.variance[2].data() + ip;
    const float *__restrict vqr = pf.variance[0].data() + iq, *__restrict vqg = pf.variance[1].data() + iq, *__restrict vqb = pf.variance[2].data() + iq;
    const auto channel = [k2](float cp, float cq, float vp, float vq) {
        const float diff = cp - cq, m = vp + std::min(vp, vq);
        return (diff * diff - m) / (1e-10f + k2 * m);
    };
    for (int x = xlo; x < xhi; ++x) {
        d[x] = (channel(pr[x], qr[x], vpr[x], vqr[x]) + channel(pg[x], qg[x], vpg[x], vqg[x]) + channel(pb[x], qb[x], vpb[x], vqb[x])) / 3;
        v[x] = 1;
    }
}

/// One row's weights, for the pixels x in [xlo, xhi) (centre pixel ip + x, partner iq + x), from their
/// patch sums: the smaller of the colour and feature weights (Rousselle et al. 2013), exp of the larger
/// distance, and zero between a hit and a miss; added to the row's sums.
void weightRow(const Planes& pc, const Planes& pf, const std::vector<float> (&inverse)[3], std::size_t ip, std::size_t iq, int xlo, int xhi,
               const float* __restrict patchSum, const float* __restrict patchCount, float* __restrict exponent, float* __restrict weight,
               float* __restrict weightSum, float* __restrict sumR, float* __restrict sumG, float* __restrict sumB) {
    const float* __restrict ap[3] = {pc.albedo[0].data() + ip, pc.albedo[1].data() + ip, pc.albedo[2].data() + ip};
    const float* __restrict aq[3] = {pf.albedo[0].data() + iq, pf.albedo[1].data() + iq, pf.albedo[2].data() + iq};
    const float* __restrict np[3] = {pc.normal[0].data() + ip, pc.normal[1].data() + ip, pc.normal[2].data() + ip};
    const float* __restrict nq[3] = {pf.normal[0].data() + iq, pf.normal[1].data() + iq, pf.normal[2].data() + iq};
    const float* __restrict zp = pc.depth.data() + ip;
    const float* __restrict zq = pf.depth.data() + iq;
    const float* __restrict hp = pc.hit.data() + ip;
    const float* __restrict hq = pf.hit.data() + iq;
    const float* __restrict ia = inverse[0].data() + ip;
    const float* __restrict in = inverse[1].data() + ip;
    const float* __restrict iz = inverse[2].data() + ip;
    for (int x = xlo; x < xhi; ++x) {
        const float a0 = ap[0][x] - aq[0][x], a1 = ap[1][x] - aq[1][x], a2 = ap[2][x] - aq[2][x];
        const float n0 = np[0][x] - nq[0][x], n1 = np[1][x] - nq[1][x], n2 = np[2][x] - nq[2][x];
        const float da = a0 * a0 + a1 * a1 + a2 * a2, dn = n0 * n0 + n1 * n1 + n2 * n2;
        const float dz = (zp[x] - zq[x]) / std::max(zp[x], 1e-6f);
        const float featureDistance = da * ia[x] + dn * in[x] + hp[x] * (dz * dz * iz[x]);
        const float mixed = hp[x] != hq[x] ? kInfinity : 0.0f;
        exponent[x] = std::max(std::max(0.0f, patchSum[x] / patchCount[x]), std::max(featureDistance, mixed));
    }
    for (int x = xlo; x < xhi; ++x) weight[x] = std::exp(-exponent[x]);
    const float* __restrict cq[3] = {pf.color[0].data() + iq, pf.color[1].data() + iq, pf.color[2].data() + iq};
    for (int x = xlo; x < xhi; ++x) {
        weightSum[x] += weight[x];
        sumR[x] += weight[x] * cq[0][x];
        sumG[x] += weight[x] * cq[1][x];
        sumB[x] += weight[x] * cq[2][x];
    }
}

std::vector<glm::vec3> NlmDenoiser::denoise(const std::vector<const DenoiseFrame*>& frames, std::size_t center) const {
    const DenoiseFrame& c = *frames.at(center);
    const int width = c.width, height = c.height, r = s_.radius, p = s_.patchRadius;
    for (const DenoiseFrame* f : frames)
        if (f->width != width || f->height != height)
            throw Error(ErrorKind::Data, "denoise: the frames differ in size (" + std::to_string(f->width) + "x" + std::to_string(f->height) +
                                             " and " + std::to_string(width) + "x" + std::to_string(height) + ")");
    std::vector<Planes> planes;
    planes.reserve(frames.size());
    for (const DenoiseFrame* f : frames) planes.emplace_back(*f, smoothedVariance(*f));
    const Planes& pc = planes[center];
    const float k2 = s_.k * s_.k;
    const std::vector<glm::vec3> tolerance = featureTolerances(c, s_);
    std::vector<float> inverse[3];
    for (int t = 0; t < 3; ++t) {
        inverse[t].resize(tolerance.size());
        for (std::size_t i = 0; i < tolerance.size(); ++i) inverse[t][i] = tolerance[i][t];
    }

    std::vector<glm::vec3> out(std::size_t(width) * std::size_t(height));
    const int bands = (height + kBand - 1) / kBand;
    tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& range) {
        const std::size_t w = std::size_t(width), padded = w + 2 * std::size_t(p);
        // Per row of a band: the colour distances and their validity with p zeros either side, their
        // horizontal patch sums; per pixel: the weight's exponent and the sums
        std::vector<float> distance, valid, rowSum, rowCount, patchSum(w), patchCount(w), exponent(w), weight(w);
        for (int band = range.begin(); band != range.end(); ++band) {
            const int y0 = band * kBand, y1 = std::min(height, y0 + kBand);
            const int r0 = std::max(0, y0 - p), r1 = std::min(height, y1 + p);  // rows the patches reach
            const std::size_t rows = std::size_t(r1 - r0);
            distance.assign(rows * padded, 0);
            valid.assign(rows * padded, 0);
            rowSum.assign(rows * w, 0);
            rowCount.assign(rows * w, 0);
            std::vector<float> weightSum(std::size_t(y1 - y0) * w, 0);
            std::vector<float> colourSum[3];
            for (auto& sum : colourSum) sum.assign(std::size_t(y1 - y0) * w, 0);
            for (std::size_t fi = 0; fi < frames.size(); ++fi) {
                const Planes& pf = planes[fi];
                for (int dy = -r; dy <= r; ++dy)
                    for (int dx = -r; dx <= r; ++dx) {
                        // The pixels x whose partner x + dx is inside the image
                        const int xlo = std::max(0, -dx), xhi = std::min(width, width - dx);
                        if (xlo >= xhi) continue;
                        // Each pixel's colour distance to the pixel at the offset (Rousselle et al. 2012),
                        // normalised by var_p + min(var_p, var_q) rather than var_p + var_q: a firefly's
                        // large variance then lets it take in its neighbours, but never lets its
                        // neighbours take it in (with var_q, the showcase's fireflies spread into
                        // blotches: relMSE 0.023 against 0.0034). Zero, and not valid, where the
                        // partner is outside the image
                        for (int y = r0; y < r1; ++y) {
                            float* d = &distance[std::size_t(y - r0) * padded + std::size_t(p)];
                            float* v = &valid[std::size_t(y - r0) * padded + std::size_t(p)];
                            const int qy = y + dy;
                            if (qy < 0 || qy >= height) {
                                std::fill(d, d + w, 0.0f);
                                std::fill(v, v + w, 0.0f);
                                continue;
                            }
                            std::fill(d, d + xlo, 0.0f);
                            std::fill(v, v + xlo, 0.0f);
                            std::fill(d + xhi, d + w, 0.0f);
                            std::fill(v + xhi, v + w, 0.0f);
                            const std::size_t ip = std::size_t(y) * w, iq = std::size_t(qy) * w + std::size_t(dx);
                            distanceRow(pc, pf, ip, iq, xlo, xhi, k2, d, v);
                        }
                        // Summed over the patch, horizontally then vertically, each sum in a fixed order
                        // (the zeros either side add nothing)
                        std::fill(rowSum.begin(), rowSum.end(), 0.0f);
                        std::fill(rowCount.begin(), rowCount.end(), 0.0f);
                        for (std::size_t row = 0; row < rows; ++row) {
                            float* sum = &rowSum[row * w];
                            float* count = &rowCount[row * w];
                            for (int t = 0; t <= 2 * p; ++t) {
                                const float* d = &distance[row * padded + std::size_t(t)];
                                const float* v = &valid[row * padded + std::size_t(t)];
                                for (std::size_t x = 0; x < w; ++x) {
                                    sum[x] += d[x];
                                    count[x] += v[x];
                                }
                            }
                        }
                        for (int y = y0; y < y1; ++y) {
                            const int qy = y + dy;
                            if (qy < 0 || qy >= height) continue;
                            const std::size_t ip = std::size_t(y) * w, iq = std::size_t(qy) * w + std::size_t(dx);
                            const int j0 = std::max(r0, y - p), j1 = std::min(r1 - 1, y + p);
                            std::fill(patchSum.begin(), patchSum.end(), 0.0f);
                            std::fill(patchCount.begin(), patchCount.end(), 0.0f);
                            for (int j = j0; j <= j1; ++j) {
                                const float* sum = &rowSum[std::size_t(j - r0) * w];
                                const float* count = &rowCount[std::size_t(j - r0) * w];
                                for (int x = xlo; x < xhi; ++x) {
                                    patchSum[std::size_t(x)] += sum[x];
                                    patchCount[std::size_t(x)] += count[x];
                                }
                            }
                            const std::size_t o = std::size_t(y - y0) * w;
                            weightRow(pc, pf, inverse, ip, iq, xlo, xhi, patchSum.data(), patchCount.data(), exponent.data(), weight.data(),
                                      &weightSum[o], &colourSum[0][o], &colourSum[1][o], &colourSum[2][o]);
                        }
                    }
            }
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < width; ++x) {
                    const std::size_t o = std::size_t(y - y0) * w + std::size_t(x), i = std::size_t(y) * w + std::size_t(x);
                    out[i] = weightSum[o] > 0 ? glm::vec3(colourSum[0][o], colourSum[1][o], colourSum[2][o]) / weightSum[o] : c.color[i];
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
