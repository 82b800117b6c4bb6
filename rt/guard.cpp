// Interposition of the allocator and of pthread mutex locks, counting per
// thread. An executable that links this object replaces malloc & co. for the
// whole process (the executable's symbols come first in symbol lookup).
#include "rt/guard.hpp"

#include <dlfcn.h>
#include <pthread.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TANDEM_GUARD_SANITIZER 1
#else
#define TANDEM_GUARD_SANITIZER 0
#endif

namespace {

// Trivially constructible thread_locals: initial-exec TLS in an executable,
// no lazy initialisation, safe to touch from inside malloc.
thread_local std::uint64_t t_allocations = 0;
thread_local std::uint64_t t_frees = 0;
thread_local std::uint64_t t_locks = 0;

}  // namespace

#if TANDEM_GUARD_SANITIZER

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) {
  ++t_allocations;
}
void on_free(const volatile void* p) {
  if (p != nullptr) ++t_frees;
}
[[gnu::constructor]] void install_hooks() {
  (void)__sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}
}  // namespace

#else  // plain build: replace the allocator entry points

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  ++t_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  ++t_allocations;
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  ++t_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  ++t_allocations;
  if (a < sizeof(void*) || (a & (a - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) {
  if (p != nullptr) ++t_frees;
  __libc_free(p);
}
}  // extern "C"

namespace {
void* counted_new(std::size_t n) {
  ++t_allocations;
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t n, std::align_val_t a) {
  ++t_allocations;
  void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void counted_delete(void* p) noexcept {
  if (p != nullptr) ++t_frees;
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_new(n);
}
void* operator new[](std::size_t n) {
  return counted_new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++t_allocations;
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++t_allocations;
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_new_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_new_aligned(n, a);
}
void operator delete(void* p) noexcept {
  counted_delete(p);
}
void operator delete[](void* p) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_delete(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_delete(p);
}

#endif  // TANDEM_GUARD_SANITIZER

#if !defined(__SANITIZE_THREAD__)

namespace {
using LockFn = int (*)(pthread_mutex_t*);
using TimedLockFn = int (*)(pthread_mutex_t*, const struct timespec*);
LockFn g_lock = nullptr;
LockFn g_trylock = nullptr;
TimedLockFn g_timedlock = nullptr;

// Resolved before main (and again lazily, for locks taken by earlier
// constructors), so the RT thread never calls dlsym.
template <typename Fn>
Fn resolve(const char* name) {
  return reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, name));
}
[[gnu::constructor(101)]] void resolve_locks() {
  g_lock = resolve<LockFn>("pthread_mutex_lock");
  g_trylock = resolve<LockFn>("pthread_mutex_trylock");
  g_timedlock = resolve<TimedLockFn>("pthread_mutex_timedlock");
}
}  // namespace

extern "C" {
int pthread_mutex_lock(pthread_mutex_t* m) {
  ++t_locks;
  if (g_lock == nullptr) resolve_locks();
  return g_lock(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  ++t_locks;
  if (g_trylock == nullptr) resolve_locks();
  return g_trylock(m);
}
int pthread_mutex_timedlock(pthread_mutex_t* m, const struct timespec* t) {
  ++t_locks;
  if (g_timedlock == nullptr) resolve_locks();
  return g_timedlock(m, t);
}
}  // extern "C"

#endif  // !__SANITIZE_THREAD__

namespace tandem::rt {

GuardCounts thread_guard_counts() noexcept {
  return {t_allocations, t_frees, t_locks};
}

bool locks_counted() noexcept {
#if defined(__SANITIZE_THREAD__)
  return false;
#else
  return true;
#endif
}

}  // namespace tandem::rt
