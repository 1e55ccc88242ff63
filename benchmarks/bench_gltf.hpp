#pragma once
// The .glb export's measurement, shared by the 9,409-vertex and the built-in face benchmarks.
#include "apathy/gltf_export.hpp"

#include <benchmark/benchmark.h>

namespace apathy::bench {

/// Blendshapes synthesised, normals, the binary written to memory: one export per iteration.
inline void measure_glb_export(benchmark::State& state, const Model& model, int person) {
    const Eigen::VectorXd u2 = model.person_coefficients(person);
    for (auto _ : state) {
        std::string glb = glb_bytes(model, make_blendshapes(model, u2));
        benchmark::DoNotOptimize(glb.data());
    }
    state.counters["vertices"] = model.vertex_count();
    state.counters["targets"] = static_cast<double>(model.star().lines.size());
}

}  // namespace apathy::bench
