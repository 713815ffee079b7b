#pragma once
/// \file
/// Line plots of channel components over frames, written as PNG with OpenImageIO.

#include <string>
#include <vector>

namespace keyray::io {

struct PlotRequest {
    std::string title;
    std::vector<std::string> components;     ///< one curve per component
    double firstFrame = 0, lastFrame = 1;
    std::vector<double> frames;              ///< sample positions
    std::vector<std::vector<double>> values; ///< per sample, one value per component
    std::vector<double> keyFrames;           ///< key positions, marked on every curve
    std::vector<std::vector<double>> keyValues;
    int width = 960, height = 540;
};

/// Draws \p request and writes it to \p path (PNG). Throws keyray::Error.
void writePlot(const PlotRequest& request, const std::string& path);

/// Tick positions covering [lo, hi] at a 1-2-5 step giving about \p target ticks.
std::vector<double> niceTicks(double lo, double hi, int target);

}  // namespace keyray::io
