// Speed targets of the core (issue "Core"): train a 100 x 25 x 9,409-vertex tensor in memory
// <= 0.5 s with peak memory <= 2x the tensor; prop1 fit of one shape <= 2 ms; synth <= 1 ms.
// Run: build/benchmarks/apathy_bench   (results recorded in docs/BENCHMARKS.md)
#include "apathy/fit.hpp"
#include "apathy/model.hpp"
#include "apathy/planted.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

namespace {

// 97 x 97 = 9,409 vertices, 100 persons, 25 expressions, mild noise.
const apathy::PlantedDataset& paper_sized() {
    static const apathy::PlantedDataset data = [] {
        apathy::PlantedSpec spec;
        spec.persons = 100;
        spec.grid = 97;
        spec.person_dims = 12;
        spec.noise = 0.02;
        return apathy::make_planted_dataset(spec);
    }();
    return data;
}

const apathy::Model& paper_model() {
    static const apathy::Model model = apathy::train_model(paper_sized().data);
    return model;
}

long peak_rss_kib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

void BM_train(benchmark::State& state) {
    const auto& data = paper_sized().data;
    const long before = peak_rss_kib();
    for (auto _ : state) {
        apathy::Model model = apathy::train_model(data);
        benchmark::DoNotOptimize(model.hosvd.projected.data());
    }
    const double tensor_mib = static_cast<double>(data.shapes.size()) * sizeof(double) / (1024.0 * 1024.0);
    state.counters["tensor_MiB"] = tensor_mib;
    state.counters["peak_rss_MiB"] = static_cast<double>(peak_rss_kib()) / 1024.0;
    state.counters["rss_before_MiB"] = static_cast<double>(before) / 1024.0;
    state.counters["L2"] = paper_model().person_rank();
    state.counters["L3"] = paper_model().expression_rank();
}
BENCHMARK(BM_train)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_fit_prop1(benchmark::State& state) {
    const auto& model = paper_model();
    const Eigen::VectorXd shape = paper_sized().data.shape(37, 14);
    for (auto _ : state) {
        apathy::FitResult fit = apathy::fit_shape(model, shape, apathy::FitMethod::prop1);
        benchmark::DoNotOptimize(fit.u3.data());
    }
}
BENCHMARK(BM_fit_prop1)->Unit(benchmark::kMicrosecond);

void BM_synth(benchmark::State& state) {
    const auto& model = paper_model();
    const Eigen::VectorXd u2 = model.person_coefficients(12);
    const Eigen::VectorXd u3 = model.emotion_coefficients("happiness", 2.5);
    for (auto _ : state) {
        Eigen::VectorXd shape = model.synthesize(u2, u3);
        benchmark::DoNotOptimize(shape.data());
    }
}
BENCHMARK(BM_synth)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
