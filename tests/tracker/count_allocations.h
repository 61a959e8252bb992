#pragma once

// Counts operator new in the test binary that includes this header (include it from one source
// file per binary), so a test can check that a per-sample path stays off the heap: Eigen's
// fixed-size types never allocate; this catches strings, streams and vectors.
#include <cstdlib>
#include <new>

namespace {
long g_allocations = 0;
}  // namespace
// gcc pairs the replaced new with free() after inlining and flags it; the pairing is intended.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
