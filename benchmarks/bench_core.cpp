// Speed targets of the core (issue "Core") and the built-in cohort: train a 100 x 25 x 9,409-vertex tensor in memory
// <= 0.5 s with peak memory <= 2x the tensor; prop1 fit of one shape <= 2 ms; synth <= 1 ms.
// Run: build/benchmarks/apathy_bench   (one program for every target; scripts/benchmarks.sh makes docs/BENCHMARKS.md from one run)
#include "bench_memory.hpp"

#include "apathy/cohort.hpp"
#include "apathy/dataset.hpp"
#include "apathy/dataset_io.hpp"
#include "apathy/experiments.hpp"
#include "apathy/fit.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"
#include "apathy/planted.hpp"
#include "apathy/rank_selection.hpp"
#include "bench_gltf.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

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

void BM_train(benchmark::State& state) {
    const auto& data = paper_sized().data;
    paper_model();  // built outside the measurement
    apathy::bench::reset_peak_rss();
    const long resident_before = apathy::bench::status_kib("VmRSS:");
    for (auto _ : state) {
        apathy::Model model = apathy::train_model(data);
        benchmark::DoNotOptimize(model.hosvd().projected.data());
    }
    const double tensor_mib = static_cast<double>(data.shapes.size()) * sizeof(double) / (1024.0 * 1024.0);
    const double peak_mib = static_cast<double>(apathy::bench::status_kib("VmHWM:")) / 1024.0;
    state.counters["tensor_MiB"] = tensor_mib;
    // Everything resident at the peak of training (tensor, generator's ground truth, model)
    // over the tensor's own size.
    state.counters["peak_rss_MiB"] = peak_mib;
    state.counters["rss_before_MiB"] = static_cast<double>(resident_before) / 1024.0;
    state.counters["peak_over_tensor"] = peak_mib / tensor_mib;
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

// Issue "Interop": a .glb of a 9,409-vertex person with its 6 emotion targets <= 100 ms (the blendshapes
// synthesised, normals, the binary written to memory).
void BM_export_gltf_9409(benchmark::State& state) { apathy::bench::measure_glb_export(state, paper_model(), 12); }
BENCHMARK(BM_export_gltf_9409)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Issue "built-in cohort": generating the default cohort (100 x 25 x 7,342) in memory <= 1 s.
void BM_generate_cohort(benchmark::State& state) {
    for (auto _ : state) {
        apathy::Cohort cohort = apathy::make_cohort();
        benchmark::DoNotOptimize(cohort.data.shapes.data());
    }
}
BENCHMARK(BM_generate_cohort)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Issue "experiments": the whole evaluation of a 100 x 25 x 9,409 dataset <= 60 s, as
// `apathy evaluate` runs it by default (transfer, classification, lambdas on the same folds, and
// the full model for the expression space): the planted tensor above, and the built-in cohort
// (7,342 vertices) beside it.
apathy::Evaluation evaluate_everything(const apathy::Dataset& data) {
    apathy::EvaluationOptions options;
    options.lambda = true;
    apathy::Evaluation ev = apathy::evaluate(data, options);
    apathy::Model full = apathy::train_model(data, options.train);
    benchmark::DoNotOptimize(full.star().apathy.data());
    return ev;
}

void BM_evaluate_paper_sized(benchmark::State& state) {
    paper_sized();  // generated outside the measurement
    for (auto _ : state) {
        apathy::Evaluation ev = evaluate_everything(paper_sized().data);
        benchmark::DoNotOptimize(ev.transfer.size());
    }
}
BENCHMARK(BM_evaluate_paper_sized)->Unit(benchmark::kSecond)->Iterations(1);

void BM_evaluate_cohort(benchmark::State& state) {
    static const apathy::Cohort cohort = apathy::make_cohort();
    for (auto _ : state) {
        apathy::Evaluation ev = evaluate_everything(cohort.data);
        benchmark::DoNotOptimize(ev.transfer.size());
    }
}
BENCHMARK(BM_evaluate_cohort)->Unit(benchmark::kSecond)->Iterations(1);

// Issue "fast folds": the whole default evaluation of 100 x 25 x 9,409 <= 6 s, at most 10x one training
// (the counter x_training: this run over the mean of 5 trainings of the same data, timed beside it);
// `train --lambdas cv` (cross-validation, then the training) <= 2 s.
double seconds_per_training(const apathy::Dataset& data) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 5; ++i) benchmark::DoNotOptimize(apathy::train_model(data).hosvd().projected.data());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 5;
}

void BM_evaluate_paper_sized_x_training(benchmark::State& state) {
    paper_sized();
    double seconds = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        apathy::Evaluation ev = evaluate_everything(paper_sized().data);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        benchmark::DoNotOptimize(ev.transfer.size());
    }
    const double training = seconds_per_training(paper_sized().data);
    state.counters["training_s"] = training;
    state.counters["x_training"] = seconds / training;
}
BENCHMARK(BM_evaluate_paper_sized_x_training)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);

void BM_train_lambdas_cv_paper_sized(benchmark::State& state) {
    paper_sized();
    for (auto _ : state) {
        apathy::TrainOptions options;
        const apathy::LambdaCurve curve = apathy::cross_validate_lambdas(paper_sized().data, options);
        options.lambdas.person_tikhonov = options.lambdas.expression_tikhonov = curve.best;
        apathy::Model model = apathy::train_model(paper_sized().data, options);
        benchmark::DoNotOptimize(model.hosvd().projected.data());
    }
}
BENCHMARK(BM_train_lambdas_cv_paper_sized)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

// `apathy train`'s default: the ranks cross-validated (then the training), on the same tensor; and
// `apathy evaluate`'s default, which chooses the ranks the same way first (no target: recorded).
void BM_train_ranks_cv_paper_sized(benchmark::State& state) {
    paper_sized();
    int L2 = 0, L3 = 0;
    for (auto _ : state) {
        const apathy::CrossValidatedTraining trained = apathy::train_cross_validated(paper_sized().data, {}, apathy::CrossValidate::ranks);
        L2 = trained.model.person_rank(), L3 = trained.model.expression_rank();
        benchmark::DoNotOptimize(trained.model.hosvd().projected.data());
    }
    state.counters["L2"] = L2;
    state.counters["L3"] = L3;
}
BENCHMARK(BM_train_ranks_cv_paper_sized)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

// Issue "model fidelity": the rank choice alone on 100 x 25 x 9,409 <= 3x one training at fixed
// ranks (the counter x_training: this choice over the mean of 5 trainings, timed beside it).
void BM_choose_ranks_paper_sized_x_training(benchmark::State& state) {
    paper_sized();
    double seconds = 0;
    int L2 = 0, L3 = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        const apathy::RankSelection chosen = apathy::cross_validate_ranks(paper_sized().data, {});
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        L2 = chosen.person_rank, L3 = chosen.expression_rank;
    }
    apathy::TrainOptions fixed;
    fixed.ranks.person_rank = L2, fixed.ranks.expression_rank = L3;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 5; ++i) benchmark::DoNotOptimize(apathy::train_model(paper_sized().data, fixed).hosvd().projected.data());
    const double training = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 5;
    state.counters["L2"] = L2;
    state.counters["L3"] = L3;
    state.counters["training_s"] = training;
    state.counters["x_training"] = seconds / training;
}
BENCHMARK(BM_choose_ranks_paper_sized_x_training)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

void BM_evaluate_paper_sized_ranks_cv(benchmark::State& state) {
    paper_sized();
    for (auto _ : state) {
        apathy::EvaluationOptions options;
        options.lambda = true;
        options.ranks = true;
        apathy::Evaluation ev = apathy::evaluate(paper_sized().data, options);
        benchmark::DoNotOptimize(ev.transfer.size());
    }
}
BENCHMARK(BM_evaluate_paper_sized_ranks_cv)->Unit(benchmark::kSecond)->Iterations(1);

// Issue "fit to a photo": one landmark fit (camera, person, expression from 68 points) <= 5 ms,
// on the built-in cohort's model, a face at yaw 30 degrees with 1 px of noise.
void BM_fit_landmarks(benchmark::State& state) {
    static const apathy::Cohort cohort = apathy::make_cohort();
    static const apathy::Model model = apathy::train_model(cohort.data);
    const Eigen::VectorXd shape = cohort.data.shape(7, model.expression_index("surprise_3"));
    const apathy::PhotoCamera camera = apathy::PhotoCamera::from_angles(30, 5, 0, 2.0, {320, 240});
    const auto& landmarks = model.landmarks.at("ibug68");
    const auto seen = apathy::visible_landmark_vertices(shape, landmarks, apathy::contour_candidates(model, landmarks), camera);
    Eigen::Matrix2Xd points(2, 68);
    for (int i = 0; i < 68; ++i)
        points.col(i) = camera.project(shape.segment<3>(3 * static_cast<Eigen::Index>(seen[static_cast<size_t>(i)])));
    points += Eigen::Matrix2Xd::Random(2, 68);  // up to 1 px
    int iterations = 0;
    for (auto _ : state) {
        apathy::LandmarkFit fit = apathy::fit_landmarks(model, points);
        iterations = fit.iterations;
        benchmark::DoNotOptimize(fit.shape.u3.data());
    }
    state.counters["alternations"] = iterations;
}
BENCHMARK(BM_fit_landmarks)->Unit(benchmark::kMillisecond);

// Issue "real data": loading 2,500 OBJ files of 9,409 vertices (about 1.5 GB of text) <= 5 s on
// 2 cores, and a second `apathy train` (from the cache) >= 5x faster than the first. The planted
// tensor above is written once to $APATHY_BENCH_DATASET (default /tmp/apathy_bench_dataset).
std::string bench_dataset_folder() {
    const char* env = std::getenv("APATHY_BENCH_DATASET");
    const std::string folder = env ? env : "/tmp/apathy_bench_dataset";
    if (!std::filesystem::exists(std::filesystem::path(folder) / "manifest.csv")) apathy::write_dataset(paper_sized().data, folder);
    return folder;
}

void BM_load_2500_objs(benchmark::State& state) {
    const std::string folder = bench_dataset_folder();
    apathy::DatasetReadOptions options;
    options.use_cache = false;
    for (auto _ : state) {
        apathy::Dataset data = apathy::read_dataset(folder, options);
        benchmark::DoNotOptimize(data.shapes.data());
    }
    state.counters["files"] = 2500;
}
BENCHMARK(BM_load_2500_objs)->Unit(benchmark::kMillisecond)->Iterations(3);

// `apathy train`'s work: read the dataset, train. First from the OBJ files, then from the cache.
void BM_train_first_from_objs(benchmark::State& state) {
    const std::string folder = bench_dataset_folder();
    for (auto _ : state) {
        std::filesystem::remove(std::filesystem::path(folder) / ".apathy-cache.npz");
        apathy::Model model = apathy::train_model(apathy::read_dataset(folder));  // writes the cache
        benchmark::DoNotOptimize(model.hosvd().projected.data());
    }
}
BENCHMARK(BM_train_first_from_objs)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_train_second_from_cache(benchmark::State& state) {
    const std::string folder = bench_dataset_folder();
    apathy::read_dataset(folder);  // makes sure the cache exists
    for (auto _ : state) {
        apathy::DatasetReadInfo info;
        apathy::Model model = apathy::train_model(apathy::read_dataset(folder, {}, &info));
        if (!info.from_cache) state.SkipWithError("the cache was not used");
        benchmark::DoNotOptimize(model.hosvd().projected.data());
    }
}
BENCHMARK(BM_train_second_from_cache)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
