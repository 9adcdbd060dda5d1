// What a process says when it dies of a fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT):
// one line naming the signal and the faulting address, then its stack as return addresses
// (binary+offset, which `addr2line -e BINARY -f -C OFFSET` turns into a function), on stderr,
// where every node's and the launcher's stderr goes into its log. Then the signal's default
// action runs (a core dump where the system keeps them), so the exit status is unchanged.
// A crash seen once in a suite run thus leaves its stack in the run's log.
#pragma once

namespace clrvis {

// Installs the report for this process; idempotent. Not installed under a sanitizer, which
// reports these signals itself.
void InstallCrashReport();

}  // namespace clrvis
