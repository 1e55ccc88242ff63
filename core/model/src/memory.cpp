#include "apathy/memory.hpp"

#include <sys/mman.h>
#include <unistd.h>
#include <cstdint>

namespace apathy {

void advise_huge_pages(void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
    const auto page = static_cast<uintptr_t>(sysconf(_SC_PAGESIZE));
    auto begin = reinterpret_cast<uintptr_t>(data), end = begin + bytes;
    begin = (begin + page - 1) / page * page;  // madvise wants page-aligned ranges inside the buffer
    end = end / page * page;
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}

}  // namespace apathy
