#pragma once
#include <cstddef>

namespace apathy {

/// Asks the kernel to back a large buffer with transparent huge pages (Linux madvise), where
/// the system allows it. Filling a 440 MB shape tensor otherwise spends about half its time in
/// page faults on 4 kB pages. Harmless when unsupported.
void advise_huge_pages(void* data, size_t bytes);

}  // namespace apathy
