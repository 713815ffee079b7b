// Uses keyray's spline module from an installed package: one linear channel, evaluated between keys.

#include <keyray/anim/channel.hpp>

#include <iostream>
#include <vector>

int main() {
    using namespace keyray::anim;
    const std::vector<Key<double>> keys{{0.0, 1.0}, {4.0, 9.0}};
    const ScalarChannel channel(keys, ChannelOptions{Interpolation::Linear, Extrapolation::Hold, Extrapolation::Hold});
    const Sample<double> s = channel.sample(1);
    std::cout << "linear 0:1 4:9 at 1: value " << s.value << " derivative " << s.derivative << '\n';
    return 0;
}
