// Evaluation throughput of the spline module: scalar and vec3 channels with 4, 100 and 10,000 keys,
// every interpolation, evaluated at random times (the hard case for the key lookup).
//
//   build/bench_spline --benchmark_filter='Scalar.*/10000'

#include <keyray/anim/channel.hpp>

#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace keyray::anim;

template <typename T>
T randomValue(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> d(-1, 1);
    if constexpr (std::is_same_v<T, double>) return d(rng);
    else return T(d(rng), d(rng), d(rng));
}

template <typename T>
void evaluate(benchmark::State& state) {
    const auto kind = static_cast<Interpolation>(state.range(0));
    const auto count = static_cast<std::size_t>(state.range(1));
    std::mt19937_64 rng(42);
    std::vector<Key<T>> keys(count);
    double t = 0;
    for (auto& key : keys) {
        key.time = t;
        key.value = randomValue<T>(rng);
        t += std::uniform_real_distribution<double>(0.1, 2.0)(rng);
    }
    const Channel<T> channel(keys, {kind, Extrapolation::Hold, Extrapolation::Hold});
    std::vector<double> times(4096);
    std::uniform_real_distribution<double> time(0, keys.back().time);
    for (double& s : times) s = time(rng);
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(channel.value(times[i]));
        i = (i + 1) & 4095;
    }
    state.SetItemsProcessed(state.iterations());
    state.SetLabel(std::string(toString(kind)));
}

void arguments(benchmark::internal::Benchmark* b) {
    for (Interpolation kind : allInterpolations())
        for (long count : {4, 100, 10000}) b->Args({long(kind), count});
}

BENCHMARK_TEMPLATE(evaluate, double)->Name("Scalar")->Apply(arguments);
BENCHMARK_TEMPLATE(evaluate, glm::dvec3)->Name("Vec3")->Apply(arguments);

}  // namespace

BENCHMARK_MAIN();
