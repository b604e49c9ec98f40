// Fault injection for the chaos tests (scripts/chaos.py), in the way SQLite's own crash
// tests kill a process at a chosen write. Never linked into the project: a test loads it
// with LD_PRELOAD, and without it nothing of this exists in any process.
//
//   WHEELSOIL_KILL_AT_WRITE=<substring>:<n>   the process sends itself SIGKILL just before
//       its n-th write (write, pwrite, writev, pwritev) to a file whose path contains
//       <substring>: ".db-wal:40" dies inside a database commit, between two of the
//       frames SQLite appends to the write-ahead log; "checkpoint.h5.partial.:3" dies
//       inside a checkpoint's write, before its temporary is renamed into place.
//       n = 0 only counts.
//   WHEELSOIL_KILL_MARK=<file>   the first process to fire creates <file> (O_EXCL) with
//       "<pid> <write> <path>", and no other process of the tree fires after it, so a
//       coordinator and its workers (which inherit the environment) die once. With n = 0,
//       every process appends "count <pid> <writes>" to it as it exits normally.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/uio.h>
#include <unistd.h>

static char g_pattern[256];
static long g_target = -1;  // -1: not armed
static long g_count = 0;
static const char* g_mark = NULL;

static ssize_t (*real_write)(int, const void*, size_t);
static ssize_t (*real_pwrite)(int, const void*, size_t, off_t);
static ssize_t (*real_pwrite64)(int, const void*, size_t, off_t);
static ssize_t (*real_writev)(int, const struct iovec*, int);
static ssize_t (*real_pwritev)(int, const struct iovec*, int, off_t);

__attribute__((constructor)) static void arm(void) {
  real_write = dlsym(RTLD_NEXT, "write");
  real_pwrite = dlsym(RTLD_NEXT, "pwrite");
  real_pwrite64 = dlsym(RTLD_NEXT, "pwrite64");
  real_writev = dlsym(RTLD_NEXT, "writev");
  real_pwritev = dlsym(RTLD_NEXT, "pwritev");
  const char* spec = getenv("WHEELSOIL_KILL_AT_WRITE");
  g_mark = getenv("WHEELSOIL_KILL_MARK");
  const char* colon = spec ? strrchr(spec, ':') : NULL;
  if (!colon || (size_t)(colon - spec) >= sizeof g_pattern) return;
  memcpy(g_pattern, spec, (size_t)(colon - spec));
  g_target = atol(colon + 1);
}

__attribute__((destructor)) static void report(void) {
  if (g_target != 0 || !g_mark) return;
  const int fd = open(g_mark, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  char line[64];
  const int n = snprintf(line, sizeof line, "count %d %ld\n", (int)getpid(), g_count);
  if (n > 0) real_write(fd, line, (size_t)n);
  close(fd);
}

// Called before every write: counts those into a matching file, and fires at the target.
static void maybe_die(int fd) {
  if (g_target < 0 || g_pattern[0] == '\0') return;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t len = readlink(link, path, sizeof path - 1);
  if (len <= 0) return;
  path[len] = '\0';
  if (!strstr(path, g_pattern)) return;
  const long n = __atomic_add_fetch(&g_count, 1, __ATOMIC_SEQ_CST);
  if (g_target == 0 || n != g_target) return;
  if (g_mark) {
    const int m = open(g_mark, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (m < 0) return;  // another process of the tree fired first
    char line[4200];
    const int k = snprintf(line, sizeof line, "%d %ld %s\n", (int)getpid(), n, path);
    if (k > 0) real_write(m, line, (size_t)k);
    fsync(m);
    close(m);
  }
  kill(getpid(), SIGKILL);
}

ssize_t write(int fd, const void* buf, size_t size) {
  maybe_die(fd);
  return real_write(fd, buf, size);
}
ssize_t pwrite(int fd, const void* buf, size_t size, off_t at) {
  maybe_die(fd);
  return real_pwrite(fd, buf, size, at);
}
ssize_t pwrite64(int fd, const void* buf, size_t size, off_t at) {
  maybe_die(fd);
  return real_pwrite64(fd, buf, size, at);
}
ssize_t writev(int fd, const struct iovec* iov, int count) {
  maybe_die(fd);
  return real_writev(fd, iov, count);
}
ssize_t pwritev(int fd, const struct iovec* iov, int count, off_t at) {
  maybe_die(fd);
  return real_pwritev(fd, iov, count, at);
}
