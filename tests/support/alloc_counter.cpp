// SPDX-License-Identifier: Apache-2.0
#include "support/alloc_counter.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

namespace hfpc::test {
std::size_t heap_allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace hfpc::test

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer the allocator is the sanitizer's: replacing operator new/delete here would pair this file's
// delete with allocations that shared libraries (OSMesa's LLVM) make through the sanitizer's own operator new, an
// alloc-dealloc mismatch. The sanitizer's allocation hook counts instead; it sees malloc as well as operator new,
// so the count is a superset of the replacing build's and a zero stays a proof. The sanitizer refuses a null hook
// (returns 0 and installs nothing), so the free hook is a no-op, and a refused installation aborts the test binary
// rather than leave every count at zero.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void count_allocation(const volatile void*, std::size_t) { g_allocations.fetch_add(1, std::memory_order_relaxed); }
void ignore_free(const volatile void*) {}
const bool g_hook_installed = [] {
  if (__sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free) == 0) {
    std::fputs("alloc_counter: the sanitizer refused the allocation hook\n", stderr);
    std::abort();
  }
  return true;
}();
}  // namespace
#else
namespace {
void* counted_alloc(std::size_t size, std::size_t alignment) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = alignment > alignof(std::max_align_t)
                ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
                : std::malloc(size);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size, alignof(std::max_align_t)); }
void* operator new[](std::size_t size) { return counted_alloc(size, alignof(std::max_align_t)); }
void* operator new(std::size_t size, std::align_val_t a) { return counted_alloc(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_alloc(size, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif
