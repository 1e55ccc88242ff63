#pragma once
// The one way the library runs a loop on OpenMP's threads when its body may throw: an exception
// cannot leave a parallel region, so it is carried out and thrown after the loop.
#include <exception>

namespace apathy {

/// Runs body(i) for i in [0, count) on OpenMP's threads (dynamic schedule, `chunk` iterations at a
/// time). When bodies throw, the others still run and the exception of the lowest i is rethrown
/// after the loop, so the error a user sees does not depend on the thread order.
template <typename Body>
void parallel_for(long count, int chunk, Body&& body) {
    std::exception_ptr failure;
    long failed_at = -1;
#pragma omp parallel for schedule(dynamic, chunk)
    for (long i = 0; i < count; ++i) {
        try {
            body(i);
        } catch (...) {
#pragma omp critical(apathy_parallel_for)
            if (failed_at < 0 || i < failed_at) {
                failed_at = i;
                failure = std::current_exception();
            }
        }
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace apathy
