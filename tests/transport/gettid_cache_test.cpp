// The gettid cache (transport/dds/src/gettid_cache.cpp): this executable links the DDS transport,
// so its `syscall` is the cache's. It must answer SYS_gettid with the calling thread's id (also in
// a forked child), forward every other call unchanged, and be the definition shared libraries bind to.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <thread>

namespace {

long cached_tid() { return syscall(SYS_gettid); }
long kernel_tid() { return static_cast<long>(::gettid()); }  // glibc asks the kernel, not syscall()

TEST(GettidCache, IsTheSyscallSharedLibrariesBindTo) {
  void* libc = dlopen("libc.so.6", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(libc, nullptr);
  void* libc_syscall = dlsym(libc, "syscall");
  void* bound = dlsym(RTLD_DEFAULT, "syscall");  // what a library's undefined `syscall` resolves to
  dlclose(libc);
  ASSERT_NE(libc_syscall, nullptr);
  EXPECT_NE(bound, libc_syscall) << "libc's syscall is the one bound: the cache is not linked in";
}

TEST(GettidCache, AnswersEachThreadWithItsOwnId) {
  const long main_tid = kernel_tid();
  EXPECT_EQ(cached_tid(), main_tid);
  EXPECT_EQ(cached_tid(), main_tid);  // the cached answer
  long other = 0, other_kernel = 0;
  std::thread t([&] {
    other = cached_tid();
    other_kernel = kernel_tid();
  });
  t.join();
  EXPECT_EQ(other, other_kernel);
  EXPECT_NE(other, main_tid);
}

TEST(GettidCache, ForkedChildGetsItsOwnId) {
  const long parent_tid = cached_tid();  // fills the cache of this thread before the fork
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(cached_tid() == kernel_tid() && cached_tid() != parent_tid ? 0 : 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child was answered with its parent's thread id";
}

TEST(GettidCache, ForwardsOtherCallsWithTheirResultAndErrno) {
  EXPECT_EQ(syscall(SYS_getpid), static_cast<long>(getpid()));
  errno = 0;
  constexpr long kBadFd = -1;
  EXPECT_EQ(syscall(SYS_close, kBadFd), -1);
  EXPECT_EQ(errno, EBADF);
}

}  // namespace
