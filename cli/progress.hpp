#pragma once
// Progress of long steps (train's cross-validation, evaluate's folds) on standard error: on a
// terminal one line that rewrites itself; in a log (not a terminal) plain lines, one when a step
// starts and one at each quarter of it, so a log holds a few readable lines, not a carriage-return
// smear.
#include "apathy/experiments.hpp"

namespace apathy::cli {

/// A Progress callback for the library's long steps. `eta`: add the elapsed time and an estimate of
/// what is left. Call finish_progress once the work is done (ends the terminal's line).
Progress progress_reporter(bool eta);
void finish_progress();

}  // namespace apathy::cli
