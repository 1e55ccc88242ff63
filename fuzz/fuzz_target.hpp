#pragma once
// What every fuzz target provides (targets/<name>.cpp) and the helpers they share. Each target
// links into a libFuzzer binary of its own (fuzz_entry.cpp, clang), and all of them into one
// replay program (replay_main.cpp, any compiler) that runs the committed corpora and regressions
// in ctest.
#include <string>

/// Each target feeds one input to a reader. Returning normally or throwing apathy::Error is a
/// pass; a crash, a sanitizer report, a hang or a leak is a finding. targets/<name>.cpp defines
/// fuzz_targets::<name>: the names differ so that the replay program holds every target in one
/// unity file.
namespace fuzz_targets {
void pts(const std::string& bytes);
void recipe(const std::string& bytes);
void model(const std::string& bytes);
void obj(const std::string& bytes);
void bnd(const std::string& bytes);
void fit_result(const std::string& bytes);
void manifest(const std::string& bytes);
void cache(const std::string& bytes);
void image(const std::string& bytes);
void scene(const std::string& bytes);  // built with the viewer (its scene reader)
}  // namespace fuzz_targets

/// A per-process scratch folder, removed at exit: readers that take paths get files here.
const std::string& fuzz_folder();
/// Writes `bytes` as fuzz_folder()/name and returns the path.
std::string fuzz_file(const std::string& name, const std::string& bytes);
