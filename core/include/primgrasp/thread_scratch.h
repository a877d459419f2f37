// primgrasp/thread_scratch.h -- per-thread scratch buffers kept from frame to frame.
//
// A stage that reuses its buffers across frames keeps them in one struct per thread
// (docs/architecture.md, "Buffers across frames"): `Scratch& s = thread_scratch<Scratch>();`
// once at the top of the function, then `s.buffer` everywhere. The accessor is opaque to the
// optimiser on purpose: code in a shared object reaches a `thread_local` through a call to
// __tls_get_addr, and when the compiler can see the variable it repeats that call inside loops
// (or propagates the address into callees that were passed a reference), 19 M instructions of
// the learn33 detection before this header. Use a struct defined for the stage (not a bare
// std::vector<int>): one T is one buffer per thread in the whole shared object.
#pragma once

namespace primgrasp {

#if defined(__GNUC__) && !defined(__clang__)
#define PRIMGRASP_OPAQUE_FUNCTION __attribute__((noipa))
#elif defined(__GNUC__)
#define PRIMGRASP_OPAQUE_FUNCTION __attribute__((noinline))
#else
#define PRIMGRASP_OPAQUE_FUNCTION
#endif

// This thread's T, default-constructed on the thread's first call, destroyed at thread exit.
template <class T>
PRIMGRASP_OPAQUE_FUNCTION T& thread_scratch() {
  thread_local T scratch;
  return scratch;
}

}  // namespace primgrasp
