// The built-in cohort with the difficulty of real scans (scan_difficulty.hpp): every knob at zero
// leaves today's draws alone, and each knob does to the shapes what it says, read back from the
// truth the cohort records.
#include "apathy/dataset_io.hpp"
#include "apathy/error.hpp"
#include "apathy/ict_import.hpp"
#include "apathy/scan_difficulty.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace apathy;

namespace {

constexpr int kPersons = 20;

IctCohort cohort_with(const ScanDifficulty& difficulty, int persons = kPersons) {
    IctImportOptions options = builtin_cohort_options(persons, 3);
    options.difficulty = difficulty;
    return draw_face_cohort(builtin_face(), options);
}

// The expression displacement of (person, expression): the shape less the person's true apathy.
Eigen::VectorXd displacement(const IctCohort& c, int person, int expression) {
    return c.data.shape(person, expression) - c.apathy_shape(person);
}

// Per vertex, `field` times the 3-vector of `d` (the columns a scalar field makes of a displacement).
Eigen::VectorXd times_field(const Eigen::VectorXd& field, const Eigen::VectorXd& d) {
    Eigen::VectorXd out(d.size());
    for (Eigen::Index v = 0; v < field.size(); ++v) out.segment<3>(3 * v) = field[v] * d.segment<3>(3 * v);
    return out;
}

int expression_of(const IctCohort& c, const std::string& emotion, int level) {
    const auto& e = c.data.labels.expressions;
    for (size_t j = 0; j < e.size(); ++j)
        if (e[j].emotion == emotion && e[j].level == level) return static_cast<int>(j);
    FAIL("no " << emotion << " " << level);
    return -1;
}

}  // namespace

TEST_CASE("scan difficulty at zero is today's cohort to the bit, and each knob leaves the others' draws alone") {
    const IctCohort today = builtin_cohort(kPersons, 3);
    const IctCohort zero = cohort_with(parse_scan_difficulty("style=0,asymmetry=0,levels=0,drift=0,noise=0,holes=0"));
    CHECK(zero.data.basis == today.data.basis);
    CHECK(zero.data.coefficients == today.data.coefficients);
    CHECK(zero.data.offset == today.data.offset);
    // Noise and holes at zero form the same shapes as the factored cohort's own.
    CHECK(scanned_shapes(today.data, ScanDifficulty{}, 3).shapes == today.data.dense().shapes);

    // The drift alone: today's columns and coefficients unchanged, its own appended.
    ScanDifficulty drift;
    drift.drift_mm = 0.5;
    const IctCohort drifted = cohort_with(drift);
    const Eigen::Index K = today.data.basis.cols();
    CHECK(drifted.data.basis.leftCols(K) == today.data.basis);
    CHECK(drifted.data.coefficients.topRows(K) == today.data.coefficients);
    CHECK(drifted.data.basis.cols() == K + 27);
    // The style alone does not move the identities, the strengths or the neutral's units.
    ScanDifficulty style;
    style.style = 0.3;
    const IctCohort styled = cohort_with(style);
    for (int p = 0; p < kPersons; ++p) {
        CHECK(styled.people[static_cast<size_t>(p)].identity == today.people[static_cast<size_t>(p)].identity);
        CHECK(styled.people[static_cast<size_t>(p)].intensity == today.people[static_cast<size_t>(p)].intensity);
    }
    CHECK(styled.data.coefficients.topRows(K) == today.data.coefficients);
}

TEST_CASE("style: each person's displacements carry their own smooth gain field, of the stated RMS") {
    ScanDifficulty d;
    d.style = 0.3;
    const IctCohort today = builtin_cohort(kPersons, 3), styled = cohort_with(d);
    const Eigen::MatrixXd fields = smooth_fields(builtin_face().neutral);
    const int happiness = expression_of(today, "happiness", 4);
    double sum_of_squares = 0, moved = 0, base = 0;
    for (int p = 0; p < kPersons; ++p) {
        const Eigen::VectorXd D = displacement(today, p, happiness), change = displacement(styled, p, happiness) - D;
        // The change is g_p(x) D(x) with g_p = fields * style coefficients: read them back.
        Eigen::MatrixXd columns(D.size(), fields.cols());
        for (Eigen::Index f = 0; f < fields.cols(); ++f) columns.col(f) = times_field(fields.col(f), D);
        const Eigen::VectorXd read = columns.colPivHouseholderQr().solve(change);
        const std::vector<double>& truth = styled.people[static_cast<size_t>(p)].style;
        REQUIRE(truth.size() == 9);
        for (int f = 0; f < 9; ++f) CHECK(read[f] == doctest::Approx(truth[static_cast<size_t>(f)]).epsilon(1e-6));
        const Eigen::VectorXd g = fields * Eigen::Map<const Eigen::VectorXd>(truth.data(), 9);
        sum_of_squares += g.squaredNorm() / static_cast<double>(g.size());
        moved += change.squaredNorm(), base += D.squaredNorm();
    }
    const double rms = std::sqrt(sum_of_squares / kPersons), relative_change = std::sqrt(moved / base);
    MESSAGE("style 0.3: the gain fields' RMS " << rms << ", the displacements moved by " << relative_change << " of themselves");
    CHECK(rms == doctest::Approx(0.3).epsilon(0.15));
    CHECK(relative_change > 0.15);
    CHECK(relative_change < 0.45);
}

TEST_CASE("asymmetry: each emotion's displacement grows on one side and shrinks on the other by the recorded imbalance") {
    ScanDifficulty d;
    d.asymmetry = 0.2;
    const IctCohort today = builtin_cohort(kPersons, 3), skewed = cohort_with(d);
    const Eigen::Map<const Eigen::Matrix3Xd> rest(builtin_face().neutral.data(), 3, builtin_face().vertex_count());
    const double low = rest.row(0).minCoeff(), high = rest.row(0).maxCoeff();
    Eigen::VectorXd ramp(rest.cols());
    for (Eigen::Index v = 0; v < rest.cols(); ++v) ramp[v] = 2 * (rest(0, v) - low) / (high - low) - 1;
    double sum_of_squares = 0;
    int count = 0;
    for (int p = 0; p < kPersons; ++p)
        for (const char* emotion : {"anger", "surprise"}) {
            const int e = expression_of(today, emotion, 3);
            const Eigen::VectorXd D = displacement(today, p, e), change = displacement(skewed, p, e) - D;
            const Eigen::VectorXd column = times_field(ramp, D);
            const double read = column.dot(change) / column.squaredNorm();
            const double truth = skewed.people[static_cast<size_t>(p)].asymmetry.at(emotion);
            CHECK(read == doctest::Approx(truth).epsilon(1e-6));
            CHECK((change - truth * column).norm() <= 1e-8 * D.norm());
            sum_of_squares += truth * truth, ++count;
        }
    CHECK(std::sqrt(sum_of_squares / count) == doctest::Approx(0.2).epsilon(0.25));
    // The neutral has no emotion to be uneven in.
    CHECK((skewed.data.shape(0, 0) - today.data.shape(0, 0)).norm() == 0.0);
}

TEST_CASE("levels: each person's own strength at each level, as recorded") {
    ScanDifficulty d;
    d.levels = 0.15;
    const IctCohort today = builtin_cohort(kPersons, 3), spaced = cohort_with(d);
    double sum_of_squares = 0;
    int count = 0;
    for (int p = 0; p < kPersons; ++p)
        for (int level = 1; level <= 4; ++level) {
            const int e = expression_of(today, "fear", level);
            const Eigen::VectorXd D = displacement(today, p, e), moved = displacement(spaced, p, e);
            const double gain = spaced.people[static_cast<size_t>(p)].level_gain.at("fear")[static_cast<size_t>(level - 1)];
            CHECK((moved - gain * D).norm() <= 1e-9 * D.norm());
            sum_of_squares += (gain - 1) * (gain - 1), ++count;
        }
    CHECK(std::sqrt(sum_of_squares / count) == doctest::Approx(0.15).epsilon(0.25));
}

TEST_CASE("drift: every scan moved by a smooth field of the stated RMS length, the truth's apathy unmoved") {
    ScanDifficulty d;
    d.drift_mm = 0.5;
    const IctCohort today = builtin_cohort(kPersons, 3), drifted = cohort_with(d);
    double sum_of_squares = 0;
    const Eigen::Index columns = today.data.coefficients.cols();
    for (Eigen::Index c = 0; c < columns; ++c) {
        const Eigen::VectorXd change = drifted.data.shape(c) - today.data.shape(c);
        sum_of_squares += change.squaredNorm() / static_cast<double>(today.data.vertex_count());
    }
    const double rms = std::sqrt(sum_of_squares / static_cast<double>(columns));
    MESSAGE("drift 0.5 mm: RMS length " << rms << " mm over " << columns << " scans");
    CHECK(rms == doctest::Approx(0.5).epsilon(0.1));
    CHECK((drifted.apathy_shape(3) - today.apathy_shape(3)).norm() == 0.0);
}

TEST_CASE("noise and holes: the scans' noise has the stated size, holes are patches imputed near the truth") {
    const IctCohort today = builtin_cohort(10, 3);
    const Dataset clean = today.data.dense();
    ScanDifficulty noisy;
    noisy.noise_mm = 0.2;
    const Dataset scanned = scanned_shapes(today.data, noisy, 3);
    const double noise = std::sqrt((scanned.shapes - clean.shapes).squaredNorm() / static_cast<double>(clean.shapes.size()));
    CHECK(noise == doctest::Approx(0.2).epsilon(0.02));

    ScanDifficulty holed;
    holed.holes = 0.2;
    std::vector<std::vector<int>> missing;
    const Dataset filled = scanned_shapes(today.data, holed, 3, &missing);
    int with_holes = 0;
    double imputed = 0, rest = 0;
    long vertices = 0;
    for (size_t c = 0; c < missing.size(); ++c) {
        if (missing[c].empty()) continue;
        ++with_holes;
        for (int v : missing[c]) {
            imputed += (filled.shapes.col(static_cast<Eigen::Index>(c)).segment<3>(3 * v) -
                        clean.shapes.col(static_cast<Eigen::Index>(c)).segment<3>(3 * v))
                           .squaredNorm();
            rest += (today.data.offset.segment<3>(3 * v) - clean.shapes.col(static_cast<Eigen::Index>(c)).segment<3>(3 * v)).squaredNorm();
            ++vertices;
        }
        // A patch: every vertex within the radius of its centre on the kit's neutral, so no wider than two radii.
        const Eigen::Vector3d first = today.data.offset.segment<3>(3 * missing[c].front());
        for (int v : missing[c]) CHECK((today.data.offset.segment<3>(3 * v) - first).norm() <= 2 * kHoleRadiusMm + 1e-9);
    }
    const double share = static_cast<double>(with_holes) / static_cast<double>(missing.size());
    const double imputed_rms = std::sqrt(imputed / static_cast<double>(vertices)),
                 rest_rms = std::sqrt(rest / static_cast<double>(vertices));
    MESSAGE(with_holes << " of " << missing.size() << " scans holed; the holes imputed to " << imputed_rms
                       << " mm RMS of the truth (the kit's neutral there: " << rest_rms << " mm)");
    CHECK(share == doctest::Approx(0.2).epsilon(0.35));
    CHECK(filled.shapes.allFinite());
    CHECK(imputed_rms < 0.25 * rest_rms);
    // Outside the holes the scans are untouched.
    for (size_t c = 0; c < missing.size(); ++c)
        if (missing[c].empty()) CHECK(filled.shapes.col(static_cast<Eigen::Index>(c)) == clean.shapes.col(static_cast<Eigen::Index>(c)));
}

TEST_CASE("scan difficulty options: presets, knobs and bad input") {
    CHECK_FALSE(parse_scan_difficulty("none").any());
    const ScanDifficulty mild = parse_scan_difficulty("mild"), strong = parse_scan_difficulty("strong");
    CHECK(mild.style < strong.style);
    CHECK(mild.noise_mm < strong.noise_mm);
    CHECK(describe_scan_difficulty(parse_scan_difficulty(describe_scan_difficulty(strong))) == describe_scan_difficulty(strong));
    const ScanDifficulty some = parse_scan_difficulty("style=0.25,holes=0.1");
    CHECK(some.style == 0.25);
    CHECK(some.holes == 0.1);
    CHECK(some.dense_knobs());
    CHECK_THROWS_WITH_AS(parse_scan_difficulty("style=abc"), doctest::Contains("style needs a number"), InputError);
    CHECK_THROWS_WITH_AS(parse_scan_difficulty("holes=2"), doctest::Contains("holes needs a number in 0..1"), InputError);
    CHECK_THROWS_WITH_AS(parse_scan_difficulty("colour=1"), doctest::Contains("unknown knob 'colour'"), InputError);
    CHECK_THROWS_WITH_AS(parse_scan_difficulty("hard"), doctest::Contains("not NAME=VALUE"), InputError);
    CHECK_THROWS_WITH_AS(parse_scan_difficulty("noise=-1"), doctest::Contains("noise needs"), InputError);
}

TEST_CASE("a cohort with scan difficulty written as files: the scans as drawn, the knobs and each person's draws in truth.json") {
    namespace fs = std::filesystem;
    const fs::path folder = fs::temp_directory_path() / ("apathy_scans_" + std::to_string(::getpid()));
    fs::remove_all(folder);
    IctImportOptions options = builtin_cohort_options(2, 5);
    options.difficulty = parse_scan_difficulty("style=0.3,noise=0.2");
    const IctCohort cohort = draw_face_cohort(builtin_face(), options);
    write_ict_cohort(cohort, options, folder.string());
    const Dataset written = read_dataset(folder.string());
    const Dataset scans = scanned_shapes(cohort.data, options.difficulty, options.seed);
    REQUIRE(written.shapes.cols() == scans.shapes.cols());
    CHECK((written.shapes - scans.shapes).cwiseAbs().maxCoeff() < 1e-4);  // the OBJ files' precision
    // The noise is there: the written scans are not the factored cohort's noise-free shapes.
    CHECK((written.shapes - cohort.data.dense().shapes).cwiseAbs().maxCoeff() > 0.3);
    std::ifstream in(folder / "truth" / "truth.json");
    const auto truth = nlohmann::json::parse(in);
    CHECK(truth["scan_difficulty"] == "style=0.3,asymmetry=0,levels=0,drift=0,noise=0.2,holes=0");
    CHECK(truth["persons"][1]["style"].get<std::vector<double>>() == cohort.people[1].style);
    CHECK_FALSE(truth["persons"][1].contains("asymmetry"));
    fs::remove_all(folder);
}
