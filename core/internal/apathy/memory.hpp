#pragma once
#include <Eigen/Core>
#include <cstddef>

namespace apathy {

/// Asks the kernel to back a large buffer with transparent huge pages (Linux madvise), where
/// the system allows it. Filling a 440 MB shape tensor otherwise spends about half its time in
/// page faults on 4 kB pages. Harmless when unsupported.
void advise_huge_pages(void* data, size_t bytes);

/// Resizes a matrix and, when that allocates, asks for huge pages before anything touches it: on a
/// virtual machine a 4 kB page's first touch is slow, so a fresh matrix of tens of megabytes costs
/// a noticeable time before any arithmetic (about a third of it on huge pages).
template <typename Matrix>
void resize_on_huge_pages(Matrix& m, Eigen::Index rows, Eigen::Index cols) {
    if (m.rows() == rows && m.cols() == cols) return;
    m.resize(rows, cols);
    advise_huge_pages(m.data(), static_cast<size_t>(m.size()) * sizeof(typename Matrix::Scalar));
}

}  // namespace apathy
