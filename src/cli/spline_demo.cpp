// keyray spline-demo: prints every interpolation of one set of keys as a CSV table.

#include "commands.hpp"

#include <keyray/anim/channel.hpp>
#include <keyray/cli/app.hpp>

#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>

namespace keyray::cli {
namespace {

struct SplineDemoOptions {
    std::string keys = "0:0,1:1,2:0.25,4:1.5,5:1";
    double step = 0.25;
};

/// Parses "t:v,t:v,..." into keys; returns false with a message on bad text.
bool parseKeys(const std::string& text, std::vector<anim::Key<double>>& keys, std::string& error) {
    std::istringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        const auto colon = item.find(':');
        try {
            if (colon == std::string::npos) throw std::invalid_argument("no colon");
            std::size_t used = 0;
            anim::Key<double> key;
            key.time = std::stod(item.substr(0, colon), &used);
            if (used != colon) throw std::invalid_argument("time");
            const std::string value = item.substr(colon + 1);
            key.value = std::stod(value, &used);
            if (used != value.size()) throw std::invalid_argument("value");
            keys.push_back(key);
        } catch (const std::exception&) {
            error = "--keys: expected TIME:VALUE pairs separated by commas, got '" + item + "'";
            return false;
        }
    }
    return true;
}

}  // namespace

Command addSplineDemo(CLI::App& app) {
    auto options = std::make_shared<SplineDemoOptions>();
    CLI::App* command = app.add_subcommand("spline-demo", "Print every interpolation of a set of keys as CSV");
    command->add_option("--keys", options->keys, "Keys as TIME:VALUE,TIME:VALUE,...")->capture_default_str();
    command->add_option("--step", options->step, "Time step between rows")->capture_default_str()->check(aboveZero());
    return {command, [options](std::ostream& out, std::ostream& err) {
        std::vector<anim::Key<double>> keys;
        std::string error;
        if (!parseKeys(options->keys, keys, error)) {
            err << "keyray spline-demo: " << error << '\n';
            return int(kExitUsage);
        }
        std::vector<anim::ScalarChannel> channels;
        try {
            for (anim::Interpolation kind : anim::allInterpolations())
                channels.emplace_back(keys, anim::ChannelOptions{kind, anim::Extrapolation::Hold, anim::Extrapolation::Hold});
        } catch (const anim::ChannelError& e) {
            err << "keyray spline-demo: --keys: " << e.what() << '\n';
            return int(kExitUsage);
        }
        out << "time";
        for (anim::Interpolation kind : anim::allInterpolations()) out << ',' << anim::toString(kind);
        out << '\n';
        const double first = channels.front().firstTime(), last = channels.front().lastTime();
        const auto rows = static_cast<long>(std::floor((last - first) / options->step + 1e-9));
        for (long row = 0; row <= rows; ++row) {
            const double t = first + double(row) * options->step;
            out << t;
            for (const auto& channel : channels) out << ',' << channel.value(t);
            out << '\n';
        }
        return int(kExitOk);
    }};
}

}  // namespace keyray::cli
