#pragma once
/// \file
/// Counting the heap allocations of the real-time path (STYLE.md "prove it with a test";
/// Drake's LimitMalloc idea), for the tests and for the daemon's loop guard. Include this
/// header in exactly ONE translation unit of an executable: it defines the allocator hooks.
///
/// Counting is on in a thread while it is inside a ThreadAllocationScope (the daemon's
/// ticks), and in every thread while a ProcessAllocationCounter is alive (the tests).
///
/// How allocations are seen:
///  - normal build: malloc, calloc, realloc, the aligned C allocators and every operator
///    new are replaced, forwarding to glibc's __libc_* functions, so allocations made by C
///    libraries (OSQP, qhull, LCM) are counted too;
///  - under AddressSanitizer: ASan owns the allocator (replacing malloc under it aborts
///    ASan inside lcm_create and crashes gtest's test discovery), so nothing is replaced
///    and the count comes from a malloc hook installed in ASan's allocator before main
///    (__sanitizer_install_malloc_and_free_hooks, sanitizer/allocator_interface.h), which it
///    runs for every malloc, calloc, realloc, aligned allocation and operator new. Not
///    ASan's weak __sanitizer_malloc_hook: the shared libasan looks that one up in the
///    dynamic symbol table, where an executable's definition is not (no -rdynamic), so it
///    was never called and every count under ASan was 0.
/// allocation_counting_active() says whether either path is live (a probe allocation).

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define DEXHAND_ALLOCATIONS_VIA_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEXHAND_ALLOCATIONS_VIA_ASAN 1
#endif
#endif

namespace dexhand {

namespace allocation_detail {
inline std::atomic<long> g_count{0};
inline std::atomic<int> g_process_counters{0};
// initial-exec: read inside malloc, where a lazily allocated TLS block would recurse.
// volatile: GCC knows that malloc does not read the program's memory, so with only a
// malloc between ThreadAllocationScope's two stores it dropped the first one as dead (seen
// under ASan at -O1: the scope counted 0 for a malloc, and allocation_counting_active()'s
// probe said no).
static __thread volatile bool t_counting __attribute__((tls_model("initial-exec"))) = false;
inline void note() noexcept {
  if (t_counting || g_process_counters.load(std::memory_order_relaxed) > 0) {
    g_count.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace allocation_detail

/// Allocations counted so far (all scopes and counters together).
inline long counted_allocations() { return allocation_detail::g_count.load(); }

/// Counts the allocations of the calling thread while alive (not nestable).
/// @note Real-time safe: two thread-local stores.
class ThreadAllocationScope {
 public:
  ThreadAllocationScope() noexcept { allocation_detail::t_counting = true; }
  ~ThreadAllocationScope() { allocation_detail::t_counting = false; }
  ThreadAllocationScope(const ThreadAllocationScope&) = delete;
  ThreadAllocationScope& operator=(const ThreadAllocationScope&) = delete;
};

/// Counts the allocations of every thread while alive; count() is those since construction.
class ProcessAllocationCounter {
 public:
  ProcessAllocationCounter() : start_(counted_allocations()) {
    allocation_detail::g_process_counters.fetch_add(1);
  }
  ~ProcessAllocationCounter() { allocation_detail::g_process_counters.fetch_sub(1); }
  ProcessAllocationCounter(const ProcessAllocationCounter&) = delete;
  ProcessAllocationCounter& operator=(const ProcessAllocationCounter&) = delete;
  long count() const { return counted_allocations() - start_; }

 private:
  long start_;
};

/// True if allocations are being seen: one probe allocation is counted (and not kept).
inline bool allocation_counting_active() {
  const long before = counted_allocations();
  {
    ThreadAllocationScope scope;
    void* volatile p = std::malloc(16);
    std::free(p);
  }
  const bool seen = counted_allocations() == before + 1;
  allocation_detail::g_count.fetch_sub(counted_allocations() - before);
  return seen;
}

}  // namespace dexhand

#if defined(DEXHAND_ALLOCATIONS_VIA_ASAN)
// sanitizer/allocator_interface.h's declaration (the header is not installed with GCC 12).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace dexhand::allocation_detail {
static void asan_malloc_hook(const volatile void* /*ptr*/, std::size_t /*size*/) { note(); }
static void asan_free_hook(const volatile void* /*ptr*/) {}
// Before main: a constructor of the one TU that includes this header.
__attribute__((constructor, used)) static void install_asan_hooks() {
  __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook);
}
}  // namespace dexhand::allocation_detail
#else
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n) {
  dexhand::allocation_detail::note();
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  dexhand::allocation_detail::note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  dexhand::allocation_detail::note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

inline void* dexhand_counted_alloc(std::size_t n) {
  dexhand::allocation_detail::note();
  return __libc_malloc(n ? n : 1);
}
inline void* dexhand_counted_aligned(std::size_t n, std::align_val_t a) {
  dexhand::allocation_detail::note();
  return __libc_memalign(static_cast<size_t>(a), n ? n : 1);
}
void* operator new(std::size_t n) {
  if (void* p = dexhand_counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = dexhand_counted_alloc(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return dexhand_counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return dexhand_counted_alloc(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = dexhand_counted_aligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = dexhand_counted_aligned(n, a)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif
