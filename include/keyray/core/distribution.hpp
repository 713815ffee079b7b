#pragma once
/// \file
/// Piecewise-constant distributions on [0, 1) and [0, 1)^2, built from non-negative function values:
/// sampling proportional to the function and the density of any point, which agree exactly (the
/// sampling tests check one against the other). Generic: environment maps use the 2-D one over their
/// texels; anything with a tabulated importance (a light tree's leaves) can use them too.

#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace keyray {

/// A piecewise-constant density on [0, 1) with one cell per function value. Values that are not finite
/// or are negative count as 0; when every value is 0 the distribution is uniform.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(const float* f, std::size_t n) : func_(f, f + n), cdf_(n + 1, 0.0f) {
        // The running sum in double: a row of 8192 cells keeps its small cells' share
        double sum = 0;
        std::vector<double> running(n + 1, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            if (!(func_[i] > 0) || !std::isfinite(func_[i])) func_[i] = 0;
            sum += double(func_[i]);
            running[i + 1] = sum;
        }
        integral_ = float(sum / double(n));
        if (!(sum > 0)) {
            std::fill(func_.begin(), func_.end(), 1.0f);
            for (std::size_t i = 0; i <= n; ++i) running[i] = double(i);
            sum = double(n);
            uniform_ = true;
        }
        for (std::size_t i = 0; i <= n; ++i) cdf_[i] = float(running[i] / sum);
        cdf_[n] = 1;
        norm_ = float(double(n) / sum);
    }

    std::size_t size() const { return func_.size(); }
    /// The mean of the function values (0 when they are all 0): its integral over [0, 1).
    float integral() const { return integral_; }
    /// True when every value was 0 and the distribution fell back to uniform.
    bool uniform() const { return uniform_; }
    /// The function value of cell \p i as used (0 for values refused).
    float value(std::size_t i) const { return uniform_ ? 0.0f : func_[i]; }

    /// A point of [0, 1) with density pdf(x), from u in [0, 1); \p cell receives its cell.
    float sample(float u, float& pdf, std::size_t& cell) const {
        // The last cdf entry <= u, skipping empty cells (equal cdf entries)
        const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
        cell = std::min(std::size_t(std::max<std::ptrdiff_t>(it - cdf_.begin() - 1, 0)), func_.size() - 1);
        const float lo = cdf_[cell], hi = cdf_[cell + 1];
        const float within = hi > lo ? std::clamp((u - lo) / (hi - lo), 0.0f, 1.0f) : 0.5f;
        pdf = func_[cell] * norm_;
        const float x = (float(cell) + within) / float(func_.size());
        return std::min(x, 0.99999994f);
    }
    /// The density at x in [0, 1).
    float pdf(float x) const { return func_[cellOf(x)] * norm_; }
    /// The density of cell \p i (constant over the cell).
    float cellPdf(std::size_t i) const { return func_[i] * norm_; }
    std::size_t cellOf(float x) const {
        const auto n = func_.size();
        return std::min(n - 1, std::size_t(std::max(0.0f, x) * float(n)));
    }

    /// Bytes held (the tables).
    std::size_t bytes() const { return (func_.capacity() + cdf_.capacity()) * sizeof(float); }

private:
    std::vector<float> func_;
    std::vector<float> cdf_;
    float integral_ = 0, norm_ = 1;
    bool uniform_ = false;
};

/// A piecewise-constant density on [0, 1)^2 over a grid of width x height cells given row by row
/// (f[y * width + x]): the marginal density of y (row sums) and each row's conditional density of x.
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const float* f, std::size_t width, std::size_t height) : width_(width), height_(height) {
        rows_.reserve(height);
        std::vector<float> marginal(height);
        for (std::size_t y = 0; y < height; ++y) {
            rows_.emplace_back(f + y * width, width);
            marginal[y] = rows_.back().integral();
        }
        marginal_ = Distribution1D(marginal.data(), height);
    }

    std::size_t width() const { return width_; }
    std::size_t height() const { return height_; }
    /// The mean of the function values: its integral over [0, 1)^2.
    float integral() const { return marginal_.integral(); }

    /// A point of [0, 1)^2 with density pdf(p), from u in [0, 1)^2.
    glm::vec2 sample(glm::vec2 u, float& pdf) const {
        float pdfY, pdfX;
        std::size_t row, column;
        const float y = marginal_.sample(u.y, pdfY, row);
        const float x = rows_[row].sample(u.x, pdfX, column);
        pdf = pdfX * pdfY;
        return {x, y};
    }
    /// The density at p in [0, 1)^2.
    float pdf(glm::vec2 p) const {
        const std::size_t row = marginal_.cellOf(p.y);
        return marginal_.cellPdf(row) * rows_[row].pdf(p.x);
    }

    /// Bytes held (the tables).
    std::size_t bytes() const {
        std::size_t total = marginal_.bytes();
        for (const Distribution1D& r : rows_) total += r.bytes();
        return total;
    }

private:
    std::size_t width_ = 0, height_ = 0;
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_;
};

}  // namespace keyray
