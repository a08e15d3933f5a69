#include "hal/linux/heap_counter.hpp"

#include <atomic>
#include <cstddef>
#include <new>

#ifndef WALKREACH_NO_HEAP_INTERPOSE
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
#endif

namespace {
std::atomic<bool> g_enabled{false};
std::atomic<std::uint64_t> g_count{0};
#ifndef WALKREACH_NO_HEAP_INTERPOSE
inline void seen() {
  if (g_enabled.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
#endif
}  // namespace

namespace walkreach::linux_support {
#ifdef WALKREACH_NO_HEAP_INTERPOSE
bool HeapCounter::available() { return false; }
#else
bool HeapCounter::available() { return true; }
#endif
void HeapCounter::enable(bool on) { g_enabled = on; }
std::uint64_t HeapCounter::count() { return g_count.load(); }
void HeapCounter::reset() { g_count = 0; }
void HeapCounter::begin() {
  g_count = 0;
  g_enabled = true;
}
std::uint64_t HeapCounter::end() {
  g_enabled = false;
  return g_count.load();
}
}  // namespace walkreach::linux_support

#ifndef WALKREACH_NO_HEAP_INTERPOSE
// glibc: the __libc_* entry points are the allocator itself; these definitions replace the
// public names for the whole binary and only add a counter in front.
extern "C" {
void* malloc(std::size_t n) {
  seen();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  seen();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  seen();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  seen();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  seen();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  seen();
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  seen();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  seen();
  void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif
