#include <keyray/render/adaptive.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::render {

int automaticMinSpp(int spp) { return std::min(spp, std::max(16, spp / 16)); }

std::vector<int> adaptiveCheckpoints(int spp, double threshold, int minSpp) {
    if (!(threshold > 0)) return {spp};
    int count = minSpp > 0 ? minSpp : automaticMinSpp(spp);
    count = std::min(spp, std::max(2, count + (count & 1)));  // the half buffers hold equal counts
    std::vector<int> ends{count};
    while (count < spp) {
        count = std::min(spp, count + std::max(4, count / 8 / 4 * 4));
        ends.push_back(count);
    }
    return ends;
}

double pixelError(const Pixel& pixel) {
    if (pixel.samples == 0) return 0;
    const double n = double(pixel.samples);
    const glm::dvec3 all = pixel.radianceSum(), odd = pixel.radianceOddSum();
    const glm::dvec3 difference = glm::abs(all - 2.0 * odd);  // the even samples' sum less the odd ones'
    const double mean = std::max(0.0, (all.x + all.y + all.z) / n);
    return (difference.x + difference.y + difference.z) / n / (0.0001 + std::sqrt(mean));
}

std::size_t updateActivePixels(const Film& film, double threshold, std::vector<std::uint8_t>& active) {
    const int w = film.width(), h = film.height();
    const auto index = [w](int x, int y) { return std::size_t(y) * std::size_t(w) + std::size_t(x); };
    std::vector<std::uint8_t> converged(active.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) converged[index(x, y)] = !active[index(x, y)] || pixelError(film.at(x, y)) < threshold;
    std::size_t remaining = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t& a = active[index(x, y)];
            if (!a) continue;
            bool all = true;
            for (int dy = -1; dy <= 1 && all; ++dy)
                for (int dx = -1; dx <= 1 && all; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < w && ny < h) all = converged[index(nx, ny)];
                }
            a = !all;
            remaining += a;
        }
    return remaining;
}

}  // namespace keyray::render
