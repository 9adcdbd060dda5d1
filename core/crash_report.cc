#include "core/crash_report.h"

#include <execinfo.h>
#include <signal.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <initializer_list>

namespace clrvis {
namespace {

// async-signal-safe writes: no malloc, no stdio
void Write(const char* s) {
  const ssize_t ignored = ::write(STDERR_FILENO, s, std::strlen(s));
  (void)ignored;
}

void WriteNumber(uintptr_t v, int base) {
  char buf[32];
  int n = 0;
  do {
    buf[n++] = "0123456789abcdef"[v % base];
    v /= base;
  } while (v != 0 && n < static_cast<int>(sizeof(buf)));
  char out[36];
  int k = 0;
  if (base == 16) {
    out[k++] = '0';
    out[k++] = 'x';
  }
  while (n > 0) out[k++] = buf[--n];
  out[k] = '\0';
  Write(out);
}

void OnFatalSignal(int sig, siginfo_t* info, void*) {
  Write("\nclrvis: fatal signal ");
  WriteNumber(static_cast<uintptr_t>(sig), 10);
  Write(" (");
  Write(sigabbrev_np(sig) != nullptr ? sigabbrev_np(sig) : "?");
  Write(") at address ");
  WriteNumber(reinterpret_cast<uintptr_t>(info != nullptr ? info->si_addr : nullptr), 16);
  Write(", pid ");
  WriteNumber(static_cast<uintptr_t>(getpid()), 10);
  Write("; stack (addr2line -e BINARY -f -C OFFSET):\n");
  void* frames[64];
  const int n = backtrace(frames, 64);
  backtrace_symbols_fd(frames, n, STDERR_FILENO);
  // the handler was installed with SA_RESETHAND: raising again runs the default action
  raise(sig);
}

}  // namespace

void InstallCrashReport() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return;
#else
  static const bool installed = [] {
    void* warm[1];
    backtrace(warm, 1);  // loads libgcc's unwinder now, not inside the handler
    // a stack overflow faults on the stack itself: the main thread reports on a stack of its own
    static char alternate[64 * 1024];
    stack_t stack;
    std::memset(&stack, 0, sizeof(stack));
    stack.ss_sp = alternate;
    stack.ss_size = sizeof(alternate);
    sigaltstack(&stack, nullptr);
    struct sigaction action;
    std::memset(&action, 0, sizeof(action));
    action.sa_sigaction = OnFatalSignal;
    action.sa_flags = SA_SIGINFO | SA_RESETHAND | SA_NODEFER | SA_ONSTACK;
    sigemptyset(&action.sa_mask);
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(sig, &action, nullptr);
    return true;
  }();
  (void)installed;
#endif
}

}  // namespace clrvis
