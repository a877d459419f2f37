#include "heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace primgrasp::cli {

bool prepare_heap(std::size_t reserve_bytes) {
#if defined(__SANITIZE_ADDRESS__)
  (void)reserve_bytes;
  return false;
#else
  // Blocks up to 32 MiB (glibc's upper bound) from the heap; freed memory is not given back.
  if (mallopt(M_MMAP_THRESHOLD, 32 << 20) == 0) return false;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(std::size_t{1} << 30));
  // Under an address-space limit (ulimit -v) the reserve would count against it: none then.
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) != 0 || as.rlim_cur != RLIM_INFINITY) return false;
  // One heap extension of the whole reserve: the next allocation that outgrows the heap's top
  // asks sbrk for it plus this pad.
  mallopt(M_TOP_PAD, static_cast<int>(reserve_bytes));
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* probe = std::malloc(std::size_t{1} << 20);
  std::free(probe);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again
  if (probe == nullptr || after <= before) return false;
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = (before + kHuge - 1) & ~(kHuge - 1), end = after & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  return true;
#endif
}

}  // namespace primgrasp::cli
