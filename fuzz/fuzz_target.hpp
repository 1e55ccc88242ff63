#pragma once
// What every fuzz target provides (targets/<name>.cpp) and the helpers they share. The same
// target links into a libFuzzer binary (fuzz_entry.cpp, clang) and into a replay program
// (replay_main.cpp, any compiler) that runs the committed corpora and regressions in ctest.
#include <string>

/// Feeds one input to a reader. Returning normally or throwing apathy::Error is a pass; a crash,
/// a sanitizer report, a hang or a leak is a finding.
void fuzz_one(const std::string& bytes);

/// A per-process scratch folder, removed at exit: readers that take paths get files here.
const std::string& fuzz_folder();
/// Writes `bytes` as fuzz_folder()/name and returns the path.
std::string fuzz_file(const std::string& name, const std::string& bytes);
