// Issue "Trustworthy under bad input and load": 200 persons x 47 expressions x 20,000 vertices
// (the size of FaceWarehouse's 47 expressions at BU-3DFE-like resolution) trains in memory with
// peak memory within 2x the tensor. A planted tensor: 200 persons, 2 emotions at 23 levels plus
// neutral (47 expressions), a 142 x 142 grid (20,164 vertices): 4.55 GB of shapes.
#include "bench_memory.hpp"

#include "apathy/model.hpp"
#include "apathy/planted.hpp"

#include <benchmark/benchmark.h>

namespace {

void BM_train_200x47x20000(benchmark::State& state) {
    apathy::PlantedSpec spec;
    spec.persons = 200;
    spec.emotions = 2;
    spec.levels = 23;
    spec.grid = 142;
    spec.person_dims = 12;
    spec.noise = 0.02;
    const apathy::Dataset data = apathy::make_planted_dataset(spec).data;  // only the shapes stay resident
    apathy::bench::reset_peak_rss();
    const long resident_before = apathy::bench::status_kib("VmRSS:");
    int person_rank = 0, expression_rank = 0;
    for (auto _ : state) {
        apathy::Model model = apathy::train_model(data);
        person_rank = model.person_rank();
        expression_rank = model.expression_rank();
        benchmark::DoNotOptimize(model.hosvd().projected.data());
    }
    const double tensor_mib = static_cast<double>(data.shapes.size()) * sizeof(double) / (1024.0 * 1024.0);
    const double peak_mib = static_cast<double>(apathy::bench::status_kib("VmHWM:")) / 1024.0;
    state.counters["tensor_MiB"] = tensor_mib;
    state.counters["rss_before_MiB"] = static_cast<double>(resident_before) / 1024.0;
    state.counters["peak_rss_MiB"] = peak_mib;
    state.counters["peak_over_tensor"] = peak_mib / tensor_mib;
    state.counters["vertices"] = data.vertex_count();
    state.counters["L2"] = person_rank;
    state.counters["L3"] = expression_rank;
}
BENCHMARK(BM_train_200x47x20000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
