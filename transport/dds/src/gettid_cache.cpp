// gettid answered from a per-thread cache for Fast DDS (docs/PERFORMANCE.md "gettid cache").
//
// Debian's libfastrtps 2.9.1 is compiled without NDEBUG, so its debug checks run: WriterProxy
// asserts that the calling thread owns the reader's mutex (get_mutex_owner() == get_thread_id())
// in most of its operations, and get_thread_id() is syscall(SYS_gettid). An agent of a 100-agent
// p2p swarm made ~1,300 such calls a second during discovery, and on this VM a system call costs
// microseconds: 20 % of a 30-agent p2p run's CPU. A thread's id never changes, so the first answer
// is kept per thread.
//
// How it is reached: every executable that links swarmnav_dds defines `syscall` (the linker is told
// to pull this file in, transport/CMakeLists.txt); a shared library's call of `syscall` through its
// PLT then binds to this definition, which the executable exports, before libc's (ELF symbol
// interposition). Calls from libc itself do not go through it. Every other system call is
// forwarded unchanged to libc's syscall, with its six argument registers, as libc's own syscall
// reads them whatever the call takes. After fork the child is a new thread with a new id: the
// cache is cleared (pthread_atfork).
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>

namespace {

using SyscallFn = long (*)(long, ...);

// Not a function-local static: its guard may itself wait through syscall(SYS_futex).
std::atomic<SyscallFn> g_libc_syscall{nullptr};
thread_local long t_tid = 0;  // 0: not asked yet (no thread has id 0)

SyscallFn libc_syscall() {
  SyscallFn f = g_libc_syscall.load(std::memory_order_acquire);
  if (f == nullptr) {  // two threads may both look it up: the same answer
    f = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    g_libc_syscall.store(f, std::memory_order_release);
  }
  return f;
}

void forget_tid_in_child() { t_tid = 0; }

[[maybe_unused]] const int g_atfork = pthread_atfork(nullptr, nullptr, forget_tid_in_child);

}  // namespace

extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {
    if (t_tid == 0) t_tid = libc_syscall()(SYS_gettid);
    return t_tid;
  }
  va_list ap;
  va_start(ap, number);
  const long a1 = va_arg(ap, long), a2 = va_arg(ap, long), a3 = va_arg(ap, long), a4 = va_arg(ap, long),
             a5 = va_arg(ap, long), a6 = va_arg(ap, long);
  va_end(ap);
  return libc_syscall()(number, a1, a2, a3, a4, a5, a6);
}
