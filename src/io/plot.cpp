#include <keyray/io/plot.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/image_file.hpp>

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace keyray::io {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

constexpr const char* kFont = "DejaVuSans";

std::array<float, 3> componentColor(const std::string& name, std::size_t index) {
    if (name == "x" || name == "r") return {0.85f, 0.15f, 0.15f};
    if (name == "y" || name == "g") return {0.10f, 0.60f, 0.15f};
    if (name == "z" || name == "b") return {0.15f, 0.30f, 0.90f};
    if (name == "w") return {0.55f, 0.20f, 0.70f};
    static const std::array<std::array<float, 3>, 3> others{{{0.1f, 0.2f, 0.6f}, {0.8f, 0.4f, 0.0f}, {0.3f, 0.3f, 0.3f}}};
    return others[index % others.size()];
}

std::string tickLabel(double v, double step) {
    // Round to the tick step's precision so that 0.30000000000000004 prints as 0.3
    const double digits = std::max(0.0, -std::floor(std::log10(step)));
    const double scale = std::pow(10.0, digits);
    const double rounded = std::round(v * scale) / scale;
    return formatNumber(rounded == 0 ? 0.0 : rounded);
}

class Canvas {
public:
    Canvas(int width, int height) : image_(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT)) {
        const float white[3] = {1, 1, 1};
        IBA::fill(image_, white);
    }
    void line(double x0, double y0, double x1, double y1, std::array<float, 3> color, int thickness = 1) {
        for (int t = 0; t < thickness; ++t)
            IBA::render_line(image_, int(std::lround(x0)), int(std::lround(y0)) + t, int(std::lround(x1)),
                             int(std::lround(y1)) + t, color);
    }
    void box(double x0, double y0, double x1, double y1, std::array<float, 3> color, bool fill) {
        IBA::render_box(image_, int(std::lround(x0)), int(std::lround(y0)), int(std::lround(x1)), int(std::lround(y1)),
                        color, fill);
    }
    void text(double x, double y, const std::string& s, int size, IBA::TextAlignX ax, IBA::TextAlignY ay) {
        const float black[3] = {0.1f, 0.1f, 0.1f};
        if (!IBA::render_text(image_, int(std::lround(x)), int(std::lround(y)), s, size, kFont, black, ax, ay))
            throw Error(ErrorKind::Internal, std::string("cannot draw text with the font ") + kFont +
                                                 " (install the Debian package fonts-dejavu-core)");
    }
    const OIIO::ImageBuf& image() const { return image_; }

private:
    OIIO::ImageBuf image_;
};

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
    const double span = hi - lo;
    const double raw = span / std::max(1, target);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * magnitude >= raw) {
            step = m * magnitude;
            break;
        }
    std::vector<double> ticks;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push_back(v);
    return ticks;
}

void writePlot(const PlotRequest& r, const std::string& path) {
    const double left = 90, right = 30, top = 50, bottom = 60;
    const double plotW = r.width - left - right, plotH = r.height - top - bottom;

    // Value range over the curves and keys, padded
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& sample : r.values)
        for (double v : sample) lo = std::min(lo, v), hi = std::max(hi, v);
    for (const auto& sample : r.keyValues)
        for (double v : sample) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > lo)) {
        lo = (std::isfinite(lo) ? lo : 0) - 1;
        hi = lo + 2;
    }
    const double pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
    const double f0 = r.firstFrame, f1 = r.lastFrame > r.firstFrame ? r.lastFrame : r.firstFrame + 1;
    auto px = [&](double frame) { return left + (frame - f0) / (f1 - f0) * plotW; };
    auto py = [&](double value) { return top + (hi - value) / (hi - lo) * plotH; };

    Canvas canvas(r.width, r.height);
    const std::array<float, 3> grid{0.88f, 0.88f, 0.88f}, axis{0.2f, 0.2f, 0.2f};
    using AX = IBA::TextAlignX;
    using AY = IBA::TextAlignY;

    // Grid and tick labels
    const std::vector<double> yTicks = niceTicks(lo, hi, 6), xTicks = niceTicks(f0, f1, 8);
    const double yStep = yTicks.size() > 1 ? yTicks[1] - yTicks[0] : 1, xStep = xTicks.size() > 1 ? xTicks[1] - xTicks[0] : 1;
    for (double v : yTicks) {
        canvas.line(left, py(v), left + plotW, py(v), grid);
        canvas.text(left - 8, py(v), tickLabel(v, yStep), 13, AX::Right, AY::Center);
    }
    for (double f : xTicks) {
        canvas.line(px(f), top, px(f), top + plotH, grid);
        canvas.text(px(f), top + plotH + 8, tickLabel(f, xStep), 13, AX::Center, AY::Top);
    }
    canvas.box(left, top, left + plotW, top + plotH, axis, false);
    canvas.text(left + plotW / 2, r.height - 12, "frame", 14, AX::Center, AY::Bottom);
    canvas.text(left, top - 18, r.title, 15, AX::Left, AY::Bottom);

    // Curves, then key markers on top
    for (std::size_t c = 0; c < r.components.size(); ++c) {
        const auto color = componentColor(r.components[c], c);
        for (std::size_t i = 1; i < r.frames.size(); ++i)
            canvas.line(px(r.frames[i - 1]), py(r.values[i - 1][c]), px(r.frames[i]), py(r.values[i][c]), color, 2);
    }
    for (std::size_t k = 0; k < r.keyFrames.size(); ++k)
        for (std::size_t c = 0; c < r.components.size(); ++c) {
            const double x = px(r.keyFrames[k]), y = py(r.keyValues[k][c]);
            canvas.box(x - 4, y - 4, x + 4, y + 4, componentColor(r.components[c], c), true);
            canvas.box(x - 4, y - 4, x + 4, y + 4, axis, false);
        }

    // Legend, top right
    double lx = left + plotW - 12;
    for (std::size_t c = r.components.size(); c-- > 0;) {
        const double width = 14.0 + 9.0 * double(r.components[c].size()) + 12;
        lx -= width;
        canvas.box(lx, top + 12, lx + 10, top + 22, componentColor(r.components[c], c), true);
        canvas.text(lx + 14, top + 17, r.components[c], 13, AX::Left, AY::Center);
    }
    writeImageAtomically(canvas.image(), path, OIIO::TypeDesc::UINT8);
}

}  // namespace keyray::io
