#include "alloc_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_cxx{0};
std::atomic<std::uint64_t> g_heap{0};
std::atomic<std::uint64_t> g_bytes{0};

inline void count_heap(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_heap.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(n, std::memory_order_relaxed);
  }
}

inline void count_cxx() {
  if (g_counting.load(std::memory_order_relaxed)) g_cxx.fetch_add(1, std::memory_order_relaxed);
}

void* cxx_alloc(std::size_t n) {
  count_cxx();
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* cxx_alloc_aligned(std::size_t n, std::size_t align) {
  count_cxx();
  void* p = nullptr;
  if (posix_memalign(&p, align < sizeof(void*) ? sizeof(void*) : align, n == 0 ? 1 : n) != 0) {
    throw std::bad_alloc();
  }
  return p;
}

}  // namespace

namespace bench {

void set_alloc_counting(bool on) { g_counting.store(on); }

AllocCounts alloc_counts() {
  AllocCounts c;
  c.cxx_new = g_cxx.load();
  c.heap = g_heap.load();
  c.heap_bytes = g_bytes.load();
  return c;
}

}  // namespace bench

// ---- the malloc family: counted, then handed to glibc -----------------------------------------
extern "C" {
void* malloc(std::size_t n) {
  count_heap(n);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t size) {
  count_heap(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t n) {
  count_heap(n);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t align, std::size_t n) {
  count_heap(n);
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count_heap(n);
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  if (align % sizeof(void*) != 0 || (align & (align - 1)) != 0) return EINVAL;
  count_heap(n);
  void* p = __libc_memalign(align, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

// ---- the replaced global operator new / delete (every form) ------------------------------------
void* operator new(std::size_t n) { return cxx_alloc(n); }
void* operator new[](std::size_t n) { return cxx_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return cxx_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return cxx_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) {
  return cxx_alloc_aligned(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return cxx_alloc_aligned(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
