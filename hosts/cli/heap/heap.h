// The process's heap policy for hosts that detect: what a first frame would otherwise pay in page
// faults (docs/architecture.md, "Buffers across frames").
#pragma once

#include <cstddef>

namespace primgrasp::cli {

// Makes glibc's malloc keep freed memory for reuse (large blocks from the heap, not from mmap
// and munmap each time; no trimming), and reserves `reserve_bytes` of heap at once, asked to be
// backed by transparent huge pages where the kernel allows them (madvise mode). Address space,
// not memory: pages are only resident once used. Call once, early, before any thread starts.
// Does nothing under AddressSanitizer (which owns the allocator); reserves nothing under an
// address-space limit (`ulimit -v`), which the reserve would count against. Returns false when
// no reserve was made (the process works as before, without huge pages).
bool prepare_heap(std::size_t reserve_bytes = std::size_t{256} << 20);

}  // namespace primgrasp::cli
