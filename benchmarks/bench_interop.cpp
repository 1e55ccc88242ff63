// Interop targets (issue "Interop"): the Python module's synthesize and fit cost no more than 10%
// over these C++ calls on the same model and inputs (benchmarks/bench_python.py times the module
// and runs these to compare); a .glb of the built-in face with its 6 emotion targets.
#include "apathy/fit.hpp"
#include "bench_gltf.hpp"
#include "sources.hpp"

#include <benchmark/benchmark.h>

namespace {

const apathy::Model& builtin_model() {
    static const apathy::Model model = apathy::train_on_data("builtin");
    return model;
}

// As bench_python.py: model.synthesize(person="p012", emotion="happiness", strength=2.5).
void BM_interop_synth_builtin(benchmark::State& state) {
    const auto& model = builtin_model();
    const Eigen::VectorXd u2 = model.person_coefficients(model.person_index("p012"));
    for (auto _ : state) {
        // The module resolves the person and the emotion on every call; so does this.
        Eigen::VectorXd shape = model.synthesize(u2, model.emotion_coefficients("happiness", 2.5));
        benchmark::DoNotOptimize(shape.data());
    }
}
BENCHMARK(BM_interop_synth_builtin)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// As bench_python.py: model.fit(model.synthesize(person="p010", expression="surprise_4")).
void BM_interop_fit_prop1_builtin(benchmark::State& state) {
    const auto& model = builtin_model();
    const Eigen::VectorXd shape = model.synthesize(model.person_coefficients(model.person_index("p010")),
                                                   model.expression_coefficients(model.expression_index("surprise_4")));
    for (auto _ : state) {
        apathy::FitResult fit = apathy::fit_shape(model, shape, apathy::FitMethod::prop1);
        benchmark::DoNotOptimize(fit.u3.data());
    }
}
BENCHMARK(BM_interop_fit_prop1_builtin)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_export_gltf_builtin(benchmark::State& state) { apathy::bench::measure_glb_export(state, builtin_model(), 7); }
BENCHMARK(BM_export_gltf_builtin)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
